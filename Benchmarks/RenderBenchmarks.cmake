# Frame times of the fused volume mapper beside VTK's CPU ray caster. Rendering needs X:
# scripts/benchmark.sh runs it under Testing/run-with-xvfb.sh.
add_executable(FusionRenderBenchmarks FusionRenderBenchmarks.cxx)
target_link_libraries(FusionRenderBenchmarks PRIVATE InfoFusion::Rendering InfoFusion::Fusion
  InfoFusion::IO
  VTK::CommonCore VTK::CommonDataModel VTK::ImagingCore VTK::RenderingCore VTK::RenderingVolume
  VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 benchmark::benchmark)
vtk_module_autoinit(TARGETS FusionRenderBenchmarks
  MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)
target_compile_definitions(FusionRenderBenchmarks PRIVATE
  "INFOFUSION_BENCH_DEFAULT_DATA_DIR=\"${infofusion_bench_data}\"")
