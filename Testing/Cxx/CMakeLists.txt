# GoogleTest over the VTK-free core (each TEST is its own ctest entry), plus C++
# drivers for the VTK filters.
find_package(GTest REQUIRED)
include(GoogleTest)

set(core_tests
  TestParallelFor.cxx)
foreach (t IN ITEMS
    TestQuantization TestJointHistogram TestChannelMeasures TestBlockHistogram
    TestHigherOrderMeasures TestNormalization TestFusionRules TestTrilinearResampler
    TestChannelIdentitiesRealData TestThreadDeterminism TestHeadPhantom)
  if (EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${t}.cxx")
    list(APPEND core_tests ${t}.cxx)
  endif ()
endforeach ()

add_executable(InfoFusionCoreTests ${core_tests})
target_link_libraries(InfoFusionCoreTests PRIVATE InfoFusion::Core GTest::gtest_main)
# Real-data tests read NIfTI through ITK here, in the test, never in the core.
target_link_libraries(InfoFusionCoreTests PRIVATE ${ITK_LIBRARIES})
target_include_directories(InfoFusionCoreTests PRIVATE ${ITK_INCLUDE_DIRS})
gtest_discover_tests(InfoFusionCoreTests
  TEST_PREFIX "Core."
  PROPERTIES ENVIRONMENT "INFOFUSION_DATA_DIR=${INFOFUSION_DATA_DIR}"
  DISCOVERY_TIMEOUT 60)
