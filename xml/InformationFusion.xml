<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="InformationFusion" class="vtkInformationFusion" label="Information Fusion">
      <Documentation
        long_help="Fuses two co-registered volumes voxel by voxel: an information measure decides which model shows at each voxel."
        short_help="Information-theoretic fusion of two volumes.">
        At each voxel a strategy picks model A or model B, from the conditional entropy (CE),
        mutual information (MI) or the specific informations I2 and I3 of the registration
        channel, or from the entropy rate (ER) or erasure entropy (EE) of each model's
        3-voxel blocks. Output
        point arrays on A's grid: Fused (the chosen model's intensity normalized to [0,1]),
        Source (0 = A, 1 = B), FusedRedGreen (A red, B green), both models and the measure
        maps the strategy used (Output Measure Maps: none for AUTO; All adds the raw and
        normalized, collapsed maps, e.g. MI_A_Normalized, for colour-coded display with the
        "InfoFusion Blue to Red" preset). The measures are cached: changing only Strategy, Reference Model, Threshold
        or a collapse re-runs the decision, not the measures.
      </Documentation>
      <InputProperty name="InputA" port_index="0" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData"/>
        </DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="point" number_of_components="1"/>
        <Documentation>Model A (for example the CT): a volume with a scalar point array.
          Its grid is the output grid.</Documentation>
      </InputProperty>
      <InputProperty name="InputB" port_index="1" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData"/>
        </DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="point" number_of_components="1"/>
        <Documentation>Model B (for example the MR): a volume with a scalar point array.
          When its grid differs from A's (dimensions, spacing, origin or direction) it is
          resampled onto A's grid trilinearly, and the output's field data says so
          (ResampledB = 1, OverlapFraction).</Documentation>
      </InputProperty>
      <StringVectorProperty name="ArrayA" label="Array A" command="SetArrayNameA"
        number_of_elements="1" animateable="0" panel_visibility="default">
        <ArrayListDomain name="array_list" attribute_type="Scalars" input_domain_name="input_array">
          <RequiredProperties>
            <Property name="InputA" function="Input"/>
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>The point array of A to use (one component). Defaults to A's
          active scalars.</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="ArrayB" label="Array B" command="SetArrayNameB"
        number_of_elements="1" animateable="0" panel_visibility="default">
        <ArrayListDomain name="array_list" attribute_type="Scalars" input_domain_name="input_array">
          <RequiredProperties>
            <Property name="InputB" function="Input"/>
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>The point array of B to use (one component). Defaults to B's
          active scalars.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="Strategy" command="SetStrategy" number_of_elements="1" default_values="20">
        <EnumerationDomain name="enum">
          <Entry value="0" text="MCE"/>
          <Entry value="1" text="NMCE"/>
          <Entry value="2" text="MMI"/>
          <Entry value="3" text="NMMI"/>
          <Entry value="4" text="MER"/>
          <Entry value="5" text="NMER"/>
          <Entry value="6" text="MEE"/>
          <Entry value="7" text="NMEE"/>
          <Entry value="8" text="CEMTT"/>
          <Entry value="9" text="CELTT"/>
          <Entry value="10" text="MIMTT"/>
          <Entry value="11" text="MILTT"/>
          <Entry value="12" text="ERMTT"/>
          <Entry value="13" text="ERLTT"/>
          <Entry value="14" text="EEMTT"/>
          <Entry value="15" text="EELTT"/>
          <Entry value="16" text="MI2"/>
          <Entry value="17" text="NMI2"/>
          <Entry value="18" text="MI3"/>
          <Entry value="19" text="NMI3"/>
          <Entry value="20" text="AUTO"/>
        </EnumerationDomain>
        <Documentation>The fusion strategy. Symmetric: MCE (A where CE_A &lt;= CE_B), NMCE
          (the same on normalized, collapsed maps), MMI (A where MI_A &gt;= MI_B), NMMI, MER
          (A where ER_A &gt; ER_B), NMER, MEE (A where EE_A &gt; EE_B), NMEE. Asymmetric, with
          reference model R and threshold T: CEMTT/CELTT (R where CE_R &gt; T / &lt; T), MIMTT/MILTT,
          ERMTT/ERLTT, EEMTT/EELTT; elsewhere the other model. Specific informations
          (Bramon et al., IEEE TVCG 2012), symmetric: MI2 (A where I2_A &gt;= I2_B, with
          I2(x) = H(Y) - H(Y|x), how much knowing the intensity x reduces the uncertainty
          about the other model; it can be negative), NMI2 (the same on normalized,
          collapsed maps), MI3 (A where I3_A &gt;= I3_B, with I3(x) = sum over y of p(y|x) I2(y),
          how informative the other model's intensities that x predicts are), NMI3. Each
          of I1 = MI, I2 and I3 averages to I(A;B) over the voxels. AUTO (the default) needs no
          parameter: it finds six tissue classes in the foreground joint histogram (a
          Gaussian mixture with one shared noise covariance, fitted by EM, two classes on one
          cluster merged and restarted) and shows each class from the model in which it
          stands apart from the other classes (the smaller Bhattacharyya overlap); a class
          that is most of the foreground and stands apart about as well in both shows the
          model that varies more inside it. The rule and its classes are in the output's
          field data (AutoRule); when it takes more than 98% of the foreground from one model
          the filter warns (field data FusionWarning). Threshold, Reference Model and the
          collapses do not affect it.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Foreground" command="SetForeground" number_of_elements="1"
        default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="All"/>
          <Entry value="1" text="Automatic"/>
        </EnumerationDomain>
        <Documentation>Which voxels the statistics count. Automatic (default): the
          background, voxels at the background level in both models and connected to the
          grid's boundary through such voxels, is left out of every histogram, global
          measure, automatic threshold, normalization and collapse. A model's background
          level is the median of its voxels on the grid's faces plus six robust deviations
          (1.4826 x MAD); a model whose faces are not darker than the middle of its range
          has none, and then nothing is background. Enclosed air (sinuses) stays foreground.
          Background voxels get NaN maps, Source = A and Fused = A's normalized value. The
          output's field data has ForegroundFraction and ForegroundRule (the levels found).
          All: every valid voxel counts, as in the thesis.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="OutputMeasureMaps" label="Output Measure Maps"
        command="SetOutputMeasureMaps" number_of_elements="1" default_values="1"
        panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="None"/>
          <Entry value="1" text="Used"/>
          <Entry value="2" text="All"/>
        </EnumerationDomain>
        <Documentation>Which measure maps the output carries; the fusion is the same.
          Used (default): the maps the decision read, the raw pair for a raw strategy
          (CE_A and CE_B for MCE), the normalized, collapsed pair for a normalized one
          (CE_A_Normalized and CE_B_Normalized for NMCE), none for AUTO. All: both pairs of
          the strategy's measure (AUTO: MI_A, MI_B and their normalized maps), as the
          InfoFusion workspace shows them. None: only Fused, Source, FusedRedGreen and the
          two models. Cost: each map is a float, 4 bytes a voxel (315 MB at 512x512x300).
          With Used, AUTO computes no voxel map at all and a raw strategy normalizes none;
          All makes AUTO compute the four channel maps and normalize two (about 0.5 s and
          24 bytes a voxel at 512x512x300 on two cores).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="OutputSegmentation" label="Output Segmentation"
        command="SetOutputSegmentation" number_of_elements="1" default_values="0"
        panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Off (default): no segmentation array. On: the output also carries
          Foreground (unsigned char: 1 for the voxels every statistic counted, 0 for the
          background that Foreground 'Automatic' found; every voxel 1 with 'All') and,
          under AUTO, Class (unsigned char: c + 1 for the voxels of AUTO's class c, the
          classes in the order field data AutoRule lists them; 0 for the background and
          for voxels valid in one model only). Threshold or colour by them for the next
          step, a segmentation or a mask. One byte a voxel each.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Bins" command="SetBins" number_of_elements="1" default_values="256">
        <IntRangeDomain name="range" min="2" max="4096"/>
        <Documentation>Intensity bins per model (2 to 4096; default 256). Each model is
          quantized on its own over the range of its valid voxels (SPEC section 2); every
          measure is computed on the bins. A value outside the range is refused with an
          error.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ReferenceModel" label="Reference Model" command="SetReferenceModel"
        number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="A"/>
          <Entry value="1" text="B"/>
        </EnumerationDomain>
        <Documentation>The reference model R of the asymmetric strategies (*MTT, *LTT):
          R is shown where its measure passes the threshold, the other model elsewhere.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="AutomaticThreshold" label="Automatic Threshold"
        command="SetAutomaticThreshold" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>When on (default), the threshold T of the asymmetric strategies is the
          reference model's global value of the measure, i.e. its average over the voxels:
          H(O|R) for CE, I(A;B) for MI, the entropy rate H(X3|X1,X2) of R for ER and its
          erasure entropy for EE. The value used is in the output's field data
          (ThresholdUsed). Turn it off to set Threshold by hand.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Threshold" command="SetThreshold" number_of_elements="1" default_values="1.0">
        <DoubleRangeDomain name="range" min="0" max="64"/>
        <Documentation>The threshold T of the asymmetric strategies, in bits, on the raw
          (not normalized) measure of the reference model. Used when Automatic Threshold
          is off.</Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="enabled_state"
            property="AutomaticThreshold" value="0"/>
        </Hints>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="CollapseMinA" label="Collapse Min A" command="SetCollapseMinA"
        number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="100"/>
        <Documentation>Percent of A's voxels, lowest measure first, whose normalized measure
          is replaced by 0 (ties collapse together). Acts on the NM* strategies and the
          colour-coded map. CollapseMinA + CollapseMaxA must not exceed 100 (an error at
          execution).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="CollapseMaxA" label="Collapse Max A" command="SetCollapseMaxA"
        number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="100"/>
        <Documentation>Percent of A's voxels, highest measure first, whose normalized
          measure is replaced by 1. Applied after Collapse Min A, so it wins on ties where they
          meet. CollapseMinA + CollapseMaxA must not exceed 100 (an error at
          execution).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="CollapseMinB" label="Collapse Min B" command="SetCollapseMinB"
        number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="100"/>
        <Documentation>Percent of B's voxels, lowest measure first, whose normalized measure
          is replaced by 0. CollapseMinB + CollapseMaxB must not exceed 100 (an error at
          execution).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="CollapseMaxB" label="Collapse Max B" command="SetCollapseMaxB"
        number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="100"/>
        <Documentation>Percent of B's voxels, highest measure first, whose normalized
          measure is replaced by 1. CollapseMinB + CollapseMaxB must not exceed 100 (an error at
          execution).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="NumberOfThreads" command="SetNumberOfThreads"
        number_of_elements="1" default_values="0" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="1024"/>
        <Documentation>Threads used by the computation. 0 uses the environment variable
          INFOFUSION_NUM_THREADS if set, else every core. The results are identical for any
          value.</Documentation>
      </IntVectorProperty>
      <PropertyGroup label="Inputs">
        <Property name="ArrayA"/>
        <Property name="ArrayB"/>
      </PropertyGroup>
      <PropertyGroup label="Fusion">
        <Property name="Strategy"/>
        <Property name="Foreground"/>
        <Property name="OutputMeasureMaps"/>
        <Property name="OutputSegmentation"/>
        <Property name="Bins"/>
        <Property name="ReferenceModel"/>
        <Property name="AutomaticThreshold"/>
        <Property name="Threshold"/>
      </PropertyGroup>
      <PropertyGroup label="Collapse (normalized maps)">
        <Property name="CollapseMinA"/>
        <Property name="CollapseMaxA"/>
        <Property name="CollapseMinB"/>
        <Property name="CollapseMaxB"/>
      </PropertyGroup>
      <Hints>
        <ShowInMenu category="InfoFusion"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
