# ctest runs everything: GoogleTest over the core, the VTK filters from C++, and
# pvpython scripts that load the built plugin.
set(INFOFUSION_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
  "Folder with the real volumes (stroke_*.nii.gz, spm_*.nii.gz); see ../shared/data/README.md")
get_filename_component(INFOFUSION_DATA_DIR "${INFOFUSION_DATA_DIR}" ABSOLUTE)
if (NOT EXISTS "${INFOFUSION_DATA_DIR}/stroke_T1.nii.gz")
  message(WARNING "INFOFUSION_DATA_DIR=${INFOFUSION_DATA_DIR} has no stroke_T1.nii.gz: "
    "the real-data tests will fail.")
endif ()

# The cores must stay VTK- and ITK-free (the design card; TTK's CI does the same): the
# measures (Filters/Core), what every core shares (Filters/Common), the phantom's geometry
# (Filters/Sources/Core); the ray caster (Rendering/Core) below.
add_test(NAME Core.IsVtkAndItkFree
  COMMAND "${CMAKE_COMMAND}"
          "-DCORE_DIRS=${PROJECT_SOURCE_DIR}/Filters/Common|${PROJECT_SOURCE_DIR}/Filters/Core|${PROJECT_SOURCE_DIR}/Filters/Sources/Core"
          -P "${CMAKE_CURRENT_SOURCE_DIR}/CheckCoreIsVtkFree.cmake")
add_test(NAME Core.RenderingIsVtkAndItkFree
  COMMAND "${CMAKE_COMMAND}" -DCORE_DIR=${PROJECT_SOURCE_DIR}/Rendering/Core
          -P "${CMAKE_CURRENT_SOURCE_DIR}/CheckCoreIsVtkFree.cmake")

# Only the reader (Filters/IO) and the registration (Filters/Registration) include, link or
# need ITK: their sources, their CMake files and the built libraries' NEEDED entries.
find_program(READELF_EXECUTABLE NAMES readelf REQUIRED)
add_test(NAME Architecture.OnlyIoAndRegistrationLinkItk
  COMMAND "${CMAKE_COMMAND}" -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          "-DPLUGIN_DIR=${CMAKE_BINARY_DIR}/${INFOFUSION_PLUGIN_DIR}/InfoFusion"
          "-DREADELF=${READELF_EXECUTABLE}"
          -P "${CMAKE_CURRENT_SOURCE_DIR}/CheckOnlyIoAndRegistrationLinkItk.cmake")

# Rendering tests run under a private Xvfb each (see the script for why not xvfb-run -a).
find_program(XVFB_EXECUTABLE NAMES Xvfb REQUIRED)
find_program(XDPYINFO_EXECUTABLE NAMES xdpyinfo REQUIRED) # run-with-xvfb.sh waits for a client to connect
set(INFOFUSION_XVFB_RUN "${CMAKE_CURRENT_SOURCE_DIR}/run-with-xvfb.sh")

add_subdirectory(Cxx)
add_subdirectory(Python)
if (INFOFUSION_FUZZ)
  add_subdirectory(Fuzz)
endif ()

# Every proxy and property documents itself in the XML (the GUI shows it as tooltips).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME Xml.EveryPropertyIsDocumented
  COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/CheckXmlDocumentation.py"
          "${PROJECT_SOURCE_DIR}/xml")

# `cmake --install` into a folder of the build tree, then the installed plugins alone in a
# fresh pvpython (PV_PLUGIN_PATH; PV_PLUGIN_CONFIG_FILE), a pvserver with a pvpython client,
# and paraview (PV_PLUGIN_PATH; --plugin-search-paths --plugins): both load from the prefix,
# fuse the phantom, write and read a .nii.gz (Testing/Install/run_install_test.py).
find_program(PVPYTHON_EXECUTABLE NAMES pvpython pvpython-5.11 REQUIRED)
find_program(PVSERVER_EXECUTABLE NAMES pvserver pvserver-5.11 REQUIRED)
find_program(PARAVIEW_EXECUTABLE NAMES paraview REQUIRED)
add_test(NAME Install.LoadsInstalledPlugins
  COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/Install/run_install_test.py"
          --cmake "${CMAKE_COMMAND}" --build-dir "${CMAKE_BINARY_DIR}"
          --output "${CMAKE_CURRENT_BINARY_DIR}/Install.LoadsInstalledPlugins"
          --plugin-subdir "${INFOFUSION_PLUGIN_DIR}" --license "${PROJECT_SOURCE_DIR}/LICENSE"
          --pvpython "${PVPYTHON_EXECUTABLE}" --pvserver "${PVSERVER_EXECUTABLE}"
          --paraview "${PARAVIEW_EXECUTABLE}" --xvfb-run "${INFOFUSION_XVFB_RUN}"
          --readelf "${READELF_EXECUTABLE}")
set_tests_properties(Install.LoadsInstalledPlugins PROPERTIES TIMEOUT 600)
