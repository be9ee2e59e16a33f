# The Isolab plugin for ParaView 5.11 (issue 17): its own CMake project, built against ParaView's VTK
# 9.2 (libvtk*-pv5.11), never inside the main tree, whose VTK 9.1 clashes with it symbol for symbol.
# It links only Isolab's VTK-free cores, libisolab_cores.so (libvolume + libgeom, built by the main
# tree: plugins/paraview/cores). scripts/build configures it into build/<preset>/paraview:
#   cmake -S plugins/paraview -B build/release/paraview -G Ninja \
#     -DISOLAB_BUILD_DIR=build/release -DISOLAB_PYTHON3_PARAVIEW_ROOT=build/release/python3-paraview
# docs/paraview.md says how to load it in the GUI and in pvbatch.
cmake_minimum_required(VERSION 3.25)
project(IsolabParaView VERSION 0.1.0 DESCRIPTION "Isolab filters for ParaView" LANGUAGES C CXX)  # ParaView's config needs C

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(BUILD_SHARED_LIBS ON)  # a loadable plugin (paraview_add_plugin follows it) and its module

get_filename_component(ISOLAB_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)
set(ISOLAB_BUILD_DIR "" CACHE PATH "The main tree's build folder (holds lib/paraview/libisolab_cores.so)")
set(ISOLAB_PYTHON3_PARAVIEW_ROOT "" CACHE PATH "python3-paraview unpacked with dpkg-deb -x (empty: installed)")
if(NOT EXISTS "${ISOLAB_BUILD_DIR}/lib/paraview/libisolab_cores.so")
  message(FATAL_ERROR "ISOLAB_BUILD_DIR=${ISOLAB_BUILD_DIR}: no lib/paraview/libisolab_cores.so; build the main tree first "
    "(cmake --build --preset release --target isolab_cores)")
endif()

# The cores: one shared library and the std-only headers of libvolume and libgeom.
add_library(isolab_cores SHARED IMPORTED)
set_target_properties(isolab_cores PROPERTIES
  IMPORTED_LOCATION "${ISOLAB_BUILD_DIR}/lib/paraview/libisolab_cores.so"
  IMPORTED_NO_SONAME ON
  INTERFACE_INCLUDE_DIRECTORIES "${ISOLAB_SOURCE_DIR}/libvolume/include;${ISOLAB_SOURCE_DIR}/libgeom/include")
# No VTK 9.1 in a ParaView process: the cores must not need any libvtk library.
execute_process(COMMAND readelf -d "${ISOLAB_BUILD_DIR}/lib/paraview/libisolab_cores.so" OUTPUT_VARIABLE cores_dynamic)
if(cores_dynamic MATCHES "NEEDED[^\n]*\\[(lib(vtk|Qt5)[^]]*)\\]")
  message(FATAL_ERROR "libisolab_cores.so needs ${CMAKE_MATCH_1}: VTK 9.1 and Qt would be loaded into ParaView")
endif()

include(cmake/ParaViewSdk.cmake)
# Debian's Python 3.11, which ParaView is built for, not a python3 that PATH may put first (its
# VTK config imports mpi4py, python3-mpi4py).
set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python ParaView 5.11 is built for")
find_package(ParaView 5.11 REQUIRED)

# lib/isolab/paraview/IsolabParaView/ in the build folder and under the prefix (/usr/lib/isolab is
# Isolab's private library folder, packaging/CMakeLists.txt): the plugin, its filter module and
# libisolab_cores.so side by side, found through RUNPATH $ORIGIN once installed.
include(GNUInstallDirs)  # paraview_plugin_build wants its variables (headers are not installed)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib")
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib")
set(ISOLAB_PARAVIEW_PLUGIN_SUBDIR "isolab/paraview")
set(ISOLAB_PARAVIEW_PLUGIN_DIR "lib/${ISOLAB_PARAVIEW_PLUGIN_SUBDIR}/IsolabParaView")
set(CMAKE_INSTALL_RPATH "$ORIGIN")

paraview_plugin_scan(
  PLUGIN_FILES "${CMAKE_CURRENT_SOURCE_DIR}/Plugin/paraview.plugin"
  PROVIDES_PLUGINS plugins
  ENABLE_BY_DEFAULT ON)
paraview_plugin_build(
  RUNTIME_DESTINATION bin
  LIBRARY_DESTINATION lib
  LIBRARY_SUBDIRECTORY "${ISOLAB_PARAVIEW_PLUGIN_SUBDIR}"
  INSTALL_HEADERS OFF
  PLUGINS ${plugins}
  AUTOLOAD ${plugins})

include(cmake/Package.cmake)  # the optional Debian package isolab-paraview
