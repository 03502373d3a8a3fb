# VTK-free mathematics (SPEC sections 1-6, 9). No VTK or ITK include may appear here;
# Testing/CheckCoreIsVtkFree.cmake enforces it.
set(core_sources ParallelFor.cxx)
# TEMPORARY while the core is being written in parallel: take the files that exist.
foreach (s IN ITEMS GridGeometry TrilinearResampler Quantization JointHistogram
    ChannelMeasures BlockHistogram HigherOrderMeasures Normalization FusionRules HeadPhantom)
  if (EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${s}.cxx")
    list(APPEND core_sources ${s}.cxx)
  endif ()
endforeach ()
add_library(InfoFusionCore STATIC ${core_sources})
add_library(InfoFusion::Core ALIAS InfoFusionCore)
target_include_directories(InfoFusionCore PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(InfoFusionCore PUBLIC Threads::Threads)
target_compile_options(InfoFusionCore PRIVATE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic>)
