# The multimodal head phantom source (SPEC 9): a thin VTK wrapper over its VTK-free
# geometry (Filters/Sources/Core); the thread-count guard is InfoFusion::Fusion's
# vtkFusionOutput::ThreadScope.
vtk_module_add_module(InfoFusion::Sources
  CLASSES vtkMultimodalHeadPhantom)

vtk_module_link(InfoFusion::Sources
  PRIVATE InfoFusion::SourcesCore)
