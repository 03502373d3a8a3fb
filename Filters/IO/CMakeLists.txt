# Read and write: the ITK medical image reader and writer, and the reader's header
# validation (MedicalImageHeader), VTK- and ITK-free (Testing/Fuzz fuzzes it on raw bytes).
# ITK stays in the .cxx files and MedicalImageFormats.h (the extensions and component types
# the reader and the writer share), which only they include.
vtk_module_add_module(InfoFusion::IO
  CLASSES vtkMedicalImageReader vtkMedicalImageWriter
  SOURCES MedicalImageHeader.cxx
  PRIVATE_HEADERS MedicalImageHeader.h MedicalImageFormats.h)

# zlib comes with ITK's libraries (the writer's parallel gzip of .nii.gz uses std::thread).
vtk_module_link(InfoFusion::IO
  PRIVATE ${ITK_LIBRARIES} Threads::Threads)
vtk_module_include(InfoFusion::IO
  PRIVATE ${ITK_INCLUDE_DIRS})
