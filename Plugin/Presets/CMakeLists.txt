# The colour preset of SPEC section 7, compiled into the plugin so that loading the
# plugin (GUI, pvpython or pvbatch) makes it available by name.
file(READ "${CMAKE_CURRENT_SOURCE_DIR}/InfoFusionBlueToRed.json" infofusion_preset_json)
configure_file("${CMAKE_CURRENT_SOURCE_DIR}/vtkInfoFusionPresetData.h.in"
  "${CMAKE_CURRENT_BINARY_DIR}/vtkInfoFusionPresetData.h" @ONLY)
vtk_module_add_module(InfoFusion::Presets
  CLASSES vtkInfoFusionPresets
  PRIVATE_HEADERS "${CMAKE_CURRENT_BINARY_DIR}/vtkInfoFusionPresetData.h")
vtk_module_include(InfoFusion::Presets PRIVATE "${CMAKE_CURRENT_BINARY_DIR}")
