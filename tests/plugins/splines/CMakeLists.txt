# test_splines: the splines plugin, headless. The STEP/IGES exchange (isolab::splines_exchange, tags
# [splines][step] and [splines][iges]); the reference files with analytic geometry and other units
# are written by OCCT itself inside the tests (TKPrim: its primitive solids). The plugin module
# (tag [splines][plugin]) through the real isolab-cli (its verbs, analytic truth, bad input) and
# through the plugin host (the editing commands and their undo).
isolab_test_suite(splines LINKS isolab::splines_exchange isolab::splines_occt TKPrim isolab::plugin_api)
target_include_directories(test_splines PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
add_dependencies(test_splines isolab_plugin_splines isolab-cli)
target_compile_definitions(test_splines PRIVATE ISOLAB_CLI="$<TARGET_FILE:isolab-cli>"
  ISOLAB_SPLINES_PLUGIN="$<TARGET_FILE:isolab_plugin_splines>")
