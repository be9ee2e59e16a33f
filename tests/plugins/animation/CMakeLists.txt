# test_animation: skeletons, BVH motion capture (against Assimp's reader), inverse kinematics,
# skinning and cloth of plugins/animation against analytic truth.
find_package(assimp REQUIRED)
find_package(TinyGLTF REQUIRED)
isolab_test_suite(animation LINKS isolab_animation_core isolab::volume assimp::assimp PkgConfig::ISOLAB_FFMPEG TinyGLTF::TinyGLTF)
target_compile_definitions(test_animation PRIVATE ISOLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_animation isolab_plugin_animation isolab_plugin_raytracer isolab-cli)
target_compile_definitions(test_animation PRIVATE ISOLAB_CLI="$<TARGET_FILE:isolab-cli>"
  ISOLAB_ANIMATION_PLUGIN="$<TARGET_FILE:isolab_plugin_animation>")
