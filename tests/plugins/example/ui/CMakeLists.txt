# test_plugins_ui: the example's panel module loaded as the application loads it, driven offscreen
# (QT_QPA_PLATFORM=offscreen: no display needed).
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_plugins_ui ${sources})
target_include_directories(test_plugins_ui PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../..)
target_link_libraries(test_plugins_ui PRIVATE isolab_test_main isolab::plugin_ui Qt5::Widgets isolab_warnings)
add_dependencies(test_plugins_ui isolab_plugin_example isolab_plugin_example_ui)
target_compile_definitions(test_plugins_ui PRIVATE
  ISOLAB_EXAMPLE_PLUGIN="$<TARGET_FILE:isolab_plugin_example>"
  ISOLAB_FIXTURE_PLUGIN_DIR="${CMAKE_CURRENT_BINARY_DIR}/../../fixture-plugins"
  ISOLAB_CLI="$<TARGET_FILE:isolab-cli>")
catch_discover_tests(test_plugins_ui EXTRA_ARGS --warn NoTests TEST_PREFIX "plugins-ui: " PROPERTIES LABELS "plugins" ENVIRONMENT "QT_QPA_PLATFORM=offscreen")
