# bench_segment: region growing (Isolab's growConnectedThreshold against ITK's
# ConnectedThresholdImageFilter run alone on the same voxels) and segment surfaces (Isolab's
# multi-label surface nets against VTK's vtkDiscreteFlyingEdges3D) on a 512 x 512 x 400 CT, in one run.
add_executable(bench_segment main.cpp VtkDiscrete.cpp)
target_link_libraries(bench_segment PRIVATE isolab::volume isolab::synth ${ITK_LIBRARIES} VTK::FiltersGeneral VTK::FiltersCore
  VTK::CommonDataModel VTK::CommonCore isolab_warnings)
target_include_directories(bench_segment SYSTEM PRIVATE ${ITK_INCLUDE_DIRS})
# VTK 9.1's vtkSMPTools.h is not valid C++20; the file that includes it is built as C++17.
set_source_files_properties(VtkDiscrete.cpp PROPERTIES COMPILE_OPTIONS "-std=c++17")
vtk_module_autoinit(TARGETS bench_segment MODULES VTK::FiltersGeneral VTK::FiltersCore VTK::CommonDataModel VTK::CommonCore)
