// The splines plugin's entry point: curves and surfaces (course notes 4-6), their STEP and IGES
// exchange as scene importer and exporter, and the editing operations on curve and surface nodes.
#include "SplineAlgorithms.h"
#include "isolab/plugin/Plugin.h"

namespace {
void registerSplines(isolab::plugin::Registrar& registrar) {
    using namespace isolab::splines;
    registrar.addAlgorithm(makeCurveAlgorithm());
    registrar.addAlgorithm(makeSurfaceAlgorithm());
    registrar.addAlgorithm(makeTessellateAlgorithm());
    registrar.addAlgorithm(makeConvertAlgorithm());
    registrar.addAlgorithm(makeEvaluateAlgorithm());
    registrar.addAlgorithm(makeInsertKnotAlgorithm());
    registrar.addAlgorithm(makeElevateAlgorithm());
    registrar.addAlgorithm(makeRefineAlgorithm());
    registrar.addSceneImporter(makeExchangeImporter());
    registrar.addSceneExporter(makeExchangeExporter());
}
}  // namespace

ISOLAB_PLUGIN("splines", "1.0.0", "Bezier, B-spline and NURBS curves and surfaces (course notes 4-6), STEP and IGES exchange", registerSplines)
