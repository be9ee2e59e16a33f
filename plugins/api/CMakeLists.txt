# isolab::plugin_api (also Isolab::plugin_api): the Qt-free plugin interface and host — parameters,
# algorithms, registry, loader, scene tree with undo, scene files. A shared library, so the host and
# every plugin share one copy of the registry's code and type information.
#
# Installed layout (for find_package(Isolab); the packaging engineer writes IsolabConfig.cmake):
#   <prefix>/include/isolab/plugin/*.h          this folder's include/isolab/plugin
#   <prefix>/include/isolab/plugin/ui/*.h       Qt panel API (plugins/api/ui), when the app is built
#   <prefix>/lib/libisolab_plugin_api.so        EXPORT IsolabTargets, EXPORT_NAME plugin_api
#   <prefix>/lib/libisolab_plugin_ui.so         EXPORT IsolabTargets, EXPORT_NAME plugin_ui (Qt)
#   <prefix>/lib/isolab/plugins/<name>.so       plugins (isolab_add_plugin), <name>.ui.so their panels
# For the packaging engineer: docs/plugin-guide.md is written against Isolab::plugin_api and
# Isolab::plugin_ui (EXPORT_NAME below); packaging/CMakeLists.txt currently exports with NAMESPACE
# isolab::, so either switch it to Isolab:: or add the Isolab:: names in IsolabConfig.cmake.in.
# The export set needs isolab_geom
# (a PUBLIC dependency: TriangleMesh, Result in the API; added to it below), and the config must
# find_dependency(nlohmann_json) and find_dependency(OpenMesh) (isolab_geom's PUBLIC OpenMeshCore,
# which has no "::" in its name), and Qt5 Widgets for plugin_ui.
file(GLOB_RECURSE isolab_plugin_api_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(isolab_plugin_api SHARED ${isolab_plugin_api_sources})
add_library(isolab::plugin_api ALIAS isolab_plugin_api)
add_library(Isolab::plugin_api ALIAS isolab_plugin_api)
target_include_directories(isolab_plugin_api PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(isolab_plugin_api
  PUBLIC isolab::geom nlohmann_json::nlohmann_json
  PRIVATE isolab_warnings ${CMAKE_DL_LIBS})
set_target_properties(isolab_plugin_api PROPERTIES
  EXPORT_NAME plugin_api
  VERSION ${PROJECT_VERSION}
  SOVERSION 1  # the plugin API major version (Version.h kApiVersionMajor)
  INSTALL_RPATH "$ORIGIN")

install(TARGETS isolab_plugin_api EXPORT IsolabTargets
  LIBRARY DESTINATION lib
  INCLUDES DESTINATION include)
install(DIRECTORY include/isolab/plugin DESTINATION include/isolab FILES_MATCHING PATTERN "*.h")

# isolab_geom is a PUBLIC dependency of the API (TriangleMesh, Result, AtomicFile, MeshIO appear in
# its headers), so it joins the export set with its headers; isolab_warnings only because
# isolab_geom, a static library, lists it as link-only. Its INSTALL_INTERFACE include directory is
# set here, beside the install rule that needs it.
target_include_directories(isolab_geom INTERFACE $<INSTALL_INTERFACE:include>)
install(TARGETS isolab_geom isolab_warnings EXPORT IsolabTargets ARCHIVE DESTINATION lib)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/libgeom/include/isolab/geom DESTINATION include/isolab FILES_MATCHING PATTERN "*.h")

if(ISOLAB_BUILD_APP)
  add_subdirectory(ui)
endif()
