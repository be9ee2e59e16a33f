# isolab-cli: headless, no Qt or VTK.
# Every *.cpp here is built; a verb in its own file registers itself (see Commands.h).
file(GLOB isolab_cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(isolab-cli ${isolab_cli_sources})
# isolab::plugin_shared: the one spec reader (the implicit spec, ImplicitSpec.cpp); Qt-free.
target_link_libraries(isolab-cli PRIVATE isolab::volume isolab::plugin_api isolab::plugin_shared nlohmann_json::nlohmann_json isolab_warnings)
# Installed in bin/, beside lib/libisolab_plugin_api.so.
set_target_properties(isolab-cli PROPERTIES INSTALL_RPATH "$ORIGIN/../lib")
target_compile_definitions(isolab-cli PRIVATE ISOLAB_VERSION="${PROJECT_VERSION}")
install(TARGETS isolab-cli RUNTIME DESTINATION bin)
