# plugins/shared: the code several plugins share, as static libraries they link (never each other's
# sources; isolab_add_plugin refuses a source or include folder inside another plugin's folder).
#
# isolab_plugin_shared (isolab::plugin_shared), Qt-free: the one strict JSON spec reader
# (SpecReader.h), the one transform dialect (SpecTransform.h), the sweep spec (SweepSpec.h) and the
# mesh output of the spec algorithms (MeshOutput.h). Linked by plugins/primitives, plugins/sweeps,
# the ray tracer's core and isolab-cli (the implicit spec). Built position-independent with hidden
# symbols, so each plugin module keeps its own private copy.
add_library(isolab_plugin_shared STATIC
  src/SpecReader.cpp src/SpecTransform.cpp src/SweepSpec.cpp src/MeshOutput.cpp)
add_library(isolab::plugin_shared ALIAS isolab_plugin_shared)
target_include_directories(isolab_plugin_shared PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(isolab_plugin_shared PUBLIC isolab::plugin_api nlohmann_json::nlohmann_json PRIVATE isolab_warnings)
set_target_properties(isolab_plugin_shared PROPERTIES POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
isolab_forbid_gui_links(isolab_plugin_shared)

# isolab_plugin_shared_ui (isolab::plugin_shared_ui), Qt: the panel of one algorithm (form, Preview,
# Run, report) that the primitives and sweeps ui modules register. Built with the application only.
if(TARGET isolab_plugin_ui)
  add_library(isolab_plugin_shared_ui STATIC ui/AlgorithmPanel.cpp ui/include/isolab/spec/AlgorithmPanel.h)
  add_library(isolab::plugin_shared_ui ALIAS isolab_plugin_shared_ui)
  target_include_directories(isolab_plugin_shared_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/ui/include)
  target_link_libraries(isolab_plugin_shared_ui PUBLIC isolab::plugin_ui PRIVATE isolab_warnings)
  set_target_properties(isolab_plugin_shared_ui PROPERTIES AUTOMOC ON POSITION_INDEPENDENT_CODE ON
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
endif()
