# test_povray: image regression of the ray tracer (isolab-cli render) against POV-Ray 3.7, the peer
# program, run as a child process. scripts/setup installs povray, so CI always runs it; without
# povray on PATH at configure time the suite is not registered. Its cases carry the label
# "raytracer" and are named "povray: raytracer matches POV-Ray 3.7: ..." (ctest -R povray).
find_program(ISOLAB_POVRAY_EXECUTABLE povray)
if(NOT ISOLAB_POVRAY_EXECUTABLE)
  message(STATUS "povray not found on PATH: the POV-Ray 3.7 comparison tests (tests/plugins/raytracer/povray) are not registered; scripts/setup installs it")
  return()
endif()
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_povray ${sources})
target_link_libraries(test_povray PRIVATE isolab_test_main isolab::geom isolab_warnings)
add_dependencies(test_povray isolab_plugin_raytracer isolab-cli)
target_compile_definitions(test_povray PRIVATE ISOLAB_CLI="$<TARGET_FILE:isolab-cli>" ISOLAB_POVRAY="${ISOLAB_POVRAY_EXECUTABLE}"
  ISOLAB_RAYTRACER_PLUGIN_DIR="$<TARGET_FILE_DIR:isolab_plugin_raytracer>")
catch_discover_tests(test_povray EXTRA_ARGS --warn NoTests TEST_PREFIX "povray: " PROPERTIES LABELS raytracer TIMEOUT 300)
