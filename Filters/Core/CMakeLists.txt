# VTK-free mathematics (SPEC sections 1-6, 11): quantization, histograms, channel and block
# measures, normalization, the 21 rules and the foreground. No VTK or ITK include may appear here;
# Testing/CheckCoreIsVtkFree.cmake enforces it. Static: linked into InfoFusion::Fusion only
# (and into the tests and benchmarks); ParallelFor comes from InfoFusion::Common.
set(core_sources
  GridGeometry.cxx
  TrilinearResampler.cxx
  Quantization.cxx
  JointHistogram.cxx
  ChannelMeasures.cxx
  BlockHistogram.cxx
  HigherOrderMeasures.cxx
  Normalization.cxx
  FusionRules.cxx
  Foreground.cxx
  AutoFusion.cxx)
add_library(InfoFusionCore STATIC ${core_sources})
add_library(InfoFusion::Core ALIAS InfoFusionCore)
target_include_directories(InfoFusionCore PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(InfoFusionCore PUBLIC InfoFusion::Common Threads::Threads)
target_compile_options(InfoFusionCore PRIVATE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic>)
# AUTO's EM step (AutoFusion.cxx) selects with comparisons inside loops of arithmetic; GCC
# if-converts, and so vectorizes, them only without trapping maths. It changes no result
# (no reassociation, no contraction): the core never reads the floating-point flags.
set_source_files_properties(AutoFusion.cxx PROPERTIES
  COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU>:-fno-trapping-math>")
