# isolab-cli: headless, no Qt or VTK. Its verbs are the registered algorithms (the built-in volume
# ones of plugins/builtin and every plugin's), their command lines made from their parameter tables
# (CommandLine.h) and parsed by CLI11.
file(GLOB isolab_cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(isolab-cli ${isolab_cli_sources})
target_link_libraries(isolab-cli PRIVATE isolab::builtin isolab::plugin_api CLI11::CLI11 nlohmann_json::nlohmann_json isolab_warnings)
# Installed in bin/, beside lib/libisolab_plugin_api.so.
set_target_properties(isolab-cli PROPERTIES INSTALL_RPATH "$ORIGIN/../lib")
target_compile_definitions(isolab-cli PRIVATE ISOLAB_VERSION="${PROJECT_VERSION}")
install(TARGETS isolab-cli RUNTIME DESTINATION bin)
