// The radiosity plugin's entry point: diffuse inter-reflection of the document scene (course notes 9).
#include "RadiosityAlgorithm.h"
#include "isolab/plugin/Plugin.h"

namespace {
void registerRadiosity(isolab::plugin::Registrar& registrar) {
    registrar.addAlgorithm(isolab::radiosity::makeSolveAlgorithm());
    registrar.addSceneRenderer(isolab::radiosity::makeGatherRenderer());
}
}  // namespace

ISOLAB_PLUGIN("radiosity", "1.0.0",
              "Radiosity: diffuse inter-reflection of the scene (hemicube, ray-cast and analytic form factors; Jacobi, Gauss-Seidel, "
              "Southwell, progressive and hierarchical solvers), baked into vertex colours or rendered by final gather",
              registerRadiosity)
