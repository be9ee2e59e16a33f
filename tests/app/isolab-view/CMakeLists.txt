# test_view: isolab-view run as users run it, headless under its own Xvfb display (xvfb-run -a),
# on meshes written by libgeom's tessellators and document scenes written with the plugin API; the
# snapshots are decoded and measured, and compared with the ray tracer's images of the same scenes
# (its plugin and isolab-cli are built for that).
isolab_test_suite(view LINKS isolab::geom isolab::plugin_api)
add_dependencies(test_view isolab-view isolab-cli isolab_plugin_raytracer isolab_plugin_primitives)
find_program(ISOLAB_VIEW_XVFB_RUN xvfb-run)
if(NOT ISOLAB_VIEW_XVFB_RUN)
  set(ISOLAB_VIEW_XVFB_RUN "")
  message(STATUS "xvfb-run not found: the isolab-view snapshot tests will be skipped")
endif()
target_compile_definitions(test_view PRIVATE
  ISOLAB_VIEW="$<TARGET_FILE:isolab-view>"
  ISOLAB_CLI="$<TARGET_FILE:isolab-cli>"
  ISOLAB_PLUGIN_DIR="$<TARGET_FILE_DIR:isolab_plugin_raytracer>"
  ISOLAB_VIEW_XVFB_RUN="${ISOLAB_VIEW_XVFB_RUN}")
