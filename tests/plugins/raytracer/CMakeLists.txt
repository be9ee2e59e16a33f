# test_raytracer: primitives, CSG, shading and the render verb of plugins/raytracer against analytic truth.
isolab_test_suite(raytracer LINKS isolab_raytracer_core)
# The primitives plugin: DocumentSceneTest makes primitive nodes with its --add-to-scene (same plugin folder).
add_dependencies(test_raytracer isolab_plugin_raytracer isolab_plugin_primitives isolab-cli)
target_compile_definitions(test_raytracer PRIVATE ISOLAB_CLI="$<TARGET_FILE:isolab-cli>")
target_compile_definitions(test_raytracer PRIVATE ISOLAB_RAYTRACER_PLUGIN_DIR="$<TARGET_FILE_DIR:isolab_plugin_raytracer>")

# The POV-Ray 3.7 comparison (its own suite, registered only when povray is installed).
add_subdirectory(povray)
