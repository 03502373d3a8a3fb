# pvpython tests of the medical image reader (vtkMedicalImageReader, xml/MedicalImageReader.xml).
infofusion_add_pvpython_test(ReaderRealData test_reader_real_data.py)
infofusion_add_pvpython_test(ReaderRoundTrip test_reader_round_trip.py)
# NaN and +-inf voxels kept in every format (niftilib would zero them in float NIfTI).
infofusion_add_pvpython_test(ReaderNonFinite test_reader_nonfinite.py)
infofusion_add_pvpython_test(ReaderBadInput test_reader_bad_input.py
  ARGS --pvpython "${PVPYTHON_EXECUTABLE}")
if (TARGET WriteDicomSeriesFixture)
  # The series come from Testing/Cxx/ReaderFixtures.cmake's fixture (ITK GDCMImageIO).
  infofusion_add_pvpython_test(ReaderDicom test_reader_dicom.py
    ARGS --dicom "${INFOFUSION_DICOM_FIXTURE_DIR}")
  set_tests_properties(Python.ReaderDicom PROPERTIES FIXTURES_REQUIRED ReaderDicomSeries)
endif ()
infofusion_add_pvpython_test(ReaderFuzz test_reader_fuzz.py
  ARGS --pvpython "${PVPYTHON_EXECUTABLE}")
