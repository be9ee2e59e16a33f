// libisolab_cores.so is libvolume and libgeom whole (CMakeLists.txt); a shared library needs one
// source of its own. This one answers which Isolab the plugin loaded (its version, for messages).
extern "C" __attribute__((visibility("default"))) const char* isolab_cores_version() { return ISOLAB_CORES_VERSION; }
