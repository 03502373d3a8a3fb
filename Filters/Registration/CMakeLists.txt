# Register: Mattes mutual-information registration through ITK's v4 framework. ITK stays
# in the .cxx files and the private RegistrationSolver.h (never wrapped); the pipeline
# plumbing (vtkFusionOutput) is InfoFusion::Fusion's.
vtk_module_add_module(InfoFusion::Registration
  CLASSES vtkMultimodalRegistration
  SOURCES RegistrationSolver.cxx
  PRIVATE_HEADERS RegistrationSolver.h)

vtk_module_link(InfoFusion::Registration
  PRIVATE ${ITK_LIBRARIES})
vtk_module_include(InfoFusion::Registration
  PRIVATE ${ITK_INCLUDE_DIRS})
