# plugins/raytracer: the Whitted ray tracer (course notes 1.1, 3, 8.2). The compute core is a static,
# Qt-free library (tested headless by tests/plugins/raytracer); the plugin module adds the `render` verb.
add_library(isolab_raytracer_core STATIC
  src/PolynomialRoots.cpp src/Shape.cpp src/Plane.cpp src/Polygon.cpp src/Disc.cpp src/Sphere.cpp
  src/Cylinder.cpp src/Cone.cpp src/Torus.cpp src/Box.cpp src/Quadric.cpp src/Superquadric.cpp
  src/MeshShape.cpp src/MeshBvh.cpp src/MeshBvhTraversal.cpp src/NurbsShape.cpp src/Bvh.cpp src/Csg.cpp src/Renderer.cpp src/SceneJson.cpp src/PovParser.cpp
  src/RenderAlgorithm.cpp src/DocumentScene.cpp src/PovImport.cpp
  src/PovLexer.cpp src/PovExpressions.cpp src/PovStatements.cpp)
target_include_directories(isolab_raytracer_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
# isolab::plugin_shared: the one transform dialect of the JSON scene (SpecTransform.h).
target_link_libraries(isolab_raytracer_core PUBLIC isolab::plugin_api PRIVATE isolab::plugin_shared isolab_warnings)
# sqrt, pow and friends without errno (the tracer never reads it): a plain sqrtsd on the hot paths,
# and dead normal arithmetic of any-hit queries can be dropped.
target_compile_options(isolab_raytracer_core PRIVATE -fno-math-errno)
# The triangle BVH's walk: no contraction into FMAs (the watertight test relies on exactly
# antisymmetric edge functions); an 8-wide AVX2 variant on x86-64, chosen at run time.
set_source_files_properties(src/MeshBvhTraversal.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  target_sources(isolab_raytracer_core PRIVATE src/MeshBvhTraversalAvx2.cpp)
  set_source_files_properties(src/MeshBvhTraversalAvx2.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
  target_compile_definitions(isolab_raytracer_core PRIVATE ISOLAB_RT_AVX2=1)
endif()
find_package(Threads REQUIRED)
target_link_libraries(isolab_raytracer_core PUBLIC Threads::Threads)
set_target_properties(isolab_raytracer_core PROPERTIES POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
isolab_forbid_gui_links(isolab_raytracer_core)

isolab_add_plugin(raytracer SOURCES src/RaytracerPlugin.cpp LINKS isolab_raytracer_core)
