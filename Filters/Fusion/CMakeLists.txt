# Measure and fuse: thin VTK wrappers over the VTK-free core (Filters/Core). No ITK here
# (Architecture.OnlyIoAndRegistrationLinkItk checks it).
set(classes
  vtkTwoModelAlgorithm
  vtkIntensityQuantization
  vtkInformationMeasures
  vtkInformationFusion)

# Shared plumbing of the two-input filters; not wrapped. vtkFusionOutput serves
# InfoFusion::Registration and InfoFusion::Sources too.
set(private_classes
  vtkFusionDistribution
  vtkFusionForeground
  vtkFusionInputs
  vtkFusionMeasureCache
  vtkFusionOutput)

vtk_module_add_module(InfoFusion::Fusion
  CLASSES ${classes}
  PRIVATE_CLASSES ${private_classes})

vtk_module_link(InfoFusion::Fusion
  PRIVATE InfoFusion::Core)
