# plugins/primitives: "primitives & CSG" (verbs primitive and csg; docs/csg-spec.md). The spec
# reader, the transform dialect, the sweep spec (for the CSG spec's sweep leaves) and the panel come
# from plugins/shared.
isolab_add_plugin(primitives
  SOURCES src/PrimitivesPlugin.cpp src/PrimitiveAlgorithm.cpp src/CsgAlgorithm.cpp src/CsgSpec.cpp
  LINKS isolab::plugin_shared
  UI_SOURCES ui/PrimitivesUi.cpp
  UI_LINKS isolab::plugin_shared_ui)
