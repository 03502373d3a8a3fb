# The multi-input volume mapper: a thin VTK wrapper over Rendering/Core's ray caster.
vtk_module_add_module(InfoFusion::Rendering
  CLASSES vtkFusionVolumeMapper
  # The optional OpenGL path: the mapper's own helper, neither installed nor wrapped.
  PRIVATE_CLASSES vtkFusionVolumeGPUPath)
vtk_module_link(InfoFusion::Rendering
  PRIVATE InfoFusion::RenderingCore)
