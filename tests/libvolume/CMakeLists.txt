isolab_test_suite(libvolume LINKS isolab::volume isolab::synth)
# ITK as a peer reader in the NIfTI/NRRD standard tests (ItkPeer.h); zlib writes .gz test files.
target_link_libraries(test_libvolume PRIVATE ${ITK_LIBRARIES} ZLIB::ZLIB)
target_include_directories(test_libvolume SYSTEM PRIVATE ${ITK_INCLUDE_DIRS})
# DCMTK's dcmseg reads the DICOM SEG export back (DicomSegTest); dicom3tools' dciodvfy validates it.
find_package(DCMTK CONFIG REQUIRED)
target_link_libraries(test_libvolume PRIVATE DCMTK::dcmseg DCMTK::dcmfg DCMTK::dcmiod DCMTK::dcmdata)
add_subdirectory(dicom)
add_subdirectory(net)
