# bench_iso_large: out-of-core isosurface of a synthetic volume larger than the memory budget
# (writes it slab by slab to disk as NRRD raw, streams it back under --max-memory).
add_executable(bench_iso_large main.cpp)
target_link_libraries(bench_iso_large PRIVATE isolab::volume isolab_warnings)
