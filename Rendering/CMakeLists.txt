# The multi-input volume mapper: a thin VTK wrapper over Rendering/Core's ray caster.
vtk_module_add_module(InfoFusion::Rendering
  CLASSES vtkFusionVolumeMapper)
vtk_module_link(InfoFusion::Rendering
  PRIVATE InfoFusion::RenderingCore)
