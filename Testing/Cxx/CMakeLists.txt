# GoogleTest over the VTK-free core: one executable per file, each TEST its own
# ctest entry ("Core.<Suite>.<Test>").
find_package(GTest REQUIRED)
include(GoogleTest)

# infofusion_add_core_test(<file stem> [ITK])  ITK: the test reads real NIfTI data
# through ITK (in the test only; the core never sees ITK).
function (infofusion_add_core_test stem)
  cmake_parse_arguments(arg "ITK" "" "" ${ARGN})
  add_executable(${stem} ${stem}.cxx)
  target_link_libraries(${stem} PRIVATE InfoFusion::Core GTest::gtest_main)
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

foreach (t IN ITEMS TestParallelFor TestQuantization TestJointHistogram TestChannelMeasures
    TestNormalization TestFusionRules TestTrilinearResampler TestBlockHistogram
    TestHigherOrderMeasures TestHeadPhantom)
  infofusion_add_core_test(${t})
endforeach ()
infofusion_add_core_test(TestFusionRayCaster)
target_link_libraries(TestFusionRayCaster PRIVATE InfoFusion::RenderingCore)
infofusion_add_core_test(TestChannelIdentitiesRealData ITK)
infofusion_add_core_test(TestHigherOrderRealData ITK)

include("${CMAKE_CURRENT_SOURCE_DIR}/ReaderFixtures.cmake")

# The VTK filters, driven from C++ (cache counters and refusals).
add_executable(TestFusionFilters TestFusionFilters.cxx)
target_link_libraries(TestFusionFilters PRIVATE InfoFusion::Filters VTK::CommonCore
  VTK::CommonDataModel VTK::CommonExecutionModel GTest::gtest_main)
gtest_discover_tests(TestFusionFilters TEST_PREFIX "Filters." DISCOVERY_TIMEOUT 60)
