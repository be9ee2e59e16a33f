# test_app: the application's layers (core, VTK adaptors) in-process, and the `isolab` binary run
# under its own Xvfb display (xvfb-run -a), so the tests need no display of their own.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_app ${sources})
# BadSceneTest reads one table of bad scenes with every consumer of the scene: the ray tracer's and
# isolab-view's scene readers are linked for it.
target_link_libraries(test_app PRIVATE isolab_test_main isolab_app_core isolab_app_vtk isolab_app_ui isolab_raytracer_core
  isolab_view_core Qt5::Gui Qt5::Test isolab_warnings)
# VolumeRenderingTest renders data-synth phantoms (spheres on anisotropic, tilted and gapped grids).
target_link_libraries(test_app PRIVATE isolab::synth)
# AnimationExportTest reads its video back with FFmpeg's own decoder (tests/support/VideoDecoder.h;
# the libraries the animation plugin found).
target_link_libraries(test_app PRIVATE PkgConfig::ISOLAB_FFMPEG)
# The widget tests ([.gui], hidden from discovery) run in a second test_app process under Xvfb.
vtk_module_autoinit(TARGETS test_app MODULES VTK::RenderingOpenGL2 VTK::InteractionStyle VTK::RenderingFreeType)
add_dependencies(test_app isolab isolab-synth isolab-cli)
# The scene file test also runs isolab-view (next to isolab-cli) when it is built.
if(TARGET isolab-view)
  add_dependencies(test_app isolab-view)
endif()
# The plugin panels' test loads the primitives plugin and its ui module from the build's plugin folder;
# the render dock's test the ray tracer's scene renderer; the radiosity panel's test the radiosity
# plugin and its ui module.
foreach(plugin primitives primitives_ui sweeps sweeps_ui raytracer radiosity radiosity_ui animation animation_ui)
  if(TARGET isolab_plugin_${plugin})
    add_dependencies(test_app isolab_plugin_${plugin})
  endif()
endforeach()

find_program(ISOLAB_XVFB_RUN xvfb-run)
if(NOT ISOLAB_XVFB_RUN)
  set(ISOLAB_XVFB_RUN "")
  message(STATUS "xvfb-run not found: the isolab screenshot tests will be skipped")
endif()
target_compile_definitions(test_app PRIVATE
  ISOLAB_APP="$<TARGET_FILE:isolab>"
  ISOLAB_SYNTH="$<TARGET_FILE:isolab-synth>"
  ISOLAB_CLI="$<TARGET_FILE:isolab-cli>"
  ISOLAB_VIEW="$<TARGET_FILE:isolab-view>"
  ISOLAB_XVFB_RUN="${ISOLAB_XVFB_RUN}"
  ISOLAB_TEST_APP="$<TARGET_FILE:test_app>"
  ISOLAB_PLUGIN_DIR="${CMAKE_BINARY_DIR}/lib/isolab/plugins")

# One Xvfb-backed test at a time: xvfb-run -a picks a free display number, but two starting at
# once can pick the same one.
catch_discover_tests(test_app EXTRA_ARGS --warn NoTests TEST_PREFIX "app: " PROPERTIES LABELS "app" RESOURCE_LOCK "xvfb")
# The widget tests' process runs alone: its synthetic mouse drags and waits for renders are
# timing-sensitive on a loaded machine (CTest runs every other test in parallel). The property is
# set after the discovered tests are defined (an include file run after catch's).
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/test_app_serial.cmake
  "set_tests_properties(\"app:SliceView: widget tests pass under Xvfb\" PROPERTIES RUN_SERIAL TRUE)\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_BINARY_DIR}/test_app_serial.cmake)
# File ▸ Open from PACS against a real Orthanc (its own suite: the fixture of tests/libvolume/net).
add_subdirectory(pacs)
