# DICOM networking against a real PACS: Debian's Orthanc and its DICOMweb plugin (scripts/setup),
# started by the tests themselves on free localhost ports (OrthancServer.h). libcurl fills it over
# its REST API, independently of the code under test.
find_program(ISOLAB_ORTHANC_PROGRAM Orthanc PATHS /usr/sbin /usr/bin)
find_file(ISOLAB_ORTHANC_DICOMWEB_PLUGIN libOrthancDicomWeb.so PATHS /usr/share/orthanc/plugins /usr/lib/orthanc NO_DEFAULT_PATH)
if(NOT ISOLAB_ORTHANC_PROGRAM OR NOT ISOLAB_ORTHANC_DICOMWEB_PLUGIN)
  message(WARNING "Orthanc or its DICOMweb plugin not found (scripts/setup installs orthanc orthanc-dicomweb): test_net will fail")
  set(ISOLAB_ORTHANC_PROGRAM /usr/sbin/Orthanc)
  set(ISOLAB_ORTHANC_DICOMWEB_PLUGIN /usr/share/orthanc/plugins/libOrthancDicomWeb.so)
endif()
find_package(CURL REQUIRED)
isolab_test_suite(net LINKS isolab::volume isolab::synth CURL::libcurl)
# NetCliTest runs isolab-cli's network verbs against the same server.
add_dependencies(test_net isolab-cli)
target_compile_definitions(test_net PRIVATE ISOLAB_ORTHANC="${ISOLAB_ORTHANC_PROGRAM}"
                                            ISOLAB_ORTHANC_DICOMWEB="${ISOLAB_ORTHANC_DICOMWEB_PLUGIN}"
                                            ISOLAB_CLI="$<TARGET_FILE:isolab-cli>")
