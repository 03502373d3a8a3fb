# The "Fusion Volume" representation: ParaView's image volume representation drawn by
# InfoFusion::Rendering's vtkFusionVolumeMapper (xml/FusionVolumeRepresentation.xml).
vtk_module_add_module(InfoFusion::Representation
  CLASSES vtkFusionVolumeRepresentation)
