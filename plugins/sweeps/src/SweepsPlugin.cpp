// The sweeps plugin's entry point: extrusion, revolution, the general sweep and the sweep along
// curve nodes (course notes 8.1, 8.1.1).
#include "SweepAlgorithms.h"
#include "isolab/plugin/Plugin.h"

namespace {
void registerSweeps(isolab::plugin::Registrar& registrar) {
    registrar.addAlgorithm(isolab::sweeps::makeSweepAlgorithm());
    registrar.addAlgorithm(isolab::sweeps::makeExtrudeAlgorithm());
    registrar.addAlgorithm(isolab::sweeps::makeRevolveAlgorithm());
    registrar.addAlgorithm(isolab::sweeps::makeCurveSweepAlgorithm());
}
}  // namespace

ISOLAB_PLUGIN("sweeps", "1.0.0", "Extrusions, surfaces of revolution, general sweeps and sweeps along curve nodes with twist, scale and frames", registerSweeps)
