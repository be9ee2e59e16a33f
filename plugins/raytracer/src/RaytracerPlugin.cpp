// The ray tracer plugin's entry point: one algorithm (raytracer.render, CLI verb render).
#include "RenderAlgorithm.h"
#include "isolab/plugin/Plugin.h"

namespace {
void registerRaytracer(isolab::plugin::Registrar& registrar) { registrar.addAlgorithm(isolab::raytracer::makeRenderAlgorithm()); }
}  // namespace

ISOLAB_PLUGIN("raytracer", "0.1.0", "Whitted ray tracer: exact primitives, CSG, reflection and refraction", registerRaytracer)
