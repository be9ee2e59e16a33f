# isolab-cli: headless, no Qt or VTK.
add_executable(isolab-cli cli/main.cpp cli/Commands.cpp cli/Json.cpp cli/Args.cpp)
target_link_libraries(isolab-cli PRIVATE isolab::volume nlohmann_json::nlohmann_json isolab_warnings)
target_compile_definitions(isolab-cli PRIVATE ISOLAB_VERSION="${PROJECT_VERSION}")
install(TARGETS isolab-cli RUNTIME DESTINATION bin)

if(ISOLAB_BUILD_APP)
  add_subdirectory(gui)
endif()
