isolab_test_suite(libgeom LINKS isolab::geom)
# MeshIOFilesTest's OFF-through-the-CLI case runs the real isolab-cli and example plugin when they
# are built, and says it is skipped otherwise: test_libgeom stays a libgeom-only build.
if(TARGET isolab-cli AND TARGET isolab_plugin_example)
  target_compile_definitions(test_libgeom PRIVATE
    ISOLAB_CLI="$<TARGET_FILE:isolab-cli>" ISOLAB_EXAMPLE_PLUGIN="$<TARGET_FILE:isolab_plugin_example>")
endif()
