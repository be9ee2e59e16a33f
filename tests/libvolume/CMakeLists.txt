isolab_test_suite(libvolume LINKS isolab::volume isolab::synth)
# ITK as a peer reader in the NIfTI/NRRD standard tests (ItkPeer.h); zlib writes .gz test files.
target_link_libraries(test_libvolume PRIVATE ${ITK_LIBRARIES} ZLIB::ZLIB)
target_include_directories(test_libvolume SYSTEM PRIVATE ${ITK_INCLUDE_DIRS})
add_subdirectory(dicom)
add_subdirectory(net)
