# ParaView's own distributed engine (issue 6): the plugin on a pvserver, driven by a
# pvpython client. The server renders, so the test runs under a private Xvfb.
infofusion_add_pvpython_test(ClientServer test_client_server.py RENDERING TIMEOUT 300)

# pvbatch on several MPI ranks (mpiexec -n 2 and 3): the gathered outputs of all 20 rule
# strategies equal the serial ones exactly. The ranks run one thread each.
find_program(INFOFUSION_MPIEXEC NAMES mpiexec mpirun REQUIRED)
find_program(INFOFUSION_PVBATCH NAMES pvbatch pvbatch-5.11 REQUIRED)
infofusion_add_pvpython_test(MpiFusion test_mpi_fusion.py TIMEOUT 1500
  ARGS --mpiexec "${INFOFUSION_MPIEXEC}" --pvbatch "${INFOFUSION_PVBATCH}")
set_tests_properties(Python.MpiFusion PROPERTIES PROCESSORS 2) # ranks share the two cores
