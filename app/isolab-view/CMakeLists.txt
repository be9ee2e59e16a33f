# isolab-view: the standalone GLFW + OpenGL 3.3 core scan-conversion viewer (no Qt, no VTK).
# The GL entry points are loaded through glfwGetProcAddress (GlFunctions.h); libgeom's writePng
# writes the PNG snapshots. Document scenes come through the plugin API (scene files, the plugin host
# for importers); libgeom tessellates their primitives and meshes their CSG.
add_library(isolab_view_core STATIC
  Camera.cpp GlFunctions.cpp MeshSet.cpp Overlay.cpp Renderer.cpp SceneLoader.cpp SceneShapes.cpp)
target_include_directories(isolab_view_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(isolab_view_core PUBLIC isolab::geom isolab::plugin_api glfw PRIVATE isolab_warnings)
target_compile_definitions(isolab_view_core PUBLIC GLFW_INCLUDE_NONE)

add_executable(isolab-view main.cpp)
target_link_libraries(isolab-view PRIVATE isolab_view_core isolab_warnings)
target_compile_definitions(isolab-view PRIVATE ISOLAB_VERSION="${PROJECT_VERSION}")
install(TARGETS isolab-view RUNTIME DESTINATION bin)
