# The "Fusion Volume" representation: ParaView's image volume representation drawn by
# InfoFusion::Rendering's vtkFusionVolumeMapper (xml/FusionVolumeRepresentation.xml), and
# its client-side proxy class, which colours by model A and sets model B's transfer
# functions when the type is picked.
vtk_module_add_module(InfoFusion::Representation
  CLASSES vtkFusionVolumeRepresentation vtkSMFusionVolumeRepresentationProxy)
