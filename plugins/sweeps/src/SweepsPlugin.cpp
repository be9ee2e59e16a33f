// The sweeps plugin's entry point: extrusion, revolution and the general sweep (course notes 8.1).
#include "SweepAlgorithms.h"
#include "isolab/plugin/Plugin.h"

namespace {
void registerSweeps(isolab::plugin::Registrar& registrar) {
    registrar.addAlgorithm(isolab::sweeps::makeSweepAlgorithm());
    registrar.addAlgorithm(isolab::sweeps::makeExtrudeAlgorithm());
    registrar.addAlgorithm(isolab::sweeps::makeRevolveAlgorithm());
}
}  // namespace

ISOLAB_PLUGIN("sweeps", "1.0.0", "Extrusions, surfaces of revolution and general sweeps with twist, scale and frames", registerSweeps)
