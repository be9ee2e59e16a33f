# bench_iso_sparse: Isolab's sparse (OpenVDB grid) marching cubes against openvdb::tools::volumeToMesh.
add_executable(bench_iso_sparse main.cpp)
target_link_libraries(bench_iso_sparse PRIVATE isolab::volume isolab::synth isolab_warnings)
