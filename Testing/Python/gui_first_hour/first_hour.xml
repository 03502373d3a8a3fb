<?xml version="1.0" ?>
<!-- A new user's first hour in the real paraview window (issue 12, item 8), played by
     pqTestUtility (paraview's test-script option) with no start-up script: File > Open the
     stroke pair ($PARAVIEW_DATA_ROOT is the data-directory option), Filters > InfoFusion >
     Information Fusion with InputA and InputB chosen in ParaView's input dialog, Fusion
     Volume in the representation toolbar, B's colour map (the panel's model B button, then
     a preset in the editor it opens), cropping in the panel, and File > Save Data as
     .nii.gz ($PARAVIEW_TEST_ROOT is the test-directory option). After each step,
     first_hour_shell.snap(step), typed into the (hidden) Python shell, records the GUI's
     state and captures the screen; run_first_hour_test.py judges them. A failed pqcheck
     makes paraview exit non-zero. -->
<pqevents>
  <!-- 1. Open the two volumes. -->
  <pqevent object="pqClientMainWindow/menubar" command="activate" arguments="menu_File" />
  <pqevent object="pqClientMainWindow/menubar/menu_File" command="activate" arguments="actionFileOpen" />
  <pqevent object="pqClientMainWindow/FileOpenDialog" command="filesSelected" arguments="$PARAVIEW_DATA_ROOT/stroke_T1.nii.gz" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/Accept" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow/menubar" command="activate" arguments="menu_File" />
  <pqevent object="pqClientMainWindow/menubar/menu_File" command="activate" arguments="actionFileOpen" />
  <pqevent object="pqClientMainWindow/FileOpenDialog" command="filesSelected" arguments="$PARAVIEW_DATA_ROOT/stroke_FLAIR.nii.gz" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/Accept" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow" command="process_events" arguments="2000" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/consoleWidget" command="executeCommand" arguments="import first_hour_shell; first_hour_shell.snap('1-opened')" />
  <!-- 2. Add the fusion: A selected in the pipeline browser, the filter from its menu
       category; ParaView's input dialog has A as InputA; InputB gets B by a click. -->
  <pqevent object="pqClientMainWindow/pipelineBrowserDock/pipelineBrowser" command="currentChanged" arguments="/0/0|0" />
  <pqevent object="pqClientMainWindow/menubar" command="activate" arguments="menuFilters" />
  <pqevent object="pqClientMainWindow/menubar/menuFilters/InfoFusion" command="activate" arguments="InformationFusion" />
  <pqevent object="pqClientMainWindow/SelectInputDialog/buttonFrame/InputB" command="set_boolean" arguments="true" />
  <pqevent object="pqClientMainWindow/SelectInputDialog/pipelineView" command="mousePress" arguments="1,1,0,60,8,/0:0/1:0" />
  <pqevent object="pqClientMainWindow/SelectInputDialog/pipelineView" command="mouseRelease" arguments="1,0,0,60,8,/0:0/1:0" />
  <pqevent object="pqClientMainWindow" command="process_events" arguments="2000" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/consoleWidget" command="executeCommand" arguments="import first_hour_shell; first_hour_shell.snap('2-inputs')" />
  <pqevent object="pqClientMainWindow/SelectInputDialog/buttonBox/1QPushButton0" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/Accept" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow" command="process_events" arguments="2000" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/consoleWidget" command="executeCommand" arguments="import first_hour_shell; first_hour_shell.snap('3-fusion')" />
  <!-- 3. Fusion Volume from the representation toolbar. The view keeps the camera that
       the outline was shown with; the stroke T1 is oblique, and ParaView 5.11 frames an
       oblique image's outline apart from where volumes draw it: Reset Camera, as a user
       does. The Properties section is folded so the panel shows the Display section. -->
  <pqevent object="pqClientMainWindow/representationToolbar/displayRepresentation/comboBox" command="activated" arguments="Fusion Volume" />
  <pqcheck object="pqClientMainWindow/representationToolbar/displayRepresentation/comboBox" property="currentText" arguments="Fusion Volume" />
  <pqevent object="pqClientMainWindow" command="process_events" arguments="2000" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/consoleWidget" command="executeCommand" arguments="import first_hour_shell; first_hour_shell.snap('4-picked')" />
  <pqevent object="pqClientMainWindow/cameraToolbar/actionResetCamera" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesButtons/PropertiesButton/icon" command="mousePress" arguments="1,1,0,10,9" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesButtons/PropertiesButton/icon" command="mouseRelease" arguments="1,0,0,10,9" />
  <pqcheck object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/DisplayFrame/ProxyPanel/InfoFusionModelB" property="visible" arguments="true" />
  <pqevent object="pqClientMainWindow" command="process_events" arguments="2000" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/consoleWidget" command="executeCommand" arguments="import first_hour_shell; first_hour_shell.snap('5-fusion-volume')" />
  <!-- 4. B's colour map: the panel's model B button opens ParaView's colour map editor on
       B's array (the panel's search box shows the group); a preset from its list. -->
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/SearchBox/SearchLineEdit" command="set_string" arguments="Model B" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/DisplayFrame/ProxyPanel/InfoFusionModelB/EditModelBColorMap" command="activate" arguments="" />
  <pqcheck object="pqClientMainWindow/InfoFusionModelBColorMapEditor" property="visible" arguments="true" />
  <pqcheck object="pqClientMainWindow/InfoFusionModelBColorMapEditor/ScrollArea/qt_scrollarea_viewport/Properties/ColorOpacityEditor/OpacityEditor" property="visible" arguments="true" />
  <pqevent object="pqClientMainWindow/InfoFusionModelBColorMapEditor/ScrollArea/qt_scrollarea_viewport/Properties/ColorOpacityEditor/DefaultPresetsComboBox" command="activated" arguments="Inferno (matplotlib)" />
  <pqevent object="pqClientMainWindow" command="process_events" arguments="2000" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/consoleWidget" command="executeCommand" arguments="import first_hour_shell; first_hour_shell.snap('6-model-b-editor')" />
  <pqevent object="pqClientMainWindow/InfoFusionModelBColorMapEditor/1QDialogButtonBox0/1QPushButton0" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow" command="process_events" arguments="2000" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/consoleWidget" command="executeCommand" arguments="import first_hour_shell; first_hour_shell.snap('7-model-b-edited')" />
  <!-- 5. Crop: Use Cropping, then the box's Z in the panel (position and scale of the
       volume's bounds), which leaves the brain below its middle. -->
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/SearchBox/SearchLineEdit" command="set_string" arguments="Cropping" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/DisplayFrame/ProxyPanel/UseCropping/CheckBox" command="set_boolean" arguments="true" />
  <pqcheck object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/DisplayFrame/ProxyPanel/InteractiveBox" property="visible" arguments="true" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/DisplayFrame/ProxyPanel/InteractiveBox/translateZ" command="set_string" arguments="-57.3" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/DisplayFrame/ProxyPanel/InteractiveBox/scaleZ" command="set_string" arguments="0.36" />
  <pqevent object="pqClientMainWindow" command="process_events" arguments="2000" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/consoleWidget" command="executeCommand" arguments="import first_hour_shell; first_hour_shell.snap('8-cropped')" />
  <!-- 6. Save as .nii.gz: File > Save Data, the file name, Array Name = Fused in the
       Medical Image Writer's options. -->
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/SearchBox/SearchLineEdit" command="set_string" arguments="" />
  <pqevent object="pqClientMainWindow/menubar" command="activate" arguments="menu_File" />
  <pqevent object="pqClientMainWindow/menubar/menu_File" command="activate" arguments="actionFileSaveData" />
  <pqevent object="pqClientMainWindow/FileSaveDialog" command="remove" arguments="$PARAVIEW_TEST_ROOT/fused.nii.gz" />
  <pqevent object="pqClientMainWindow/FileSaveDialog" command="filesSelected" arguments="$PARAVIEW_TEST_ROOT/fused.nii.gz" />
  <pqevent object="pqClientMainWindow/WriterSettingsDialog/scrollArea/qt_scrollarea_viewport/Container/ProxyWidget/ArrayName/ComboBox" command="activated" arguments="Fused" />
  <pqcheck object="pqClientMainWindow/WriterSettingsDialog/scrollArea/qt_scrollarea_viewport/Container/ProxyWidget/ArrayName/ComboBox" property="currentText" arguments="Fused" />
  <pqevent object="pqClientMainWindow" command="process_events" arguments="2000" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/consoleWidget" command="executeCommand" arguments="import first_hour_shell; first_hour_shell.snap('9-save')" />
  <pqevent object="pqClientMainWindow/WriterSettingsDialog/widget/OKButton" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow" command="process_events" arguments="2000" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/consoleWidget" command="executeCommand" arguments="import first_hour_shell; first_hour_shell.snap('10-saved')" />
</pqevents>
