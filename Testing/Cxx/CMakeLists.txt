# GoogleTest over the VTK-free cores: one executable per file, each TEST its own
# ctest entry ("Core.<Suite>.<Test>"). Each links only the core it tests.
find_package(GTest REQUIRED)
include(GoogleTest)

# infofusion_add_core_test(<file stem> [ITK] [LIBRARIES <core>...])  LIBRARIES: the cores it
# links (default InfoFusion::Core). ITK: the test reads real NIfTI data through ITK (in the
# test only; the core never sees ITK).
function (infofusion_add_core_test stem)
  cmake_parse_arguments(arg "ITK" "" "LIBRARIES" ${ARGN})
  if (NOT arg_LIBRARIES)
    set(arg_LIBRARIES InfoFusion::Core)
  endif ()
  add_executable(${stem} ${stem}.cxx)
  target_link_libraries(${stem} PRIVATE ${arg_LIBRARIES} GTest::gtest_main)
  if (arg_ITK)
    target_link_libraries(${stem} PRIVATE ${ITK_LIBRARIES})
    target_include_directories(${stem} PRIVATE ${ITK_INCLUDE_DIRS}
      "${CMAKE_CURRENT_SOURCE_DIR}")
  endif ()
  gtest_discover_tests(${stem}
    TEST_PREFIX "Core."
    PROPERTIES ENVIRONMENT "INFOFUSION_DATA_DIR=${INFOFUSION_DATA_DIR}"
    DISCOVERY_TIMEOUT 60)
endfunction ()

# Filters/Common
infofusion_add_core_test(TestParallelFor LIBRARIES InfoFusion::Common)
# Filters/Core (TestDistributedMeasures: Reduction.h of Filters/Common over the core)
foreach (t IN ITEMS TestQuantization TestJointHistogram TestChannelMeasures
    TestNormalization TestFusionRules TestTrilinearResampler TestBlockHistogram
    TestHigherOrderMeasures TestDistributedMeasures TestForeground TestAutoFusion)
  infofusion_add_core_test(${t})
endforeach ()
infofusion_add_core_test(TestChannelIdentitiesRealData ITK)
infofusion_add_core_test(TestHigherOrderRealData ITK)
# Filters/Sources/Core
infofusion_add_core_test(TestHeadPhantom LIBRARIES InfoFusion::SourcesCore)
# Rendering/Core
infofusion_add_core_test(TestFusionRayCaster LIBRARIES InfoFusion::RenderingCore)
infofusion_add_core_test(TestViewpointVisibility LIBRARIES InfoFusion::RenderingCore)

include("${CMAKE_CURRENT_SOURCE_DIR}/ReaderFixtures.cmake")

# The VTK filters of InfoFusion::Fusion, driven from C++ (cache counters and refusals).
add_executable(TestFusionFilters TestFusionFilters.cxx)
target_link_libraries(TestFusionFilters PRIVATE InfoFusion::Fusion VTK::CommonCore
  VTK::CommonDataModel VTK::CommonExecutionModel GTest::gtest_main)
gtest_discover_tests(TestFusionFilters TEST_PREFIX "Filters." DISCOVERY_TIMEOUT 60)

# Issue 14: the ranges every output array carries (vtkFusionOutput::CacheRanges) against
# VTK's own computation, for the helper and for each filter and the reader.
add_executable(TestOutputRanges TestOutputRanges.cxx)
target_link_libraries(TestOutputRanges PRIVATE InfoFusion::Fusion InfoFusion::Sources
  InfoFusion::Registration InfoFusion::IO InfoFusion::Common VTK::CommonCore
  VTK::CommonDataModel VTK::CommonExecutionModel GTest::gtest_main)
gtest_discover_tests(TestOutputRanges TEST_PREFIX "Filters." DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "INFOFUSION_DATA_DIR=${INFOFUSION_DATA_DIR}")

# The fused volume mapper in a real render window. Every test runs under its own Xvfb
# (rendering is X11 only here). Its inputs: the phantom (Sources), the stroke pair (IO),
# fused (Fusion).
add_executable(TestFusionVolumeMapper TestFusionVolumeMapper.cxx)
target_link_libraries(TestFusionVolumeMapper PRIVATE InfoFusion::Rendering InfoFusion::Fusion
  InfoFusion::IO InfoFusion::Sources
  VTK::CommonCore VTK::CommonDataModel VTK::RenderingCore VTK::RenderingVolume
  VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::IOImage GTest::gtest_main)
vtk_module_autoinit(TARGETS TestFusionVolumeMapper
  MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)
set_target_properties(TestFusionVolumeMapper PROPERTIES
  CROSSCOMPILING_EMULATOR "${INFOFUSION_XVFB_RUN}")
# Folders compiled in (gtest_discover_tests cannot pass several environment variables).
target_compile_definitions(TestFusionVolumeMapper PRIVATE
  INFOFUSION_DATA_DIR_DEFAULT="${INFOFUSION_DATA_DIR}"
  INFOFUSION_BASELINE_DIR_DEFAULT="${PROJECT_SOURCE_DIR}/Testing/Data/Baselines"
  INFOFUSION_TEST_OUTPUT_DEFAULT="${CMAKE_CURRENT_BINARY_DIR}/TestFusionVolumeMapper")
gtest_discover_tests(TestFusionVolumeMapper
  TEST_PREFIX "Rendering."
  DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "INFOFUSION_NUM_THREADS=2")
