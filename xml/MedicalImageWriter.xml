<ServerManagerConfiguration>
  <ProxyGroup name="writers">
    <!-- File > Save Data and SaveData('x.nii.gz', proxy=p, ArrayName='Fused'). ParaView's
         writer factory matches a file name by its last extension only, so "gz" is listed
         for .nii.gz; the writer refuses any other .gz name with an error. The factory takes
         the first writer, by name, that accepts a file: this name sorts before ParaView's
         MetaImageWriter (.mhd), which drops the direction. -->
    <WriterProxy name="MedicalImageWriter" class="vtkMedicalImageWriter"
      label="Medical Image Writer">
      <Documentation
        long_help="Writes one point array of a volume as NIfTI (.nii, .nii.gz), NRRD (.nrrd, .nhdr) or MetaImage (.mha, .mhd) through ITK, keeping spacing, origin and direction."
        short_help="Write a volume as NIfTI, NRRD or MetaImage.">
        Writes the chosen one-component point array of a volume, in its own type, for 3D
        Slicer, FSLeyes, ITK-SNAP and other medical imaging tools. The volume's spacing,
        origin and direction (LPS millimetres, as the Medical Image Reader gives them) are
        written in each format's convention: NIfTI's qform and sform in RAS, NRRD's space
        directions and MetaImage's TransformMatrix in LPS, so the file read back gives the
        same voxels at the same physical points. A 2-D image, a multi-component array, a
        missing array or an unwritable folder gives an error and writes nothing; the files
        are written beside the target under a temporary name, then renamed into place. It
        writes from one process: ParaView does not offer it when the server runs on several
        MPI ranks.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection" panel_visibility="never">
        <DataTypeDomain name="input_type" composite_data_supported="0">
          <DataType value="vtkImageData"/>
        </DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="point" number_of_components="1"/>
        <Documentation>The volume to write: a vtkImageData with a one-component point
          array.</Documentation>
      </InputProperty>
      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1"
        panel_visibility="never">
        <Documentation>The file to write: .nii, .nii.gz, .nrrd, .nhdr (voxels in a .raw or
          .raw.gz beside it), .mha or .mhd (voxels in a .raw or .zraw beside it).</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="ArrayName" command="SetArrayName"
        number_of_elements="1" animateable="0">
        <ArrayListDomain name="array_list" attribute_type="Scalars" input_domain_name="input_array">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>The point array to write (one component), for example Fused or a
          measure map such as MI_A_Normalized. Defaults to the active scalars.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="UseCompression" command="SetUseCompression" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Compress the voxels of NRRD (gzip) and MetaImage (zlib) files. NIfTI
          follows the name: .nii.gz is compressed, .nii is not.</Documentation>
      </IntVectorProperty>
      <Hints>
        <WriterFactory extensions="nii nii.gz gz nrrd nhdr mha mhd"
          file_description="Medical image, ITK (NIfTI, NRRD, MetaImage)"/>
      </Hints>
    </WriterProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
