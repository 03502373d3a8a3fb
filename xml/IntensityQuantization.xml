<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="IntensityQuantization" class="vtkIntensityQuantization" label="Intensity Quantization">
      <Documentation
        long_help="Quantizes a volume into N bins over the range of its finite voxels (the thesis's segmentation module)."
        short_help="Quantize a volume into N bins.">
        bin(v) = min(N-1, floor((v - lo) / (hi - lo) * N)), lo and hi the min and max of the
        finite voxels; a constant volume is all bin 0. Adds the point array
        "&lt;array&gt;_Bins" (int16; -1 where the voxel is NaN or infinite) as active scalars,
        and Bins, BinsLow, BinsHigh in field data.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData"/>
        </DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="point" number_of_components="1"/>
        <Documentation>A volume with a scalar point array.</Documentation>
      </InputProperty>
      <StringVectorProperty name="Array" command="SetArrayName" number_of_elements="1" animateable="0">
        <ArrayListDomain name="array_list" attribute_type="Scalars" input_domain_name="input_array">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>The point array to quantize. Defaults to the active scalars.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="Bins" command="SetBins" number_of_elements="1" default_values="256">
        <IntRangeDomain name="range" min="2" max="4096"/>
        <Documentation>Intensity bins per model (2 to 4096; default 256). Each model is
          quantized on its own over the range of its valid voxels (SPEC section 2); every
          measure is computed on the bins. A value outside the range is refused with an
          error.</Documentation>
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
