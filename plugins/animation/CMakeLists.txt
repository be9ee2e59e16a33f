# plugins/animation: the scene in time (course notes: human figure animation, cloth, fluid). The
# compute core is a static, Qt- and VTK-free library (tested headless by tests/plugins/animation):
# skeletons and forward kinematics, BVH motion capture, inverse kinematics, skinning, cloth, and
# figures as scene nodes. The plugin module adds the verbs; the ui module (ui/) their panels.
file(GLOB animation_core_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(FILTER animation_core_sources EXCLUDE REGEX "(Plugin|Algorithm|AlgorithmSupport)\\.cpp$")
add_library(isolab_animation_core STATIC ${animation_core_sources})
target_include_directories(isolab_animation_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# FFmpeg's libraries (Debian's libavformat-dev, libavcodec-dev, libswscale-dev): VideoWriter.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ISOLAB_FFMPEG REQUIRED IMPORTED_TARGET GLOBAL libavformat libavcodec libswscale libavutil)
# tinygltf (Debian's shared library; TINYGLTF_IMPLEMENTATION is never defined here): GltfExport.
find_package(TinyGLTF REQUIRED)
target_link_libraries(isolab_animation_core PUBLIC isolab::geom isolab::plugin_api
  PRIVATE Eigen3::Eigen PkgConfig::ISOLAB_FFMPEG TinyGLTF::TinyGLTF isolab_warnings)
set_target_properties(isolab_animation_core PROPERTIES POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
isolab_forbid_gui_links(isolab_animation_core)

isolab_add_plugin(animation SOURCES src/AnimationPlugin.cpp src/MocapAlgorithm.cpp src/SkinAlgorithm.cpp src/ClothAlgorithm.cpp src/IkAlgorithm.cpp src/AnimateAlgorithm.cpp src/GltfAlgorithm.cpp src/FluidAlgorithm.cpp src/SmokeAlgorithm.cpp
  src/AlgorithmSupport.cpp
  LINKS isolab_animation_core isolab::volume
  UI_SOURCES ui/AnimationUi.cpp
  UI_LINKS isolab::plugin_shared_ui)
