# The plugin host (api/) and the plugins, one folder each, declared with isolab_add_plugin
# (cmake/IsolabHelpers.cmake). See docs/plugin-guide.md.
add_subdirectory(api)
add_subdirectory(example)
add_subdirectory(primitives)
add_subdirectory(sweeps)
add_subdirectory(raytracer)

# DESIGN.md "Boundaries": the plugin API is Qt- and VTK-free.
isolab_forbid_gui_links(isolab_plugin_api)
