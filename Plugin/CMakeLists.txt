# One plugin, InfoFusion, holding the filters, the fused volume mapper, its ParaView
# representation and every server-manager XML.
set(infofusion_xml_dir "${CMAKE_CURRENT_SOURCE_DIR}/../xml")

set(infofusion_xml
  "${infofusion_xml_dir}/MedicalImageReader.xml"
  "${infofusion_xml_dir}/MultimodalHeadPhantom.xml"
  "${infofusion_xml_dir}/IntensityQuantization.xml"
  "${infofusion_xml_dir}/InformationMeasures.xml"
  "${infofusion_xml_dir}/InformationFusion.xml"
  "${infofusion_xml_dir}/MultimodalRegistration.xml"
  "${infofusion_xml_dir}/FusionVolumeRepresentation.xml")

paraview_add_plugin(InfoFusion
  VERSION "${PROJECT_VERSION}"
  REQUIRED_ON_SERVER
  MODULES InfoFusion::Filters InfoFusion::Rendering InfoFusion::Representation
    InfoFusion::Presets
  MODULE_FILES
    "${CMAKE_CURRENT_SOURCE_DIR}/../Filters/vtk.module"
    "${CMAKE_CURRENT_SOURCE_DIR}/../Rendering/vtk.module"
    "${CMAKE_CURRENT_SOURCE_DIR}/Representation/vtk.module"
    "${CMAKE_CURRENT_SOURCE_DIR}/Presets/vtk.module"
  SERVER_MANAGER_XML ${infofusion_xml}
  XML_DOCUMENTATION OFF)

# The preset ships as a file too, for ImportPresets in other sessions.
install(FILES "${CMAKE_CURRENT_SOURCE_DIR}/Presets/InfoFusionBlueToRed.json"
  DESTINATION "${CMAKE_INSTALL_DATADIR}/InfoFusion")
