# VTK-free ray casting of SPEC section 8 (the "voxel shader") and SPEC 13's viewpoint
# channel. Like Filters/Core, no VTK
# or ITK include may appear here; Testing/CheckCoreIsVtkFree.cmake enforces it.
add_library(InfoFusionRenderingCore STATIC
  FusionVolume.cxx
  ModelClassification.cxx
  FusionRayCaster.cxx
  ViewpointVisibility.cxx
  AutomaticTransferFunctions.cxx)
add_library(InfoFusion::RenderingCore ALIAS InfoFusionRenderingCore)
target_include_directories(InfoFusionRenderingCore PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
# ParallelFor (the one thread count, shared with the filters) comes from InfoFusion::Common.
target_link_libraries(InfoFusionRenderingCore PUBLIC InfoFusion::Common Threads::Threads)
target_compile_options(InfoFusionRenderingCore PRIVATE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic>)
