# bench_raytrace_nurbs: exact ray/NURBS intersection (NurbsShape) against the same shape as an analytic
# primitive and as a fine tessellation (MeshShape), rays per second on one thread, medians of runs.
add_executable(bench_raytrace_nurbs main.cpp)
target_link_libraries(bench_raytrace_nurbs PRIVATE isolab_raytracer_core isolab_warnings)
