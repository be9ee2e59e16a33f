// The subdivision plugin's entry point: subdivision surfaces and curves (course notes 7).
#include "SubdivisionAlgorithms.h"
#include "isolab/plugin/Plugin.h"

namespace {
void registerSubdivision(isolab::plugin::Registrar& registrar) {
    registrar.addAlgorithm(isolab::subdivision::makeSurfaceAlgorithm());
    registrar.addAlgorithm(isolab::subdivision::makeCurveAlgorithm());
}
}  // namespace

ISOLAB_PLUGIN("subdivision", "1.0.0", "Subdivision surfaces (Catmull-Clark, Loop, Doo-Sabin, butterfly, sqrt(3)) with creases and limits, and subdivision curves",
              registerSubdivision)
