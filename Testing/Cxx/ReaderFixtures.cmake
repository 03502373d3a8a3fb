# Fixtures for the medical image reader's pvpython tests (Testing/Python/ReaderTests.cmake):
# a program writing small DICOM series with ITK's GDCMImageIO, and the ctest fixture that
# runs it before the DICOM test.
add_executable(WriteDicomSeriesFixture WriteDicomSeriesFixture.cxx)
target_link_libraries(WriteDicomSeriesFixture PRIVATE ${ITK_LIBRARIES})
target_include_directories(WriteDicomSeriesFixture PRIVATE ${ITK_INCLUDE_DIRS})

# Cached so that Testing/Python/ReaderTests.cmake sees it.
set(INFOFUSION_DICOM_FIXTURE_DIR "${CMAKE_CURRENT_BINARY_DIR}/ReaderFixtures/dicom"
  CACHE INTERNAL "Where WriteDicomSeriesFixture writes its series")
add_test(NAME Reader.Fixture.DicomSeries
  COMMAND WriteDicomSeriesFixture "${INFOFUSION_DICOM_FIXTURE_DIR}")
set_tests_properties(Reader.Fixture.DicomSeries PROPERTIES FIXTURES_SETUP ReaderDicomSeries)
