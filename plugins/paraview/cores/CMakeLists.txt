# libisolab_cores.so: what the ParaView plugin (plugins/paraview, its own CMake project against
# ParaView's VTK 9.2) calls of libvolume and libgeom (static in the main tree), as one shared library,
# the only Isolab code the plugin links. Built by the main tree because it needs the main tree's
# dependencies (ITK, GDCM, TBB, ...); VTK-free by construction, so VTK 9.1 never reaches a ParaView
# process (their symbols clash; issue 17). Its public headers are libvolume's and libgeom's (std only).
add_library(isolab_cores SHARED IsolabCores.cpp)
target_compile_definitions(isolab_cores PRIVATE ISOLAB_CORES_VERSION="${PROJECT_VERSION}")
# The objects of libvolume and libgeom that IsolabCores.cpp's entry points need, not whole archives:
# with --as-needed, the libraries they do not use (DCMTK's dcmnet, libcurl, ...) are not linked either.
target_link_options(isolab_cores PRIVATE "LINKER:--as-needed")
target_link_libraries(isolab_cores PRIVATE isolab::volume)
set_target_properties(isolab_cores PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/paraview
  LINKER_LANGUAGE CXX)
# VTK-free: its link closure is libvolume's and libgeom's (isolab_forbid_gui_links at the top level);
# the plugin's configure step checks the built file's NEEDED entries too (plugins/paraview/CMakeLists.txt).
