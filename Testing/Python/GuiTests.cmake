# GUI tests of the whole paraview window (issue 12, item 8).
#
# Gui.FirstHour: a new user's first hour in the real paraview under Xvfb, by its menus,
# toolbars, dialogs and panels only (gui_first_hour/first_hour.xml): File > Open the stroke
# pair, Filters > InfoFusion > Information Fusion (InputA, InputB), Fusion Volume in the
# representation toolbar, B's colour map in the editor the panel opens, cropping, and
# File > Save Data as .nii.gz. It captures the screen after each step (xwd, x11-apps) and
# checks the fused volume is drawn, B's editor shown, and the saved file read back. Needs
# ../shared/data (77, skipped, without it). Its pictures are the README's GUI walk-through
# (docs/images/gui-*.png; run_first_hour_test.py --images docs/images writes them anew).
find_program(PARAVIEW_EXECUTABLE NAMES paraview REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME Gui.FirstHour
  COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/gui_first_hour/run_first_hour_test.py"
          --paraview "${PARAVIEW_EXECUTABLE}" --pvpython "${PVPYTHON_EXECUTABLE}"
          --xvfb-run "${INFOFUSION_XVFB_RUN}" --plugin-dir "${CMAKE_BINARY_DIR}/${INFOFUSION_PLUGIN_DIR}"
          --data "${INFOFUSION_DATA_DIR}" --output "${CMAKE_CURRENT_BINARY_DIR}/Gui.FirstHour"
          --timeout 480)
set_tests_properties(Gui.FirstHour PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
