# bench_splines: NURBS surface evaluation (10^6 points with first partials, 1 and 2 threads) and the
# adaptive tessellation of the exact torus (issue 12), side by side with Open CASCADE 7.6
# (plugins/splines OcctPeer.h: Geom_BSplineSurface::D1, BRepMesh_IncrementalMesh).
add_executable(bench_splines main.cpp)
target_link_libraries(bench_splines PRIVATE isolab::geom isolab::splines_exchange isolab_warnings)
