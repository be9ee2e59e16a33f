# test_view: isolab-view run as users run it, headless under its own Xvfb display (xvfb-run -a),
# on meshes written by libgeom's tessellators; the snapshots are decoded and measured.
find_package(ZLIB REQUIRED)
isolab_test_suite(view LINKS isolab::geom ZLIB::ZLIB)
add_dependencies(test_view isolab-view)
find_program(ISOLAB_VIEW_XVFB_RUN xvfb-run)
if(NOT ISOLAB_VIEW_XVFB_RUN)
  set(ISOLAB_VIEW_XVFB_RUN "")
  message(STATUS "xvfb-run not found: the isolab-view snapshot tests will be skipped")
endif()
target_compile_definitions(test_view PRIVATE
  ISOLAB_VIEW="$<TARGET_FILE:isolab-view>"
  ISOLAB_VIEW_XVFB_RUN="${ISOLAB_VIEW_XVFB_RUN}")
