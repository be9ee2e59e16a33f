# The ParaView plugin (plugins/paraview, its own CMake project that scripts/build builds after this
# tree, into build/<preset>/paraview) run by pvbatch over MPI: 1, 2 and 4 ranks (oversubscribed),
# the merged surface against `isolab-cli iso` on one process. CTest label "paraview", about half a
# minute. Registered only where ParaView's pvbatch and Open MPI's mpiexec are installed (scripts/setup).
find_program(ISOLAB_PVBATCH pvbatch)
find_program(ISOLAB_MPIEXEC mpiexec)
if(NOT ISOLAB_PVBATCH OR NOT ISOLAB_MPIEXEC)
  message(STATUS "tests/paraview: pvbatch or mpiexec not found (paraview, openmpi-bin); ParaView test not registered")
  return()
endif()
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  message(STATUS "tests/paraview: not with sanitizers (scripts/build does not build the plugin for them)")
  return()
endif()
isolab_test_suite(paraview LINKS isolab::geom)
add_dependencies(test_paraview isolab-cli isolab-synth isolab_cores)
target_compile_definitions(test_paraview PRIVATE
  ISOLAB_CLI="$<TARGET_FILE:isolab-cli>" ISOLAB_SYNTH="$<TARGET_FILE:isolab-synth>"
  ISOLAB_PVBATCH="${ISOLAB_PVBATCH}" ISOLAB_MPIEXEC="${ISOLAB_MPIEXEC}"
  ISOLAB_PARAVIEW_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/iso_mpi.py"
  ISOLAB_PARAVIEW_BUILD_DIR="${CMAKE_BINARY_DIR}/paraview"
  ISOLAB_PYTHON3_PARAVIEW_DIR="${CMAKE_BINARY_DIR}/python3-paraview/usr/lib/python3/dist-packages")
