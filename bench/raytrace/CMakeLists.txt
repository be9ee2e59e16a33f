# bench_raytrace: Isolab's Whitted ray tracer (in process) against POV-Ray 3.7 (the `povray` program,
# installed by scripts/setup) on the same POV-subset scenes (one with every primitive, 800x600, the same
# adaptive antialiasing, 2 threads): medians of 3 alternating runs, wall and CPU time ratios and the
# image difference. POV-Ray is looked up at run time only; without it the program exits 2.
add_executable(bench_raytrace main.cpp)
target_link_libraries(bench_raytrace PRIVATE isolab_raytracer_core isolab_warnings)
