# plugins/radiosity: diffuse inter-reflection (course notes 9) of the document scene. The compute
# core is a static, Qt-free library (tested headless by tests/plugins/radiosity) on the ray tracer's
# BVH (isolab_raytracer_core); the plugin module adds the `radiosity` verb and the final-gather
# scene renderer; the ui module (ui/) the app's Radiosity panel.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
add_library(isolab_radiosity_core STATIC
  src/RadiosityModel.cpp src/SceneModel.cpp src/Visibility.cpp src/FormFactors.cpp src/Hemicube.cpp
  src/Solver.cpp src/Hierarchical.cpp src/CornellBox.cpp src/Bake.cpp src/FinalGather.cpp)
target_include_directories(isolab_radiosity_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(isolab_radiosity_core PUBLIC isolab_raytracer_core isolab::plugin_api isolab::geom
  PRIVATE isolab::volume Eigen3::Eigen isolab_warnings)
set_target_properties(isolab_radiosity_core PROPERTIES POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
isolab_forbid_gui_links(isolab_radiosity_core)

isolab_add_plugin(radiosity SOURCES src/RadiosityPlugin.cpp src/RadiosityAlgorithm.cpp
  LINKS isolab_radiosity_core isolab::volume nlohmann_json::nlohmann_json
  UI_SOURCES ui/RadiosityUi.cpp
  UI_LINKS isolab::plugin_shared_ui)
