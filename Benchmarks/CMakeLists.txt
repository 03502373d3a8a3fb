# Google Benchmark harness over the VTK-free core and the InformationFusion filter, on the
# stroke pair resampled to the thesis's size (512x512x29) and to 8x that; ITK loads the data
# and is the Mattes MI peer.
add_executable(InfoFusionBenchmarks InfoFusionBenchmarks.cxx)
target_link_libraries(InfoFusionBenchmarks PRIVATE InfoFusion::Core InfoFusion::Fusion
  VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel benchmark::benchmark
  ${ITK_LIBRARIES})
target_include_directories(InfoFusionBenchmarks PRIVATE ${ITK_INCLUDE_DIRS})
# The data directory when INFOFUSION_DATA_DIR is not set: ../shared/data beside the repository.
get_filename_component(infofusion_bench_data "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)
target_compile_definitions(InfoFusionBenchmarks PRIVATE
  "INFOFUSION_BENCH_DEFAULT_DATA_DIR=\"${infofusion_bench_data}\"")

include("${CMAKE_CURRENT_SOURCE_DIR}/RenderBenchmarks.cmake")
