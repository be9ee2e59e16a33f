# plugins/sweeps: extrusion, revolution, the general sweep and the sweep along curve nodes (verbs sweep,
# extrude, revolve, sweep-curves; docs/sweep-spec.md). The sweep spec reader and the panel come from
# plugins/shared.
isolab_add_plugin(sweeps
  SOURCES src/SweepsPlugin.cpp src/SweepAlgorithms.cpp src/SweepSupport.cpp src/CurveSweep.cpp
  LINKS isolab::plugin_shared
  UI_SOURCES ui/SweepsUi.cpp
  UI_LINKS isolab::plugin_shared_ui)

# The course's example scenes (data-synth/scenes: lamp, flume, Lego brick) ship with the plugins
# that read them.
install(DIRECTORY ${CMAKE_SOURCE_DIR}/data-synth/scenes/ DESTINATION share/isolab/scenes
  FILES_MATCHING PATTERN "*.json" PATTERN "*.md")

# test_plugins (tests/plugins) exercises these plugins through isolab-cli: build them first and
# tell it where the scenes are. Deferred because tests/ is configured after plugins/.
function(isolab_hook_spec_plugin_tests)
  if(TARGET test_plugins)
    add_dependencies(test_plugins isolab_plugin_primitives isolab_plugin_sweeps)
    target_compile_definitions(test_plugins PRIVATE ISOLAB_SCENES_DIR="${CMAKE_SOURCE_DIR}/data-synth/scenes"
      ISOLAB_PRIMITIVES_PLUGIN="$<TARGET_FILE:isolab_plugin_primitives>" ISOLAB_SWEEPS_PLUGIN="$<TARGET_FILE:isolab_plugin_sweeps>")
  endif()
endfunction()
cmake_language(DEFER DIRECTORY ${CMAKE_SOURCE_DIR} CALL isolab_hook_spec_plugin_tests)
