# Golden files (tests/data, listed in tests/data/golden.json): isolab_golden regenerates them with the
# built programs and compares them with the files in the tree (tolerances in Golden.cpp and
# tests/data/README.md); test_golden runs that for every file, isolab-golden is the command behind
# scripts/golden [--update]. Neither is installed.
add_library(isolab_golden STATIC Golden.cpp GoldenSession.cpp)
target_include_directories(isolab_golden PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/tests/support)
target_link_libraries(isolab_golden PUBLIC isolab::geom isolab::volume PRIVATE nlohmann_json::nlohmann_json isolab_warnings)
if(TARGET isolab_app_core)
  # The session entry is written by the app's own session writer.
  target_link_libraries(isolab_golden PRIVATE isolab_app_core)
  target_compile_definitions(isolab_golden PUBLIC ISOLAB_GOLDEN_SESSION)
endif()
set(golden_programs isolab-cli isolab-synth isolab_plugin_raytracer isolab_plugin_primitives)
set(golden_definitions ISOLAB_CLI="$<TARGET_FILE:isolab-cli>" ISOLAB_SYNTH="$<TARGET_FILE:isolab-synth>"
  ISOLAB_PLUGIN_DIR="$<TARGET_FILE_DIR:isolab_plugin_raytracer>")

add_executable(isolab-golden tool/GoldenMain.cpp)
target_link_libraries(isolab-golden PRIVATE isolab_golden isolab_warnings)
# test_golden has ISOLAB_TEST_DATA_DIR from isolab_test_main; the tool gets the same folder.
target_compile_definitions(isolab-golden PRIVATE ${golden_definitions} ISOLAB_TEST_DATA_DIR="${CMAKE_SOURCE_DIR}/tests/data")
add_dependencies(isolab-golden ${golden_programs})

isolab_test_suite(golden LINKS isolab_golden isolab::plugin_api)
target_compile_definitions(test_golden PRIVATE ${golden_definitions})
if(TARGET isolab_app_core)
  target_link_libraries(test_golden PRIVATE isolab_app_core)
endif()
add_dependencies(test_golden ${golden_programs})
