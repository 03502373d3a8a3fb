# InfoFusion: information-theoretic fusion of two co-registered volumes, as a
# ParaView 5.11 plugin. One folder and VTK module per pipeline stage (docs/architecture.md):
# Filters/IO (read), Filters/Registration, Filters/Sources (the phantom), Filters/Fusion
# (measure, fuse), Rendering; the mathematics lives in VTK-free cores (Filters/Core,
# Filters/Sources/Core, Rendering/Core) over Filters/Common; ParaView XML registers them.
cmake_minimum_required(VERSION 3.16)
# C as well as CXX: ParaView's config runs FindMPI and FindHDF5, which need it.
project(InfoFusion VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if (NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif ()

include(GNUInstallDirs)
include(CTest)

# Naming components keeps the configure from pulling in every VTK module (and its -dev packages).
find_package(ParaView 5.11 REQUIRED COMPONENTS RemotingCore RemotingServerManager RemotingViews VTKExtensionsCore)
find_package(ITK 5.2 REQUIRED COMPONENTS ITKCommon ITKIOImageBase ITKIONIFTI ITKIOMeta
  ITKIONRRD ITKIOGDCM ITKImageIntensity
  ITKRegistrationMethodsv4 ITKMetricsv4 ITKOptimizersv4 ITKTransform ITKImageGrid ITKSmoothing ITKImageFunction ITKImageStatistics)
find_package(Threads REQUIRED)

set(BUILD_SHARED_LIBS ON)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}")

# AddressSanitizer + UndefinedBehaviorSanitizer (scripts/sanitize.sh): every target of this
# build folder is instrumented; ParaView, VTK and ITK are not (they are only linked).
option(INFOFUSION_SANITIZE "Build with -fsanitize=address,undefined -fno-sanitize-recover=all" OFF)
# libFuzzer targets (Testing/Fuzz), clang only; with INFOFUSION_SANITIZE the objects also get
# -fsanitize=fuzzer-no-link so the fuzzers see coverage of the core.
option(INFOFUSION_FUZZ "Build the libFuzzer targets of Testing/Fuzz (needs clang)" OFF)
if (INFOFUSION_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all
    -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
  if (INFOFUSION_FUZZ)
    add_compile_options(-fsanitize=fuzzer-no-link)
  endif ()
endif ()

# The VTK-free cores: plain C++17 over raw arrays (the measures, the phantom's geometry, and
# the ray caster). Static, each linked into one module; they link InfoFusion::Common
# (Filters/Common: ParallelFor, Reduction), a VTK module without VTK dependencies that the
# plugin builds as one shared library, so its thread-count setting exists once.
add_subdirectory(Filters/Core)
add_subdirectory(Filters/Sources/Core)
add_subdirectory(Rendering/Core)

paraview_plugin_scan(
  PLUGIN_FILES      "${CMAKE_CURRENT_SOURCE_DIR}/Plugin/paraview.plugin"
                    "${CMAKE_CURRENT_SOURCE_DIR}/Plugin/Workspace/paraview.plugin"
  PROVIDES_PLUGINS  infofusion_plugins
  ENABLE_BY_DEFAULT ON
  HIDE_PLUGINS_FROM_CACHE ON)

# Each plugin in <libdir>/${PARAVIEW_PLUGIN_SUBDIR}/<plugin>/ (paraview-5.11/plugins here),
# in the build tree and installed: PV_PLUGIN_PATH=<that folder> loads both. No headers are
# installed (the plugin exports no CMake package).
set(INFOFUSION_PLUGIN_DIR "${CMAKE_INSTALL_LIBDIR}/${PARAVIEW_PLUGIN_SUBDIR}")
paraview_plugin_build(
  PLUGINS ${infofusion_plugins}
  LIBRARY_SUBDIRECTORY "${PARAVIEW_PLUGIN_SUBDIR}"
  INSTALL_HEADERS OFF
  DISABLE_XML_DOCUMENTATION ON)

# The plugin configuration file (ParaView's .plugins XML, for PV_PLUGIN_CONFIG_FILE): both
# plugins, auto-loaded, by paths relative to it. It sits one folder above the plugins, not
# among them as paraview_plugin_build(PLUGINS_FILE_NAME) would put it: ParaView loads every
# .xml file of a PV_PLUGIN_PATH folder as an XML plugin, and InfoFusion.plugins.xml there
# registers a second "InfoFusion" plugin that hides the real one's proxies.
get_filename_component(infofusion_conf_dir "${INFOFUSION_PLUGIN_DIR}" DIRECTORY)
file(RELATIVE_PATH infofusion_conf_to_plugins
  "/${infofusion_conf_dir}" "/${INFOFUSION_PLUGIN_DIR}")
set(infofusion_conf_content "<?xml version=\"1.0\"?>\n<Plugins>\n")
foreach (plugin IN LISTS infofusion_plugins)
  string(APPEND infofusion_conf_content "  <Plugin name=\"${plugin}\" "
    "filename=\"${infofusion_conf_to_plugins}/${plugin}/$<TARGET_FILE_NAME:${plugin}>\" "
    "auto_load=\"1\"/>\n")
endforeach ()
string(APPEND infofusion_conf_content "</Plugins>\n")
file(GENERATE OUTPUT "${CMAKE_BINARY_DIR}/${infofusion_conf_dir}/InfoFusion.plugins.xml"
  CONTENT "${infofusion_conf_content}")
install(FILES "${CMAKE_BINARY_DIR}/${infofusion_conf_dir}/InfoFusion.plugins.xml"
  DESTINATION "${infofusion_conf_dir}")
install(FILES LICENSE DESTINATION "${CMAKE_INSTALL_DOCDIR}")

if (BUILD_TESTING)
  add_subdirectory(Testing)
endif ()

# Google Benchmark harness (scripts/benchmark.sh); skipped where libbenchmark-dev is absent.
find_package(benchmark QUIET)
if (benchmark_FOUND)
  add_subdirectory(Benchmarks)
endif ()
