# bench_subdivision: uniform Catmull-Clark (cube to level 7, a 10^5-triangle marching-cubes sphere
# to level 3) and Loop (the sphere to level 3), ours against OpenSubdiv Far (TopologyRefinerFactory
# + RefineUniform + PrimvarRefiner::Interpolate, one thread) and OpenMesh's uniform subdividers
# (CatmullClarkT on PolyMesh, LoopT on TriMesh), with the bytes held per output face; and adaptive
# Catmull-Clark (a 96-quad rounded cube to level 6, regular regions at 2) against our uniform one.
find_library(ISOLAB_BENCH_OSD_CPU osdCPU REQUIRED)
find_path(ISOLAB_BENCH_OSD_INCLUDE opensubdiv/far/topologyRefiner.h REQUIRED)
add_executable(bench_subdivision main.cpp)
target_include_directories(bench_subdivision SYSTEM PRIVATE ${ISOLAB_BENCH_OSD_INCLUDE})
target_link_libraries(bench_subdivision PRIVATE isolab::geom isolab::synth ${ISOLAB_BENCH_OSD_CPU} OpenMeshTools isolab_warnings)
