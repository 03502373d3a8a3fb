<?xml version="1.0" ?>
<!-- Played by the real paraview after panel_setup.py: "Fusion Volume" picked in the
     representation toolbar, as a user does; the properties panel then shows model B's
     group (InfoFusionModelB), Shade and UseCropping, and, once cropping is on, the
     cropping box; the model B button opens B's colour map editor with its opacity curve.
     panel_check.py records the proxies and the view. A failed pqcheck makes paraview
     exit non-zero. -->
<pqevents>
  <pqevent object="pqClientMainWindow/menubar/menu_View" command="activate" arguments="Python Shell" />
  <pqevent object="pqClientMainWindow/representationToolbar/displayRepresentation/comboBox" command="activated" arguments="Fusion Volume" />
  <pqcheck object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/DisplayFrame/ProxyPanel/InfoFusionModelB" property="visible" arguments="true" />
  <pqcheck object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/DisplayFrame/ProxyPanel/InfoFusionModelB/EditModelBColorMap" property="enabled" arguments="true" />
  <pqcheck object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/DisplayFrame/ProxyPanel/Shade" property="visible" arguments="true" />
  <pqcheck object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/DisplayFrame/ProxyPanel/Specular" property="visible" arguments="true" />
  <pqcheck object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/DisplayFrame/ProxyPanel/UseCropping" property="visible" arguments="true" />
  <pqcheck object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/DisplayFrame/ProxyPanel/InteractiveBox" property="visible" arguments="false" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/DisplayFrame/ProxyPanel/UseCropping/CheckBox" command="set_boolean" arguments="true" />
  <pqcheck object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/DisplayFrame/ProxyPanel/InteractiveBox" property="visible" arguments="true" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/DisplayFrame/ProxyPanel/UseCropping/CheckBox" command="set_boolean" arguments="false" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/DisplayFrame/ProxyPanel/InfoFusionModelB/EditModelBColorMap" command="activate" arguments="" />
  <pqcheck object="pqClientMainWindow/InfoFusionModelBColorMapEditor" property="visible" arguments="true" />
  <pqcheck object="pqClientMainWindow/InfoFusionModelBColorMapEditor/ScrollArea/qt_scrollarea_viewport/Properties" property="visible" arguments="true" />
  <pqcheck object="pqClientMainWindow/InfoFusionModelBColorMapEditor/ScrollArea/qt_scrollarea_viewport/Properties/ColorOpacityEditor/OpacityEditor" property="visible" arguments="true" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/consoleWidget" command="executeCommand" arguments="exec(open(__import__('os').environ['INFOFUSION_PANEL_CHECK']).read())" />
</pqevents>
