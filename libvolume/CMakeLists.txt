# libvolume: voxel core. No Qt, no VTK; ITK and GDCM stay inside src/io/*.cpp.
isolab_library(isolab_volume isolab::volume
  SOURCES
    src/Volume.cpp
    src/VolumeGeometry.cpp
    src/GeometryReport.cpp
    src/MemoryBudget.cpp
    src/SliceImage.cpp
    src/iso/MarchingCubes.cpp
    src/iso/CaseTable.cpp
    src/io/VolumeIO.cpp
    src/io/ItkImageIO.cpp
    src/io/NiftiFile.cpp
    src/io/DicomSeries.cpp
  PUBLIC_LINKS isolab::geom Threads::Threads
  PRIVATE_LINKS ${ITK_LIBRARIES} gdcmMSFF gdcmDSED gdcmCommon ZLIB::ZLIB
)
target_include_directories(isolab_volume SYSTEM PRIVATE ${ITK_INCLUDE_DIRS})
target_include_directories(isolab_volume PRIVATE src)
