# Thin VTK wrappers over the core. ITK stays in .cxx files (the reader).
set(classes
  vtkTwoModelAlgorithm
  vtkMedicalImageReader
  vtkMultimodalHeadPhantom
  vtkIntensityQuantization
  vtkInformationMeasures
  vtkInformationFusion
  vtkMultimodalRegistration)

# Shared plumbing of the two-input filters; not wrapped.
set(private_classes
  vtkFusionDistribution
  vtkFusionForeground
  vtkFusionInputs
  vtkFusionMeasureCache
  vtkFusionOutput)

# The reader's header validation, VTK- and ITK-free (Testing/Fuzz fuzzes it on raw bytes).
vtk_module_add_module(InfoFusion::Filters
  CLASSES ${classes}
  PRIVATE_CLASSES ${private_classes}
  SOURCES MedicalImageHeader.cxx
  PRIVATE_HEADERS MedicalImageHeader.h)

vtk_module_link(InfoFusion::Filters
  PRIVATE InfoFusion::Core ${ITK_LIBRARIES})
vtk_module_include(InfoFusion::Filters
  PRIVATE ${ITK_INCLUDE_DIRS})
