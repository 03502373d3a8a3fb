<?xml version="1.0" ?>
<!-- Played by the real paraview (pqTestUtility) after gui_setup.py. Each click in the
     pipeline browser is followed by gui_note.py, which records the source the click made
     active: both readers and the fusion filter must sit where a user sees them. The third
     click selects the fusion; the InfoFusion toolbar button then builds the workspace for
     it. Last, Filters > Alphabetical > Intensity Quantization on stroke_FLAIR, through the
     menu and the Apply button; then both readers are selected (gui_select_pair.py) and the
     button builds a second workspace with a new fusion; gui_check.py records the result. -->
<pqevents>
  <pqevent object="pqClientMainWindow/menubar/menu_View" command="activate" arguments="Python Shell" />
  <pqevent object="pqClientMainWindow/pipelineBrowserDock/pipelineBrowser" command="currentChanged" arguments="/0/0|0" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/consoleWidget" command="executeCommand" arguments="exec(open(__import__('os').environ['INFOFUSION_GUI_NOTE']).read())" />
  <pqevent object="pqClientMainWindow/pipelineBrowserDock/pipelineBrowser" command="currentChanged" arguments="/0/1|0" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/consoleWidget" command="executeCommand" arguments="exec(open(__import__('os').environ['INFOFUSION_GUI_NOTE']).read())" />
  <pqevent object="pqClientMainWindow/pipelineBrowserDock/pipelineBrowser" command="currentChanged" arguments="/0/0/0|0" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/consoleWidget" command="executeCommand" arguments="exec(open(__import__('os').environ['INFOFUSION_GUI_NOTE']).read())" />
  <pqevent object="pqClientMainWindow/InfoFusion/1QToolButton0" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow/pipelineBrowserDock/pipelineBrowser" command="currentChanged" arguments="/0/1|0" />
  <pqevent object="pqClientMainWindow/menubar" command="activate" arguments="menuFilters" />
  <pqevent object="pqClientMainWindow/menubar/menuFilters/Alphabetical" command="activate" arguments="IntensityQuantization" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/Accept" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/consoleWidget" command="executeCommand" arguments="exec(open(__import__('os').environ['INFOFUSION_GUI_NOTE']).read())" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/consoleWidget" command="executeCommand" arguments="exec(open(__import__('os').environ['INFOFUSION_GUI_SELECT_PAIR']).read())" />
  <pqevent object="pqClientMainWindow/InfoFusion/1QToolButton0" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/consoleWidget" command="executeCommand" arguments="exec(open(__import__('os').environ['INFOFUSION_GUI_CHECK']).read())" />
</pqevents>
