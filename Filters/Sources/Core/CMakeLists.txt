# The multimodal head phantom's VTK-free geometry, tissue table and sampling (SPEC 9). No
# VTK or ITK include may appear here (Testing/CheckCoreIsVtkFree.cmake). Static: linked
# into InfoFusion::Sources only (and into TestHeadPhantom).
add_library(InfoFusionSourcesCore STATIC HeadPhantom.cxx)
add_library(InfoFusion::SourcesCore ALIAS InfoFusionSourcesCore)
target_include_directories(InfoFusionSourcesCore PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(InfoFusionSourcesCore PUBLIC InfoFusion::Common Threads::Threads)
target_compile_options(InfoFusionSourcesCore PRIVATE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic>)
