# isolab::plugin_api (also Isolab::plugin_api): the Qt-free plugin interface and host — parameters,
# algorithms, registry, loader, scene tree with undo, scene files. A shared library, so the host and
# every plugin share one copy of the registry's code and type information.
#
# Installed layout (find_package(Isolab): packaging/CMakeLists.txt writes the config, namespace Isolab::).
# The libraries are private to Isolab (/usr/lib/isolab, not on the loader's path; programs and plugins
# find them through RUNPATH), so the .deb has no public shared library and no SONAME to package:
#   <prefix>/lib/isolab/libisolab_plugin_api.so.1*   component Unspecified (package isolab)
#   <prefix>/lib/isolab/libisolab_plugin_ui.so.1*    the same, Qt (plugins/panels/ui)
#   <prefix>/lib/isolab/libisolab_plugin_*.so        .so links: component dev (package isolab-dev)
#   <prefix>/lib/isolab/libisolab_geom.a             component dev
#   <prefix>/include/isolab/{plugin,plugin/ui,geom}  component dev
#   <prefix>/lib/isolab/plugins/<name>.so            plugins (isolab_add_plugin), <name>.ui.so their panels
# The export set needs isolab_geom (a PUBLIC dependency: TriangleMesh, Result in the API; added to it
# below); the config find_dependency()s what the exported link interfaces name.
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
  LIBRARY DESTINATION lib/isolab NAMELINK_COMPONENT dev
  INCLUDES DESTINATION include)
install(DIRECTORY include/isolab/plugin DESTINATION include/isolab COMPONENT dev FILES_MATCHING PATTERN "*.h")

# isolab_geom is a PUBLIC dependency of the API (TriangleMesh, Result, AtomicFile, MeshIO appear in
# its headers), so it joins the export set with its headers; isolab_warnings only because
# isolab_geom, a static library, lists it as link-only. Its INSTALL_INTERFACE include directory is
# set here, beside the install rule that needs it.
target_include_directories(isolab_geom INTERFACE $<INSTALL_INTERFACE:include>)
set_target_properties(isolab_geom PROPERTIES EXPORT_NAME geom)          # Isolab::geom
set_target_properties(isolab_warnings PROPERTIES EXPORT_NAME warnings)  # Isolab::warnings (link-only)
install(TARGETS isolab_geom isolab_warnings EXPORT IsolabTargets ARCHIVE DESTINATION lib/isolab COMPONENT dev)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/libgeom/include/isolab/geom DESTINATION include/isolab COMPONENT dev
  FILES_MATCHING PATTERN "*.h")

# The Qt side (panel factory, parameter forms, plugins dialog) is plugins/panels/ui: plugins/api stays
# Qt-free (DESIGN.md, Boundaries).
