cmake_minimum_required(VERSION 3.25)
# C as well as C++: ITK's HDF5 module runs a C try_compile.
project(Isolab VERSION 0.1.0 DESCRIPTION "Medical volume visualisation and 3D modelling" LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(ISOLAB_BUILD_TESTS "Build the Catch2 test suites" ON)
option(ISOLAB_BUILD_APP "Build the Qt/VTK application" ON)
option(ISOLAB_BUILD_BENCH "Build the benchmarks in bench/" ON)
option(ISOLAB_USE_CCACHE "Use ccache when it is installed" ON)

if(ISOLAB_USE_CCACHE)
  find_program(ISOLAB_CCACHE ccache)
  if(ISOLAB_CCACHE)
    set(CMAKE_C_COMPILER_LAUNCHER ${ISOLAB_CCACHE})
    set(CMAKE_CXX_COMPILER_LAUNCHER ${ISOLAB_CCACHE})
  endif()
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake /usr/lib/x86_64-linux-gnu/cmake/OpenVDB)
include(IsolabHelpers)

# The real libraries, all from Debian 12 packages (DESIGN.md). Each target links only what it uses.
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)
find_package(PNG 1.6 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# CLI11 (libcli11-dev): isolab-cli's command-line parsing, header-only; its options are generated from the
# algorithms' parameter tables (app/isolab-cli/CommandLine.h).
find_package(CLI11 2.1 CONFIG REQUIRED)
find_package(ITK 5.2 REQUIRED COMPONENTS ITKCommon ITKIOImageBase ITKIONIFTI ITKIONRRD ITKIOMeta ITKIOGDCM
  ITKRegionGrowing ITKConnectedComponents ITKBinaryMathematicalMorphology ITKDistanceMap)
find_package(GDCM 3 REQUIRED)
find_package(OpenMesh REQUIRED)
# OpenVDB's FindOpenVDB defines TBB::tbb itself unless TBB's config was loaded first (VTK loads it too).
find_package(TBB CONFIG REQUIRED)
find_package(OpenVDB REQUIRED)
find_package(glfw3 3.3 REQUIRED)
if(ISOLAB_BUILD_APP OR ISOLAB_BUILD_BENCH)
  find_package(Qt5 5.15 REQUIRED COMPONENTS Core Gui Widgets Test)
  find_package(VTK 9.1 REQUIRED COMPONENTS
    CommonCore CommonDataModel CommonExecutionModel FiltersCore ImagingCore IOImage
    RenderingCore RenderingOpenGL2 RenderingImage RenderingAnnotation InteractionStyle
    InteractionWidgets GUISupportQt RenderingFreeType RenderingVolume RenderingVolumeOpenGL2)
endif()

add_subdirectory(libgeom)
add_subdirectory(libvolume)
add_subdirectory(data-synth)
add_subdirectory(plugins)
add_subdirectory(app)
if(ISOLAB_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(ISOLAB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(packaging)

# DESIGN.md "Boundaries": the cores never link Qt or VTK.
isolab_forbid_gui_links(isolab_geom isolab_volume isolab_synth)
