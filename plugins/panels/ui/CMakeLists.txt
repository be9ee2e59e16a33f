# isolab::plugin_ui (Isolab::plugin_ui): the Qt side of the plugin API — panel factories that
# plugins' *.ui.so modules register, the loader for those modules, a parameter form generated from
# ParameterSpec tables, and the Help > Plugins dialog. Only the application and plugins' ui/ code
# use it; isolab-cli never loads Qt.
add_library(isolab_plugin_ui SHARED
  src/PanelLoader.cpp src/ParameterForm.cpp src/PluginsDialog.cpp
  include/isolab/plugin/ui/ParameterForm.h include/isolab/plugin/ui/PluginsDialog.h)
add_library(isolab::plugin_ui ALIAS isolab_plugin_ui)
add_library(Isolab::plugin_ui ALIAS isolab_plugin_ui)
target_include_directories(isolab_plugin_ui PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(isolab_plugin_ui PUBLIC isolab::plugin_api Qt5::Widgets PRIVATE isolab_warnings ${CMAKE_DL_LIBS})
set_target_properties(isolab_plugin_ui PROPERTIES
  AUTOMOC ON EXPORT_NAME plugin_ui VERSION ${PROJECT_VERSION} SOVERSION 1 INSTALL_RPATH "$ORIGIN")
install(TARGETS isolab_plugin_ui EXPORT IsolabTargets
  LIBRARY DESTINATION lib/isolab NAMELINK_COMPONENT dev INCLUDES DESTINATION include)
install(DIRECTORY include/isolab/plugin/ui DESTINATION include/isolab/plugin COMPONENT dev FILES_MATCHING PATTERN "*.h")
