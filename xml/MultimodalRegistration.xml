<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="MultimodalRegistration" class="vtkMultimodalRegistration"
      label="Multimodal Registration">
      <Documentation
        long_help="Registers a moving volume onto a fixed one (rigid or affine, Mattes mutual information) and resamples it onto the fixed grid."
        short_help="Rigid or affine mutual-information registration.">
        ITK's v4 registration framework (Mattes mutual information, regular-step gradient
        descent with physical-shift parameter scales) over a pyramid of levels chosen from
        the fixed image's spacing and size, started from the images' geometric centres or
        centres of mass (or a given transform), after an orientation search that tries the
        24 axis-aligned turns of the moving image (a feet-first CT against a head-first MR).
        Both images are placed in physical space by their origin, spacing and direction. The output is the moving
        image resampled onto the fixed image's grid (linear interpolation; outside the
        moving image, its minimum), so Information Fusion and Information Measures take it
        without resampling. Field data: Transform (16 numbers, a row-major 4x4 matrix that
        maps fixed physical points to moving physical points) and MetricValue (the final
        metric, the negative mutual information), OrientationSearch (what the search did,
        with OrientationSearchSeconds and OrientationSearchTurn) and RegistrationWarning
        (why the result is doubtful, empty when it is not). The result is reproducible: the samples
        come from a fixed seed and the thread count does not change it.
      </Documentation>
      <InputProperty name="FixedImage" port_index="0" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData"/>
        </DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="point" number_of_components="1"/>
        <Documentation>The fixed (reference) volume, e.g. the CT. Its grid is the output
          grid.</Documentation>
      </InputProperty>
      <InputProperty name="MovingImage" port_index="1" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData"/>
        </DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="point" number_of_components="1"/>
        <Documentation>The moving volume, e.g. the MR, on any grid of its own. It is
          transformed and resampled onto the fixed grid.</Documentation>
      </InputProperty>
      <StringVectorProperty name="FixedArray" label="Fixed Array" command="SetFixedArrayName"
        number_of_elements="1" animateable="0" panel_visibility="advanced">
        <ArrayListDomain name="array_list" attribute_type="Scalars" input_domain_name="input_array">
          <RequiredProperties>
            <Property name="FixedImage" function="Input"/>
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>The point array of the fixed image (one component). Defaults to
          its active scalars.</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="MovingArray" label="Moving Array" command="SetMovingArrayName"
        number_of_elements="1" animateable="0" panel_visibility="advanced">
        <ArrayListDomain name="array_list" attribute_type="Scalars" input_domain_name="input_array">
          <RequiredProperties>
            <Property name="MovingImage" function="Input"/>
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>The point array of the moving image (one component). Defaults to
          its active scalars. The output array carries its name.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="TransformType" label="Transform Type" command="SetTransformType"
        number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Rigid"/>
          <Entry value="1" text="Affine"/>
        </EnumerationDomain>
        <Documentation>Rigid: three rotations and three translations (itk::Euler3DTransform),
          for two scans of one head. Affine: twelve parameters (itk::AffineTransform), adding
          scales and shears, e.g. for a template or a distorted scan.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Initialization" command="SetInitialization"
        number_of_elements="1" default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Geometry"/>
          <Entry value="1" text="Moments"/>
          <Entry value="2" text="None"/>
          <Entry value="3" text="Transform"/>
        </EnumerationDomain>
        <Documentation>The starting transform (itk::CenteredTransformInitializer):
          Geometry aligns the centres of the two images' physical extents; Moments (default)
          aligns their intensity centres of mass; None starts from the physical placement as
          it is (the images must then overlap); Transform starts from Initial Transform
          (and skips the orientation search).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="InitialTransform" label="Initial Transform"
        command="SetInitialTransform" number_of_elements="16" argument_is_array="1"
        default_values="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1">
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
            property="Initialization" value="3"/>
        </Hints>
        <Documentation>The start of Initialization Transform, for a user who knows it: a
          row-major 4x4 matrix mapping fixed physical points to moving physical points (the
          convention of the output's Transform field data, so a previous result can be
          given back). The last row must be 0 0 0 1; for Rigid the 3x3 part must be a
          rotation.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="OrientationSearch" label="Orientation Search"
        command="SetOrientationSearch" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>On (default): before the pyramid, at its coarsest level, the start
          and the 24 axis-aligned turns of the moving image (about the centres of each
          image's voxels above an Otsu threshold) are each optimised briefly; a turn
          replaces the start only when its metric is better by 5 % of the start's. It
          recovers a patient position mislabelled in a header (e.g. feet-first against
          head-first: a 180 degree turn). Its result and cost are in the field data
          (OrientationSearch, OrientationSearchSeconds). Skipped for Initialization
          Transform.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Levels" command="SetLevels" number_of_elements="1" default_values="0">
        <IntRangeDomain name="range" min="0" max="6"/>
        <Documentation>Pyramid levels, coarse to fine. 0 (default, automatic): from the
          fixed image's spacing and size, the finest level at the smallest spacing times
          the largest whole factor within 1.6 mm, each coarser level twice as coarse up to
          the first at 4 mm or more (3 levels at least, 16 voxels or more along every
          axis), both images block-averaged to the finest level first when it is coarser
          than the fixed image, shrink factors per axis, Gaussian sigmas of half a level
          voxel in mm (field data Pyramid). 1 to
          6: shrink factors 2^(Levels-1) ... 2, 1 along every axis, sigmas of half the
          factor in voxels (e.g. 3: 4, 2, 1 and 2, 1, 0).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Iterations" command="SetIterations" number_of_elements="1" default_values="200">
        <IntRangeDomain name="range" min="1" max="100000"/>
        <Documentation>The most optimizer iterations per level (default 200). A level ends
          earlier when its step has shrunk to 1/256 of its first step.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="MetricBins" label="Metric Bins" command="SetMetricBins"
        number_of_elements="1" default_values="50">
        <IntRangeDomain name="range" min="5" max="512"/>
        <Documentation>Histogram bins of the Mattes mutual information (default 50).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="SamplingPercentage" label="Sampling Percentage"
        command="SetSamplingPercentage" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="100"/>
        <Documentation>Percent of the fixed image's voxels the metric samples at each level,
          in (0, 100]; fewer is faster and noisier. 0 (default, automatic): 50000 samples per
          level, or every voxel of a smaller level.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="SamplingStrategy" label="Sampling Strategy"
        command="SetSamplingStrategy" number_of_elements="1" default_values="1"
        panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Regular"/>
          <Entry value="1" text="Random"/>
        </EnumerationDomain>
        <Documentation>Where the samples lie: Regular (a lattice, jittered) or Random
          (default). Both are drawn from Random Seed, so a run repeats exactly.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="RandomSeed" label="Random Seed" command="SetRandomSeed"
        number_of_elements="1" default_values="121212" panel_visibility="advanced">
        <Documentation>Seed of the metric's sample points. The same seed and inputs give
          the same transform.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfThreads" command="SetNumberOfThreads"
        number_of_elements="1" default_values="0" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="1024"/>
        <Documentation>Threads used by ITK. 0 uses the environment variable
          INFOFUSION_NUM_THREADS if set, else ITK's default. With Deterministic on the
          result is identical for any value.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Deterministic" command="SetDeterministic"
        number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>On (default): the metric runs as one work unit, so the transform is
          identical to the last digit on every run and for any Number Of Threads. Off: the
          metric is threaded as well (faster on many cores), but ITK 5.2's Mattes metric then
          sums the threads' derivatives in whatever order they finish, and runs agree only
          to about 1e-3 mm.</Documentation>
      </IntVectorProperty>
      <PropertyGroup label="Inputs">
        <Property name="FixedArray"/>
        <Property name="MovingArray"/>
      </PropertyGroup>
      <PropertyGroup label="Transform">
        <Property name="TransformType"/>
        <Property name="Initialization"/>
        <Property name="InitialTransform"/>
        <Property name="OrientationSearch"/>
      </PropertyGroup>
      <PropertyGroup label="Optimization">
        <Property name="Levels"/>
        <Property name="Iterations"/>
        <Property name="MetricBins"/>
        <Property name="SamplingPercentage"/>
        <Property name="SamplingStrategy"/>
        <Property name="RandomSeed"/>
        <Property name="Deterministic"/>
      </PropertyGroup>
      <Hints>
        <ShowInMenu category="InfoFusion"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
