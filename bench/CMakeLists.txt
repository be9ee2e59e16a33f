# Benchmarks: programs that print figures side by side with peers, as ratios (DESIGN.md,
# "Performance"). They are built with ISOLAB_BUILD_BENCH but never registered as tests: no CI gate.
add_subdirectory(load)
add_subdirectory(reslice)
add_subdirectory(iso_large)
add_subdirectory(iso_sparse)
add_subdirectory(mesh)
add_subdirectory(iso)
add_subdirectory(raytrace)
add_subdirectory(raytrace_embree)
add_subdirectory(raytrace_nurbs)
add_subdirectory(splines)
