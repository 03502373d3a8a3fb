<ServerManagerConfiguration>
  <ProxyGroup name="sources">
    <!-- The name sorts before ParaView's MetaImageReader and NrrdReader: its reader factory
         takes the first registered reader, by name, that accepts a file. -->
    <SourceProxy name="MedicalImageReader" class="vtkMedicalImageReader" label="Medical Image Reader">
      <Documentation
        long_help="Reads NIfTI, MetaImage, NRRD and DICOM series volumes through ITK, keeping spacing, origin and direction."
        short_help="Read a medical volume (NIfTI, MetaImage, NRRD, DICOM series).">
        Reads .nii, .nii.gz, .mha, .mhd, .nrrd and .nhdr files, and DICOM series: pass the
        folder that holds the series (OpenDataFile('folder')), or one of its files. The
        output is a vtkImageData in ITK's physical space (LPS millimetres for every format:
        NIfTI's RAS is turned to LPS), with spacing, origin and the direction matrix. Its one
        point array is named after the file without extension (the folder's name for DICOM)
        and keeps the native voxel type; NIfTI scl_slope/scl_inter are applied, giving
        float. NaN and infinite float voxels are kept (also in NIfTI, where ITK's niftilib
        would set them to 0). Images with several components per voxel are refused; a 4-D
        image gives its first volume with a warning. Headers are validated and the voxel data is checked to
        be complete; a bad file gives an error naming it and an empty output.
      </Documentation>
      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1"
        animateable="0" panel_visibility="never">
        <FileListDomain name="files"/>
        <Documentation>The file to read (.nii, .nii.gz, .mha, .mhd, .nrrd, .nhdr), a folder
          holding a DICOM series (the series with the most slices when there are several), or
          one file of a DICOM series (its series is read from its folder).</Documentation>
      </StringVectorProperty>
      <Hints>
        <ReaderFactory extensions="nii nii.gz mha mhd nrrd nhdr"
          file_description="Medical image, ITK (NIfTI, MetaImage, NRRD)"/>
        <!-- Any folder name matches; the reader's CanReadFile then accepts only folders
             that hold a DICOM file. -->
        <ReaderFactory filename_patterns="*" is_directory="1"
          file_description="DICOM series folder, ITK"/>
      </Hints>
    </SourceProxy>

    <!-- The same reader for .dcm files. ParaView's own DICOMReader and DICOMReaderSingle
         claim .dcm and read one slice or a folder without orientation; this name sorts
         before theirs, so OpenDataFile('slice.dcm') reads the whole series the file belongs
         to, with its geometry. -->
    <SourceProxy name="DICOMITKSeriesReader" class="vtkMedicalImageReader"
      label="DICOM Series Reader (ITK)">
      <Documentation
        long_help="Reads the DICOM series a .dcm file belongs to, through ITK, keeping spacing, origin and direction."
        short_help="Read a DICOM series from one of its files.">
        Given one file of a DICOM series, reads the whole series from the file's folder
        (ITK GDCMSeriesFileNames and GDCMImageIO): slices sorted by position, spacing from
        the slice positions, origin and direction in LPS millimetres. The point array is
        named after the folder. It is the Medical Image Reader; passing the folder itself
        also works (OpenDataFile('folder')).
      </Documentation>
      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1"
        animateable="0" panel_visibility="never">
        <FileListDomain name="files"/>
        <Documentation>One file of the DICOM series to read (or the series' folder).</Documentation>
      </StringVectorProperty>
      <Hints>
        <ReaderFactory extensions="dcm" file_description="DICOM series, ITK (geometry kept)"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
