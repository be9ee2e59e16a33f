# bench_raytrace_embree: primary, shadow and diffuse bounce rays against a ~2M-triangle isosurface (the
# synthetic CT torso through MC33; --case 10m: 10M triangles), Isolab's MeshShape BVH against Embree 3 on
# the same triangles and rays, in one process, build times apart. Built only when Embree 3 is found (Debian's libembree-dev; scripts/setup --peers).
find_package(embree 3 QUIET)
if(NOT embree_FOUND)
  message(STATUS "bench_raytrace_embree: Embree 3 not found, not built (scripts/setup --peers installs libembree-dev)")
  return()
endif()
add_executable(bench_raytrace_embree main.cpp)
target_link_libraries(bench_raytrace_embree PRIVATE isolab_raytracer_core isolab::volume isolab::synth embree isolab_warnings)
