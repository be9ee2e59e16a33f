# plugins/example: the documented minimal plugin (README.md, docs/plugin-guide.md).
isolab_add_plugin(example
  SOURCES src/ExamplePlugin.cpp src/ScaleMesh.cpp
  UI_SOURCES ui/ExamplePanel.cpp ui/ExamplePanel.h)
