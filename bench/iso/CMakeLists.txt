# bench_iso: Isolab's MC33 engine (1 and 2 threads) and reference marching cubes against VTK's
# vtkFlyingEdges3D and vtkMarchingCubes, on the same voxel buffer, in one process.
add_executable(bench_iso main.cpp VtkPeers.cpp)
target_link_libraries(bench_iso PRIVATE isolab::volume isolab::synth VTK::FiltersCore VTK::CommonDataModel VTK::CommonCore
                                        isolab_warnings)
# VTK 9.1's vtkSMPTools.h is not valid C++20; the file that includes it is built as C++17.
set_source_files_properties(VtkPeers.cpp PROPERTIES COMPILE_OPTIONS "-std=c++17")
vtk_module_autoinit(TARGETS bench_iso MODULES VTK::FiltersCore VTK::CommonDataModel VTK::CommonCore)
