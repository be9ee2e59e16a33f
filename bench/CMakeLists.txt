# Benchmarks: programs that print figures side by side with peers, as ratios (DESIGN.md,
# "Performance"). They are built with ISOLAB_BUILD_BENCH but never registered as tests: no CI gate.
add_subdirectory(load)
