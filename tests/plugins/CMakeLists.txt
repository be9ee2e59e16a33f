# test_plugins: one folder per plugin folder of plugins/: api (the plugin host through the same
# registry and loader users get, the scene tree, the plugin verbs of isolab-cli, the real binary),
# shared (the spec reader), example, implicit, primitives, sweeps, subdivision. The ray tracer has its own suite
# (raytracer/, with the POV-Ray comparison in raytracer/povray).
isolab_test_suite(plugins DIRS api shared example implicit primitives sweeps subdivision
  LINKS isolab::plugin_api isolab::plugin_shared isolab::volume)
target_include_directories(test_plugins PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# Test-only plugins, in a folder of their own (never in the real plugin folder): one good, and one
# each of the failures the host must survive.
set(fixture_dir ${CMAKE_CURRENT_BINARY_DIR}/fixture-plugins)
foreach(fixture good wrong_api no_entry throws invalid)
  isolab_add_plugin(fixture_${fixture} SOURCES api/fixtures/${fixture}.cpp OUTPUT_DIRECTORY ${fixture_dir} NO_INSTALL)
  add_dependencies(test_plugins isolab_plugin_fixture_${fixture})
endforeach()
add_dependencies(test_plugins isolab_plugin_example isolab_plugin_implicit isolab-cli)
target_compile_definitions(test_plugins PRIVATE
  ISOLAB_EXAMPLE_PLUGIN="$<TARGET_FILE:isolab_plugin_example>"
  ISOLAB_FIXTURE_PLUGIN_DIR="${fixture_dir}"
  ISOLAB_CLI="$<TARGET_FILE:isolab-cli>")

if(TARGET isolab_plugin_ui AND TARGET isolab_plugin_example_ui)
  add_subdirectory(example/ui)
endif()
add_subdirectory(raytracer)
# test_splines: the splines plugin's exchange library (STEP, IGES through OCCT).
add_subdirectory(splines)
# test_radiosity: the radiosity plugin (issue 14).
add_subdirectory(radiosity)
# test_animation: the animation plugin (issue 15).
add_subdirectory(animation)
