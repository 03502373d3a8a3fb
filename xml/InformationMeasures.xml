<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="InformationMeasures" class="vtkInformationMeasures" label="Information Measures">
      <Documentation
        long_help="Per-voxel information measures of two co-registered volumes: conditional entropy, mutual information, the specific informations I2 and I3, entropy rate and erasure entropy."
        short_help="Information measures of two volumes.">
        Outputs A's grid with both models and, in bits, CE_A = H(B|a), CE_B = H(A|b),
        MI_A = I(a;B), MI_B = I(b;A) per voxel (the registration channel, thesis chapter 4),
        the specific informations I2_A = H(B) - H(B|a), I2_B = H(A) - H(A|b) (negative where
        knowing the intensity leaves the other model more uncertain than on average) and
        I3_A = sum over b of p(b|a) I2_B(b), I3_B likewise (Bramon et al., IEEE TVCG 2012;
        MI, I2 and I3 each average to I(A;B) = MI_AB over the voxels), and with Higher
        Order on also ER_A, ER_B (entropy rate of 3-voxel blocks) and
        EE_A, EE_B (erasure entropy), thesis chapter 5. Field data: H_A, H_B, H_AB,
        H_B_given_A, H_A_given_B, MI_AB (and EntropyRate_*, ErasureEntropy_*).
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
      <IntVectorProperty name="Bins" command="SetBins" number_of_elements="1" default_values="256">
        <IntRangeDomain name="range" min="2" max="4096"/>
        <Documentation>Intensity bins per model (2 to 4096; default 256). Each model is
          quantized on its own over the range of its valid voxels (SPEC section 2); every
          measure is computed on the bins. A value outside the range is refused with an
          error.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="HigherOrder" label="Higher Order" command="SetHigherOrder"
        number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Also compute the entropy-rate (ER_A, ER_B) and erasure-entropy
          (EE_A, EE_B) maps from each model's 3-voxel blocks along x, y and z.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfThreads" command="SetNumberOfThreads"
        number_of_elements="1" default_values="0" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="1024"/>
        <Documentation>Threads used by the computation. 0 uses the environment variable
          INFOFUSION_NUM_THREADS if set, else every core. The results are identical for any
          value.</Documentation>
      </IntVectorProperty>
      <Hints>
        <ShowInMenu category="InfoFusion"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
