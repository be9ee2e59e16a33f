# libvolume: voxel core. No Qt, no VTK; ITK, GDCM and OpenVDB stay inside src/**/*.cpp.
# Every src/**/*.cpp is built.
# DICOM networking (src/net): DCMTK's dcmnet for DIMSE, libcurl (libcurl4-openssl-dev) for DICOMweb;
# both stay inside src/net/*.cpp. DICOM SEG export (src/seg/DicomSeg.cpp): DCMTK's dcmseg, dcmfg and dcmiod.
find_package(DCMTK CONFIG REQUIRED)
find_package(CURL REQUIRED)
file(GLOB_RECURSE isolab_volume_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
isolab_library(isolab_volume isolab::volume
  SOURCES ${isolab_volume_sources}
  PUBLIC_LINKS isolab::geom Threads::Threads
  PRIVATE_LINKS ${ITK_LIBRARIES} gdcmMSFF gdcmDSED gdcmCommon ZLIB::ZLIB OpenVDB::openvdb
                DCMTK::dcmnet DCMTK::dcmdata DCMTK::dcmseg DCMTK::dcmfg DCMTK::dcmiod CURL::libcurl nlohmann_json::nlohmann_json
)
target_include_directories(isolab_volume SYSTEM PRIVATE ${ITK_INCLUDE_DIRS})
target_include_directories(isolab_volume PRIVATE src)
