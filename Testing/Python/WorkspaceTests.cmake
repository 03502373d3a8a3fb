# The five-view workspace (thesis figure 3.8), the GUI, and the 16-strategy contact sheet.
infofusion_add_pvpython_test(Workspace test_workspace.py RENDERING)
infofusion_add_pvpython_test(ContactSheetStroke contact_sheet_stroke.py RENDERING
  ARGS --fused-representation "Fusion Volume")
# AUTO's default output on the real-data table's pairs (issue 11): a slice and 3D each. It
# needs ../shared/data and exits 77 (skipped) without it.
infofusion_add_pvpython_test(ContactSheetAuto contact_sheet_auto.py RENDERING)

# The real paraview executable: both plugins load, the stroke pair's readers and the fusion
# sit in the pipeline browser, the fused volume is drawn, and the InfoFusion toolbar button
# builds the workspace (Testing/Python/gui/).
find_program(PARAVIEW_EXECUTABLE NAMES paraview REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME Gui.FusionWorkspace
  COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/gui/run_gui_test.py"
          --paraview "${PARAVIEW_EXECUTABLE}" --xvfb-run "${INFOFUSION_XVFB_RUN}"
          --plugin-dir "${CMAKE_BINARY_DIR}/${INFOFUSION_PLUGIN_DIR}"
          --data "${INFOFUSION_DATA_DIR}" --output "${CMAKE_CURRENT_BINARY_DIR}/Gui.FusionWorkspace"
          --timeout 400 --require-fusion-volume)
set_tests_properties(Gui.FusionWorkspace PROPERTIES TIMEOUT 450 SKIP_RETURN_CODE 77)
