# Sources that make the sub-extent asked of them (issue 6, distributed execution): the
# phantom, the reader and the registration, serial (sub-extents, pieces) and under MPI
# (mpiexec pvbatch writing a parallel .pvti, compared bit for bit with a serial run).
if (TARGET WriteDicomSeriesFixture)
  infofusion_add_pvpython_test(SourcesSubExtent test_sources_sub_extent.py TIMEOUT 400
    ARGS --dicom "${INFOFUSION_DICOM_FIXTURE_DIR}")
  set_tests_properties(Python.SourcesSubExtent PROPERTIES FIXTURES_REQUIRED ReaderDicomSeries)
else ()
  infofusion_add_pvpython_test(SourcesSubExtent test_sources_sub_extent.py TIMEOUT 400)
endif ()

# Under MPI: mpiexec -n N pvbatch (Debian's ParaView is built with MPI), each rank making
# only its piece; compared with a serial run. Skipped where there is no mpiexec or pvbatch.
find_program(INFOFUSION_MPIEXEC NAMES mpiexec mpirun)
find_program(INFOFUSION_PVBATCH NAMES pvbatch pvbatch-5.11)
if (INFOFUSION_MPIEXEC AND INFOFUSION_PVBATCH)
  set(_mpi ARGS --mpiexec "${INFOFUSION_MPIEXEC}" --pvbatch "${INFOFUSION_PVBATCH}")
  infofusion_add_pvpython_test(SourcesMpiPhantom2 test_sources_mpi.py TIMEOUT 360
    ${_mpi} --ranks 2 --source phantom --dimensions 64 48 40)
  infofusion_add_pvpython_test(SourcesMpiReader2 test_sources_mpi.py TIMEOUT 360
    ${_mpi} --ranks 2 --source reader --file "${INFOFUSION_DATA_DIR}/stroke_T1.nii.gz")
  # Fewer slices than ranks, and a volume too small to split: ranks that own nothing.
  infofusion_add_pvpython_test(SourcesMpiPhantomThin3 test_sources_mpi.py TIMEOUT 360
    ${_mpi} --ranks 3 --source phantom --dimensions 8 8 3)
  infofusion_add_pvpython_test(SourcesMpiReaderTiny3 test_sources_mpi.py TIMEOUT 360
    ${_mpi} --ranks 3 --source reader --file tiny)
  # Two ranks share the machine's two cores.
  set_tests_properties(Python.SourcesMpiPhantom2 Python.SourcesMpiReader2
    Python.SourcesMpiPhantomThin3 Python.SourcesMpiReaderTiny3 PROPERTIES PROCESSORS 2)
endif ()
if (INFOFUSION_MPIEXEC AND INFOFUSION_PVBATCH)
  # Registration solved on rank 0, the transform broadcast, each rank resampling its piece.
  infofusion_add_pvpython_test(SourcesMpiRegistration2 test_sources_mpi.py TIMEOUT 360
    ${_mpi} --ranks 2 --source registration --file "${INFOFUSION_DATA_DIR}/spm_avg152T1.nii.gz"
    --moving "${INFOFUSION_DATA_DIR}/spm_PET.nii.gz")
  set_tests_properties(Python.SourcesMpiRegistration2 PROPERTIES PROCESSORS 2)
endif ()
if (INFOFUSION_MPIEXEC AND INFOFUSION_PVBATCH)
  # A refused registration under MPI: rank 0 says why, rank 1 that rank 0 failed; no hang.
  infofusion_add_pvpython_test(SourcesMpiRegistrationBadInput2 test_sources_mpi.py TIMEOUT 360
    ${_mpi} --ranks 2 --source registration --file "${INFOFUSION_DATA_DIR}/spm_avg152T1.nii.gz"
    --moving "${INFOFUSION_DATA_DIR}/spm_PET.nii.gz" --sampling -1 --timeout 120
    # (no square bracket in these: CMake would not split the list there)
    --expect-error "SamplingPercentage = -1 is outside (0, 100"
    --expect-error "Registration failed on rank 0: SamplingPercentage = -1 is outside (0, 100")
  set_tests_properties(Python.SourcesMpiRegistrationBadInput2 PROPERTIES PROCESSORS 2)
endif ()
