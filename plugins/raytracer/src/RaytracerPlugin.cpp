// The ray tracer plugin's entry point: the render algorithm (CLI verb render), the document scene
// renderer raytracer.whitted, the node types for POV-Ray shapes the core lacks, and the .pov importer.
#include "DocumentScene.h"
#include "PovImport.h"
#include "RenderAlgorithm.h"
#include "isolab/plugin/Plugin.h"

namespace {
void registerRaytracer(isolab::plugin::Registrar& registrar) {
    registrar.addAlgorithm(isolab::raytracer::makeRenderAlgorithm());
    registrar.addSceneRenderer(isolab::raytracer::makeWhittedRenderer());
    for (auto& type : isolab::raytracer::raytracerNodeTypes()) registrar.addNodeType(std::move(type));
    registrar.addSceneImporter(isolab::raytracer::makePovImporter());
}
}  // namespace

ISOLAB_PLUGIN("raytracer", "0.1.0", "Whitted ray tracer: exact primitives, CSG, reflection and refraction; renders the document scene", registerRaytracer)
