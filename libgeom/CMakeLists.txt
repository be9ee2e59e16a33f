# libgeom: geometry core. No Qt, no VTK (checked at configure time).
isolab_library(isolab_geom isolab::geom
  SOURCES
    src/AtomicFile.cpp
    src/MeshIO.cpp
    src/MeshMetrics.cpp
    src/OpenMeshAdaptor.cpp
  PUBLIC_LINKS OpenMeshCore
)
