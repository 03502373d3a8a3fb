# VTK-free plumbing shared by every core: std::thread loops (ParallelFor, with the one
# process-wide thread count), the distributed-sum interface (Reduction) and GridShape.
# No VTK or ITK include may appear here (Testing/CheckCoreIsVtkFree.cmake). A VTK module
# only so that the plugin builds and installs it as one shared library beside the others:
# it has no VTK dependency, and every module and core links this one copy.
vtk_module_add_module(InfoFusion::Common
  SOURCES ParallelFor.cxx
  HEADERS ParallelFor.h Reduction.h GridShape.h)
vtk_module_link(InfoFusion::Common
  PUBLIC Threads::Threads)
vtk_module_compile_options(InfoFusion::Common
  PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic>)
