# Benchmarks: programs that print figures side by side with peers, as ratios (DESIGN.md,
# "Performance"). They are built with ISOLAB_BUILD_BENCH but never registered as tests: no CI gate.
# BenchTiming.h, the medians every benchmark can share.
include_directories(${CMAKE_CURRENT_SOURCE_DIR})
add_subdirectory(load)
add_subdirectory(reslice)
add_subdirectory(dvr)
add_subdirectory(segment)
add_subdirectory(iso_large)
add_subdirectory(iso_sparse)
add_subdirectory(mesh)
add_subdirectory(iso)
add_subdirectory(raytrace)
add_subdirectory(raytrace_embree)
add_subdirectory(raytrace_nurbs)
add_subdirectory(splines)
add_subdirectory(subdivision)
add_subdirectory(radiosity)
add_subdirectory(animation)
