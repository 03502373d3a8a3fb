# Read: the ITK medical image reader, and its header validation (MedicalImageHeader),
# VTK- and ITK-free (Testing/Fuzz fuzzes it on raw bytes). ITK stays in the .cxx file.
vtk_module_add_module(InfoFusion::IO
  CLASSES vtkMedicalImageReader
  SOURCES MedicalImageHeader.cxx
  PRIVATE_HEADERS MedicalImageHeader.h)

vtk_module_link(InfoFusion::IO
  PRIVATE ${ITK_LIBRARIES})
vtk_module_include(InfoFusion::IO
  PRIVATE ${ITK_INCLUDE_DIRS})
