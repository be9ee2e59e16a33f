# bench_splines: NURBS surface evaluation (10^6 points with first partials, 1 and 2 threads) and the
# adaptive tessellation of the exact torus (issue 12). libgeom only; an Open CASCADE peer column is
# added where occtPeer() says, once OCCT is a dependency.
add_executable(bench_splines main.cpp)
target_link_libraries(bench_splines PRIVATE isolab::geom isolab_warnings)
