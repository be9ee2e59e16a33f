# plugins/subdivision: subdivision surfaces and curves (course notes 7; verbs subdivide and
# subdivide-curve) on libgeom's schemes (Subdivision.h, SubdivisionCurve.h). Qt-free; the panels
# are generated from the parameter tables.
isolab_add_plugin(subdivision
  SOURCES src/SubdivisionPlugin.cpp src/SubdivisionAlgorithms.cpp
  LINKS isolab::plugin_shared isolab::volume nlohmann_json::nlohmann_json
  UI_SOURCES ui/SubdivisionUi.cpp
  UI_LINKS isolab::plugin_shared_ui)

function(isolab_hook_subdivision_plugin_tests)
  if(TARGET test_plugins)
    add_dependencies(test_plugins isolab_plugin_subdivision)
  endif()
endfunction()
cmake_language(DEFER DIRECTORY ${CMAKE_SOURCE_DIR} CALL isolab_hook_subdivision_plugin_tests)
