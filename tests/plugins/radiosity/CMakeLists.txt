# test_radiosity: form factors, solvers and the radiosity verb of plugins/radiosity against
# analytic truth (Howell's catalogue, the furnace, the direct solution, the Cornell box).
isolab_test_suite(radiosity LINKS isolab_radiosity_core)
add_dependencies(test_radiosity isolab_plugin_radiosity isolab_plugin_primitives isolab-cli)
target_compile_definitions(test_radiosity PRIVATE ISOLAB_CLI="$<TARGET_FILE:isolab-cli>"
  ISOLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(test_radiosity PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
