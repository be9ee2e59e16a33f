# plugins/splines: Bezier, B-spline and NURBS curves and surfaces (course notes 5 and 6). The plugin
# module itself (nodes, verbs, panels) is added here later; this folder holds so far its exchange
# library alone.

# --- Exchange: STEP and IGES through Open CASCADE (issue 12) --------------------------------------
# isolab::splines_exchange is a static, Qt- and VTK-free library (README.md, "Exchange"). Open
# CASCADE stays inside it: its headers only in src/exchange/*.cpp (and the private OcctConvert.h),
# its libraries linked PRIVATE, so the public headers (include/isolab/splines) name only libgeom
# types. It is linked into the tests and the fuzz target only, so no installed program links OCCT
# yet (the .deb's Depends are unchanged until the plugin module links this library).
#
# OCCT 7.6 (Debian 12 libocct-data-exchange-dev, scripts/setup) ships a CMake config. Two of its
# habits are tamed here:
#  - it appends compile definitions (OCC_CONVERT_SIGNALS, HAVE_TK, ...) to the directory of the
#    find_package call for RelWithDebInfo builds (the dev preset): saved and restored around it;
#  - it defines its imported targets only on the first find_package in a configure run
#    (OpenCASCADE_ALREADY_INCLUDED): GLOBAL makes them visible to tests/ and tests/fuzz as well.
# The components are those the exchange targets link (TKXCAF pulls TKService and TKV3d); never Draw.
get_directory_property(isolab_splines_saved_defs COMPILE_DEFINITIONS)
# No version in the call: OCCT's version file accepts only the exact version (7.6.3), so 7.6.x is
# checked by hand.
find_package(OpenCASCADE CONFIG REQUIRED GLOBAL
  COMPONENTS FoundationClasses ModelingData ModelingAlgorithms Visualization ApplicationFramework DataExchange)
if(OpenCASCADE_VERSION VERSION_LESS 7.6 OR OpenCASCADE_VERSION VERSION_GREATER_EQUAL 7.7)
  message(FATAL_ERROR "plugins/splines: Open CASCADE 7.6 is required (found ${OpenCASCADE_VERSION}); run scripts/setup")
endif()
set_directory_properties(PROPERTIES COMPILE_DEFINITIONS "${isolab_splines_saved_defs}")

# OCCT's targets carry no include folder: isolab::splines_occt bundles it (as a system folder, so
# OCCT's warnings are not ours) with the libraries the exchange code uses. Linked PRIVATE by the
# library, and by the tests that write reference files with OCCT itself.
add_library(isolab_splines_occt INTERFACE)
add_library(isolab::splines_occt ALIAS isolab_splines_occt)
target_include_directories(isolab_splines_occt SYSTEM INTERFACE ${OpenCASCADE_INCLUDE_DIR})
# XCAF (TKXDESTEP, TKXDEIGES, TKXCAF, TKLCAF) carries the shapes' names in both formats.
target_link_libraries(isolab_splines_occt INTERFACE
  TKXDESTEP TKXDEIGES TKSTEP TKIGES TKXSBase TKXCAF TKLCAF TKCAF TKCDF
  TKMesh TKTopAlgo TKBRep TKGeomAlgo TKGeomBase TKG3d TKG2d TKMath TKernel)  # TKMesh: OcctPeer's BRepMesh

file(GLOB isolab_splines_exchange_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/exchange/*.cpp)
isolab_library(isolab_splines_exchange isolab::splines_exchange
  SOURCES ${isolab_splines_exchange_sources}
  PUBLIC_LINKS isolab::geom
  PRIVATE_LINKS isolab::splines_occt)
# DESIGN.md "Boundaries": plugin compute code never links Qt or VTK.
isolab_forbid_gui_links(isolab_splines_exchange)

# --- The plugin module (issue 12): splines.so and its panels splines.ui.so -----------------------
# Algorithms (curve, surface, tessellate, convert-splines, evaluate, insert-knot, elevate-degree,
# refine-knots), the STEP/IGES scene importer and exporter; README.md has the table. The module
# links the exchange library, so the installed plugin links OCCT's runtime libraries (the .deb's
# Depends come from dpkg-shlibdeps: libocct-data-exchange-7.6 and the others it needs).
file(GLOB isolab_splines_plugin_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/plugin/*.cpp)
isolab_add_plugin(splines
  SOURCES ${isolab_splines_plugin_sources}
  LINKS isolab::splines_exchange isolab::plugin_shared
  UI_SOURCES ui/SplinesUi.cpp
  UI_LINKS isolab::plugin_shared_ui)
