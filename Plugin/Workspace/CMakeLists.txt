# InfoFusionWorkspace: a client-only Qt plugin (a toolbar button, and the Fusion Volume's
# model B widget in the properties panel), kept apart from the InfoFusion plugin so
# pvpython, pvbatch and pvserver never need Qt to load the filters.
# The top level asks ParaView for the server-side modules only; the Qt ones (and the
# packages their link interfaces name) are found here, as global targets because the
# top level's imported ParaView targets name them.
set(CMAKE_FIND_PACKAGE_TARGETS_GLOBAL ON)
find_package(ParaView REQUIRED COMPONENTS pqApplicationComponents pqPython)
# VTK modules in the Qt components' link interfaces whose packages ParaView does not seek.
find_package(VTK REQUIRED COMPONENTS libxml2 hdf5 xdmf2 netcdf)
find_package(Boost REQUIRED)   # VTK::vtkxdmfcore names Boost::boost; VTK seeks it for xdmf3 only
find_package(Qt5 REQUIRED COMPONENTS Core Widgets)

paraview_plugin_add_action_group(
  CLASS_NAME pqInfoFusionWorkspaceActions
  GROUP_NAME "ToolBar/InfoFusion"
  INTERFACES workspace_interfaces
  SOURCES workspace_sources)

# The properties panel's "Fusion Volume: Model B" group (panel_widget="InfoFusionModelB" in
# xml/FusionVolumeRepresentation.xml): B's colour map editor.
paraview_plugin_add_property_widget(
  KIND GROUP_WIDGET
  TYPE "InfoFusionModelB"
  CLASS_NAME pqFusionModelBWidget
  INTERFACES model_b_interfaces
  SOURCES model_b_sources)

paraview_add_plugin(InfoFusionWorkspace
  VERSION "${PROJECT_VERSION}"
  REQUIRED_ON_CLIENT
  UI_INTERFACES ${workspace_interfaces} ${model_b_interfaces}
  SOURCES
    pqInfoFusionWorkspaceActions.cxx
    pqInfoFusionWorkspaceActions.h
    pqFusionModelBWidget.cxx
    pqFusionModelBWidget.h
    ${workspace_sources}
    ${model_b_sources}
  XML_DOCUMENTATION OFF)
target_link_libraries(InfoFusionWorkspace
  PRIVATE ParaView::pqApplicationComponents ParaView::pqPython ParaView::RemotingCore
    ParaView::RemotingViews Qt5::Widgets)
# The model B widget asks the representation proxy what vtkSMFusionVolumeRepresentationProxy
# asks (Representation/FusionVolumeProxyQueries.h, inline: nothing more to link).
target_include_directories(InfoFusionWorkspace
  PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/../Representation")

# The Python module sits in python/ beside the plugin library: the button finds it there,
# and ParaView does not try to load it as a plugin (it loads *.py files of PV_PLUGIN_PATH).
set(workspace_python_dir "${CMAKE_BINARY_DIR}/${INFOFUSION_PLUGIN_DIR}/InfoFusionWorkspace/python")
add_custom_command(
  OUTPUT "${workspace_python_dir}/infofusion_workspace.py"
  COMMAND "${CMAKE_COMMAND}" -E copy_if_different
          "${CMAKE_CURRENT_SOURCE_DIR}/infofusion_workspace.py"
          "${workspace_python_dir}/infofusion_workspace.py"
  DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/infofusion_workspace.py"
  COMMENT "Copying infofusion_workspace.py beside the InfoFusionWorkspace plugin")
add_custom_target(InfoFusionWorkspacePython ALL
  DEPENDS "${workspace_python_dir}/infofusion_workspace.py")
add_dependencies(InfoFusionWorkspace InfoFusionWorkspacePython)
install(FILES infofusion_workspace.py
  DESTINATION "${INFOFUSION_PLUGIN_DIR}/InfoFusionWorkspace/python")
