# pvpython tests: each script loads the built plugin and checks real outputs.
find_program(PVPYTHON_EXECUTABLE NAMES pvpython pvpython-5.11 REQUIRED)

set(INFOFUSION_PLUGIN_FILE
  "${CMAKE_BINARY_DIR}/${INFOFUSION_PLUGIN_DIR}/InfoFusion/InfoFusion.so")

# infofusion_add_pvpython_test(<name> <script> [RENDERING] [ARGS ...])
# RENDERING runs it under a private Xvfb (rendering is X11 only here).
function (infofusion_add_pvpython_test name script)
  cmake_parse_arguments(arg "RENDERING" "TIMEOUT" "ARGS" ${ARGN})
  set(command "${PVPYTHON_EXECUTABLE}" --force-offscreen-rendering
    "${CMAKE_CURRENT_SOURCE_DIR}/${script}"
    --plugin "${INFOFUSION_PLUGIN_FILE}" --data "${INFOFUSION_DATA_DIR}"
    --output "${CMAKE_CURRENT_BINARY_DIR}/${name}" ${arg_ARGS})
  if (arg_RENDERING)
    set(command "${INFOFUSION_XVFB_RUN}" ${command})
  endif ()
  add_test(NAME "Python.${name}" COMMAND ${command})
  if (NOT arg_TIMEOUT)
    set(arg_TIMEOUT 600)
  endif ()
  # 77: the test (or part of it) needs ../shared/data, which is absent
  # (infofusion_testing.SKIP_RETURN_CODE): reported as skipped, with the reason it printed.
  set_tests_properties("Python.${name}" PROPERTIES TIMEOUT ${arg_TIMEOUT} SKIP_RETURN_CODE 77
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_SOURCE_DIR};INFOFUSION_NUM_THREADS=2")
endfunction ()

include("${CMAKE_CURRENT_SOURCE_DIR}/FilterTests.cmake")
include("${CMAKE_CURRENT_SOURCE_DIR}/ReaderTests.cmake")
include("${CMAKE_CURRENT_SOURCE_DIR}/WriterTests.cmake")
include("${CMAKE_CURRENT_SOURCE_DIR}/PhantomTests.cmake")
include("${CMAKE_CURRENT_SOURCE_DIR}/RegistrationTests.cmake")
include("${CMAKE_CURRENT_SOURCE_DIR}/ReliabilityTests.cmake")
include("${CMAKE_CURRENT_SOURCE_DIR}/RenderingTests.cmake")
include("${CMAKE_CURRENT_SOURCE_DIR}/WorkspaceTests.cmake")
include("${CMAKE_CURRENT_SOURCE_DIR}/ParallelTests.cmake")
include("${CMAKE_CURRENT_SOURCE_DIR}/SourcesTests.cmake")
include("${CMAKE_CURRENT_SOURCE_DIR}/ParallelRenderingTests.cmake")

# "Fusion Volume" draws as soon as it is picked, with B's per-array transfer functions, and
# its properties panel (issue 12, items 1-3): from pvpython, and in the real paraview, where
# the representation toolbar picks it (gui_fusion_volume/).
infofusion_add_pvpython_test(FusionVolumeDefaults test_fusion_volume_defaults.py RENDERING)
add_test(NAME Gui.FusionVolumePanel
  COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/gui_fusion_volume/run_panel_test.py"
          --paraview "${PARAVIEW_EXECUTABLE}" --xvfb-run "${INFOFUSION_XVFB_RUN}"
          --plugin-dir "${CMAKE_BINARY_DIR}/${INFOFUSION_PLUGIN_DIR}"
          --output "${CMAKE_CURRENT_BINARY_DIR}/Gui.FusionVolumePanel" --timeout 300)
set_tests_properties(Gui.FusionVolumePanel PROPERTIES TIMEOUT 360)
include("${CMAKE_CURRENT_SOURCE_DIR}/GuiTests.cmake")
# The workspace's titles, legends and middle slices, from their pixels (issue 12, item 4).
infofusion_add_pvpython_test(WorkspaceLook test_workspace_look.py RENDERING)
