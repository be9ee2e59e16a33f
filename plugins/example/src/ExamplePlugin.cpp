// The example plugin's entry point: one algorithm (example.scale-mesh, CLI verb scale-mesh).
#include "isolab/plugin/Plugin.h"
#include "ScaleMesh.h"

namespace {
void registerExample(isolab::plugin::Registrar& registrar) { registrar.addAlgorithm(isolab::example::makeScaleMeshAlgorithm()); }
}  // namespace

ISOLAB_PLUGIN("example", "1.0.0", "The documented minimal plugin: scales a mesh about its centroid", registerExample)
