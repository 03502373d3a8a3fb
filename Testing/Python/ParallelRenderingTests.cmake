# Distributed Fusion Volume rendering (issue 6): `mpiexec -n 2` and `-n 3 pvbatch` render the
# fused phantom in per-rank pieces, composited by ParaView's ordered compositing (IceT), and
# must match the serial picture. The ranks render, so the test runs under a private Xvfb.
find_program(INFOFUSION_MPIEXEC NAMES mpiexec mpirun)
find_program(INFOFUSION_PVBATCH NAMES pvbatch pvbatch-5.11)
if (INFOFUSION_MPIEXEC AND INFOFUSION_PVBATCH)
  infofusion_add_pvpython_test(ParallelFusionVolumeRendering test_parallel_fusion_volume.py
    RENDERING TIMEOUT 900
    ARGS --ranks 2 3 --mpiexec "${INFOFUSION_MPIEXEC}" --pvbatch "${INFOFUSION_PVBATCH}")
else ()
  message(STATUS "InfoFusion: no mpiexec or pvbatch; Python.ParallelFusionVolumeRendering is not added")
endif ()
