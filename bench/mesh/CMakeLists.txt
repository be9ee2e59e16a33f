# bench_mesh: polygon triangulation (Figure 16), triangle strips, vertex-cache ordering and the
# mesh → vtkPolyData adaptation for the view, on meshes of a million faces. VTK only here.
add_executable(bench_mesh main.cpp)
target_link_libraries(bench_mesh PRIVATE isolab::geom VTK::CommonCore VTK::CommonDataModel isolab_warnings)
vtk_module_autoinit(TARGETS bench_mesh MODULES VTK::CommonCore VTK::CommonDataModel)
