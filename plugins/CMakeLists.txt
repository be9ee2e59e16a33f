# The plugin host (api/, Qt-free; its Qt side in panels/ui), the code plugins share (shared/) and the plugins, one folder each, declared with isolab_add_plugin
# (cmake/IsolabHelpers.cmake). See docs/plugin-guide.md.
add_subdirectory(api)
if(ISOLAB_BUILD_APP)
  add_subdirectory(panels/ui)  # the Qt side of the plugin API (isolab::plugin_ui)
endif()
add_subdirectory(shared)  # code the plugins share: isolab::plugin_shared (Qt-free), isolab::plugin_shared_ui
add_subdirectory(builtin)  # the built-in volume algorithms (isolab::builtin), registered by the programs
add_subdirectory(example)
add_subdirectory(primitives)
add_subdirectory(sweeps)
add_subdirectory(implicit)
add_subdirectory(raytracer)
add_subdirectory(splines)  # spline curves and surfaces: the plugin and its STEP/IGES exchange library (issue 12)
add_subdirectory(subdivision)  # subdivision surfaces and curves (issue 13)

# DESIGN.md "Boundaries": the plugin API is Qt- and VTK-free.
isolab_forbid_gui_links(isolab_plugin_api)
add_subdirectory(radiosity)  # diffuse inter-reflection of the scene (issue 14)
add_subdirectory(animation)  # the scene in time: skeletons, motion capture, IK, skinning, cloth (issue 15)
add_subdirectory(paraview/cores)  # libisolab_cores.so for the ParaView plugin, itself its own CMake project (plugins/paraview, issue 17)
