isolab_test_suite(libgeom LINKS isolab::geom)
# MeshIOFilesTest's OFF-through-the-CLI case runs the real isolab-cli and example plugin when they
# are built, and says it is skipped otherwise: test_libgeom stays a libgeom-only build.
if(TARGET isolab-cli AND TARGET isolab_plugin_example)
  target_compile_definitions(test_libgeom PRIVATE
    ISOLAB_CLI="$<TARGET_FILE:isolab-cli>" ISOLAB_EXAMPLE_PLUGIN="$<TARGET_FILE:isolab_plugin_example>")
endif()

# test_subdivision: libgeom's subdivision (src/subdivision) against its peers, OpenSubdiv 3.5's Far
# refinement (libosdCPU; Debian's OpenSubdiv CMake config wants a static library it does not ship,
# so the library and headers are found directly) and CGAL's Subdivision_method_3 (header-only), and
# the golden refinements in tests/libgeom/subdivision/hbr written by opensubdiv-tools' hbr_baseline.
add_subdirectory(subdivision)
