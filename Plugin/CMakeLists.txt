# One plugin, InfoFusion, holding a module per pipeline stage (docs/architecture.md): the
# reader and writer (IO), the registration, the phantom (Sources), the measure and fusion
# filters (Fusion), the fused volume mapper (Rendering), its ParaView representation, the
# colour preset, the VTK-free Common library they share, and every server-manager XML.
set(infofusion_xml_dir "${CMAKE_CURRENT_SOURCE_DIR}/../xml")

set(infofusion_xml
  "${infofusion_xml_dir}/MedicalImageReader.xml"
  "${infofusion_xml_dir}/MedicalImageWriter.xml"
  "${infofusion_xml_dir}/MultimodalHeadPhantom.xml"
  "${infofusion_xml_dir}/IntensityQuantization.xml"
  "${infofusion_xml_dir}/InformationMeasures.xml"
  "${infofusion_xml_dir}/InformationFusion.xml"
  "${infofusion_xml_dir}/MultimodalRegistration.xml"
  "${infofusion_xml_dir}/FusionVolumeRepresentation.xml")

paraview_add_plugin(InfoFusion
  VERSION "${PROJECT_VERSION}"
  REQUIRED_ON_SERVER
  MODULES InfoFusion::Common InfoFusion::IO InfoFusion::Registration InfoFusion::Sources
    InfoFusion::Fusion InfoFusion::Rendering InfoFusion::Representation InfoFusion::Presets
  MODULE_FILES
    "${CMAKE_CURRENT_SOURCE_DIR}/../Filters/Common/vtk.module"
    "${CMAKE_CURRENT_SOURCE_DIR}/../Filters/IO/vtk.module"
    "${CMAKE_CURRENT_SOURCE_DIR}/../Filters/Registration/vtk.module"
    "${CMAKE_CURRENT_SOURCE_DIR}/../Filters/Sources/vtk.module"
    "${CMAKE_CURRENT_SOURCE_DIR}/../Filters/Fusion/vtk.module"
    "${CMAKE_CURRENT_SOURCE_DIR}/../Rendering/vtk.module"
    "${CMAKE_CURRENT_SOURCE_DIR}/Representation/vtk.module"
    "${CMAKE_CURRENT_SOURCE_DIR}/Presets/vtk.module"
  SERVER_MANAGER_XML ${infofusion_xml}
  XML_DOCUMENTATION OFF)

# The preset ships as a file too, for ImportPresets in other sessions.
install(FILES "${CMAKE_CURRENT_SOURCE_DIR}/Presets/InfoFusionBlueToRed.json"
  DESTINATION "${CMAKE_INSTALL_DATADIR}/InfoFusion")
