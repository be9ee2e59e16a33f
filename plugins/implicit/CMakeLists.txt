# plugins/implicit: implicit surfaces (verb blobs; course notes 8.3): point sources with the classic
# kernels, blended with each other and with a volume's isosurface. Polygonised by libvolume's
# isosurface engine (ImplicitPolygonise.h); the panel comes from plugins/shared.
isolab_add_plugin(implicit
  SOURCES src/ImplicitPlugin.cpp src/BlobsAlgorithm.cpp
  LINKS isolab::plugin_shared isolab::volume
  UI_SOURCES ui/ImplicitUi.cpp
  UI_LINKS isolab::plugin_shared_ui)
