# isolab_builtin (isolab::builtin): the volume algorithms the programs build in (volume.info,
# volume.iso, volume.slice, volume.implicit; isolab-cli's info, iso, slice and implicit verbs), as
# parameter tables and run functions registered with the one registry. A static library, not a
# plugin module: it needs libvolume (ITK, OpenVDB inside its .cpp files), which plugin modules only
# link for a reason of their own. Qt- and VTK-free (checked below).
add_library(isolab_builtin STATIC
  src/VolumeParameters.cpp src/VolumeAlgorithms.cpp src/ImplicitAlgorithm.cpp
  src/ImplicitSpec.cpp src/VolumeInfoJson.cpp src/SegmentationAlgorithms.cpp
  src/DicomNetworkAlgorithms.cpp src/PieceAlgorithms.cpp)
add_library(isolab::builtin ALIAS isolab_builtin)
target_include_directories(isolab_builtin PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# isolab::plugin_shared: the one spec reader (the implicit spec).
target_link_libraries(isolab_builtin
  PUBLIC isolab::plugin_api
  PRIVATE isolab::volume isolab::plugin_shared nlohmann_json::nlohmann_json isolab_warnings)
isolab_forbid_gui_links(isolab_builtin)
