# plugins/primitives: "primitives & CSG" (verbs primitive and csg; docs/csg-spec.md). The sweep spec
# reader is compiled in too, for the CSG spec's sweep leaves.
isolab_add_plugin(primitives
  SOURCES src/PrimitivesPlugin.cpp src/PrimitiveAlgorithm.cpp src/CsgAlgorithm.cpp src/CsgSpec.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/../sweeps/src/SweepSpec.cpp
  UI_SOURCES ui/PrimitivesUi.cpp ui/AlgorithmPanel.cpp ui/AlgorithmPanel.h)
target_include_directories(isolab_plugin_primitives PRIVATE src ${CMAKE_CURRENT_SOURCE_DIR}/../sweeps/src)
