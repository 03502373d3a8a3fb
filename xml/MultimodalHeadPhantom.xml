<ServerManagerConfiguration>
  <ProxyGroup name="sources">
    <SourceProxy name="MultimodalHeadPhantom" class="vtkMultimodalHeadPhantom" label="Multimodal Head Phantom">
      <Documentation
        long_help="A CT-like and an MR-T1-like head volume with known tissues: the 3D Shepp-Logan head with literature intensities, for SPEC section 9's objective quality table."
        short_help="CT and MR-T1 head phantom with tissue labels.">
        The 3D Shepp-Logan head for MRI of Gach, Tanase and Boada (2008), on the Kak and
        Slaney ellipsoids, with paranasal sinuses and orbits added. Each ellipsoid is a
        tissue: scalp, orbital fat, bone, sinus air, ventricles (CSF), grey matter, white
        matter and a subacute ischaemic lesion. CT values are Hounsfield units from the
        usual tables (air -1000, fat -100, CSF 7.5, white matter 25, grey matter 40, lesion
        34, scalp 50, bone 1100); MR is T1-weighted signal relative to fat (fat 1, scalp 0.9,
        white matter 0.8, grey matter 0.6, lesion 0.4, CSF 0.2, bone 0.025, air 0). So bone
        and sinuses differ in CT and hardly in MR, and the soft tissues differ in MR and
        hardly in CT. Partial volume is modelled by supersampling; the noise is Gaussian in
        CT and Rician in MR, and depends only on the seed.

        Two outputs on the same grid, centred on the origin. Port 0, "CT": the point array
        CT (float, HU; active scalars). Port 1, "MR_T1": the point array MR_T1 (float;
        active scalars). Both also carry Label (uint8: 0 background, 1 scalp, 2 fat, 3 bone,
        4 sinus, 5 ventricles, 6 grey matter, 7 white matter, 8 lesion) and LabelFraction
        (float: the part of the voxel in that tissue, 1 without partial volume). In Python:
        ph = MultimodalHeadPhantom();
        InformationFusion(InputA=OutputPort(ph, 0), InputB=OutputPort(ph, 1)).
      </Documentation>
      <IntVectorProperty name="Dimensions" command="SetDimensions" number_of_elements="3"
        default_values="128 128 96">
        <IntRangeDomain name="range" min="3 3 3" max="2048 2048 2048"/>
        <Documentation>Voxels along x (left-right), y (posterior-anterior) and z
          (inferior-superior). Each must be 3 to 2048, and the total at most 2^28 (268
          million voxels); other values are refused with an error and no output. The head
          spans the grid whatever its size.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Spacing" command="SetSpacing" number_of_elements="3"
        default_values="1.5 1.5 1.5">
        <DoubleRangeDomain name="range" min="0.001 0.001 0.001"/>
        <Documentation>Voxel size in mm along x, y and z (default 1.5: at the default
          dimensions a head 18 cm long and 14 cm wide). Must be positive; the grid is
          centred on the origin.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Seed" command="SetSeed" number_of_elements="1" default_values="1">
        <IntRangeDomain name="range" min="0"/>
        <Documentation>Seed of the noise. The same seed gives the same volumes bit for
          bit, on any number of threads; another seed changes only the noise.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="CTNoise" command="SetCTNoise" number_of_elements="1"
        default_values="6">
        <DoubleRangeDomain name="range" min="0" max="500"/>
        <Documentation>Standard deviation of the Gaussian CT noise, in HU (0 to 500;
          default 6, within the 5-10 HU of thin-slice head CT). CT is clamped to the
          scanner range -1024 to 3071 HU.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MRNoise" command="SetMRNoise" number_of_elements="1"
        default_values="0.02">
        <DoubleRangeDomain name="range" min="0" max="1"/>
        <Documentation>Standard deviation of the noise on each channel of the complex MR
          signal, as a fraction of the fat signal (0 to 1; default 0.02, 2% of the range).
          The magnitude image is Rician, as a scanner's: air and bone read a small
          positive value.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="PartialVolume" command="SetPartialVolume" number_of_elements="1"
        default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Average the tissues over 3 x 3 x 3 points in each voxel, so voxels
          on a boundary mix their tissues' intensities. Off, each voxel is the tissue at
          its centre.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfThreads" command="SetNumberOfThreads"
        number_of_elements="1" default_values="0" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="1024"/>
        <Documentation>Threads used to build the phantom. 0 uses the environment variable
          INFOFUSION_NUM_THREADS if set, else every core. The output is identical for any
          value.</Documentation>
      </IntVectorProperty>
      <PropertyGroup label="Grid">
        <Property name="Dimensions"/>
        <Property name="Spacing"/>
      </PropertyGroup>
      <PropertyGroup label="Acquisition">
        <Property name="Seed"/>
        <Property name="CTNoise"/>
        <Property name="MRNoise"/>
        <Property name="PartialVolume"/>
      </PropertyGroup>
      <OutputPort name="CT" index="0" id="port0">
        <Documentation>The CT volume: CT (HU, active scalars), Label and
          LabelFraction.</Documentation>
      </OutputPort>
      <OutputPort name="MR_T1" index="1" id="port1">
        <Documentation>The MR-T1 volume: MR_T1 (active scalars), Label and
          LabelFraction.</Documentation>
      </OutputPort>
      <Hints>
        <ShowInMenu category="InfoFusion"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
