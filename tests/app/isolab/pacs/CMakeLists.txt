# test_pacs_dialog: File ▸ Open from PACS (app/isolab/docks/PacsDialog) driven as a user would,
# against the same real Orthanc as tests/libvolume/net (its fixture is compiled in), on Qt's
# offscreen platform (no display needed).
find_package(CURL REQUIRED)
isolab_test_suite(pacs_dialog LINKS isolab_app_ui isolab::synth Qt5::Test CURL::libcurl)
target_sources(test_pacs_dialog PRIVATE ${PROJECT_SOURCE_DIR}/tests/libvolume/net/OrthancServer.cpp
                                        ${PROJECT_SOURCE_DIR}/tests/libvolume/net/NetTestData.cpp)
target_include_directories(test_pacs_dialog PRIVATE ${PROJECT_SOURCE_DIR}/tests/libvolume/net ${PROJECT_SOURCE_DIR}/app/isolab)
target_compile_definitions(test_pacs_dialog PRIVATE ISOLAB_ORTHANC="${ISOLAB_ORTHANC_PROGRAM}"
                                                    ISOLAB_ORTHANC_DICOMWEB="${ISOLAB_ORTHANC_DICOMWEB_PLUGIN}")
