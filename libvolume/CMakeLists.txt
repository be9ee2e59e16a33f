# libvolume: voxel core. No Qt, no VTK; ITK, GDCM and OpenVDB stay inside src/**/*.cpp.
# Every src/**/*.cpp is built.
file(GLOB_RECURSE isolab_volume_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
isolab_library(isolab_volume isolab::volume
  SOURCES ${isolab_volume_sources}
  PUBLIC_LINKS isolab::geom Threads::Threads
  PRIVATE_LINKS ${ITK_LIBRARIES} gdcmMSFF gdcmDSED gdcmCommon ZLIB::ZLIB OpenVDB::openvdb
)
target_include_directories(isolab_volume SYSTEM PRIVATE ${ITK_INCLUDE_DIRS})
target_include_directories(isolab_volume PRIVATE src)
