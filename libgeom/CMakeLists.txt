# libgeom: geometry core. No Qt, no VTK (checked at configure time). Every src/**/*.cpp is built;
# the mesh file formats are src/io/{Ply,Stl,Obj,Off}IO.cpp with MeshIOCommon, behind src/MeshIO.cpp.
file(GLOB_RECURSE isolab_geom_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
isolab_library(isolab_geom isolab::geom
  SOURCES ${isolab_geom_sources}
  PUBLIC_LINKS OpenMeshCore
  PRIVATE_LINKS OpenMeshTools  # Decimater (MeshPostProcess.cpp)
)
target_include_directories(isolab_geom PRIVATE src)
target_link_libraries(isolab_geom PRIVATE OpenVDB::openvdb)  # mesh CSG (src/csg/MeshCsg.cpp); headers only in .cpp
# The one parallel loop (src/Parallel.cpp, oneTBB) and the one PNG encoder (src/PngFile.cpp, libpng)
# of the whole project; their headers stay in those .cpp files.
target_link_libraries(isolab_geom PRIVATE TBB::tbb PNG::PNG)
