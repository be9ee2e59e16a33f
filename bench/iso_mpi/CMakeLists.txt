# bench_iso_mpi: the ParaView plugin's isosurface over MPI, 1 and 2 ranks (wall time, peak memory
# per rank), against isolab-cli iso on one process. A Python program (bench_iso_mpi.py.in) with the
# build's paths filled in; the plugin is built by scripts/build after this tree (plugins/paraview).
set(ISOLAB_BIN_DIR ${CMAKE_BINARY_DIR}/bin)
set(ISOLAB_PARAVIEW_PLUGIN ${CMAKE_BINARY_DIR}/paraview/lib/isolab/paraview/IsolabParaView/IsolabParaView.so)
set(ISOLAB_PARAVIEW_SCRIPT ${PROJECT_SOURCE_DIR}/tests/paraview/iso_mpi.py)
set(ISOLAB_PYTHON3_PARAVIEW_DIR ${CMAKE_BINARY_DIR}/python3-paraview/usr/lib/python3/dist-packages)
configure_file(bench_iso_mpi.py.in ${CMAKE_BINARY_DIR}/bin/bench_iso_mpi @ONLY
  FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
