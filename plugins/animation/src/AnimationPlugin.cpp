// The animation plugin's entry point: the scene in time (course notes: human figure animation,
// cloth modelling and fluid simulation).
#include "AnimationAlgorithms.h"
#include "VideoExport.h"
#include "isolab/plugin/Plugin.h"

namespace {
void registerAnimation(isolab::plugin::Registrar& registrar) {
    registrar.addAlgorithm(isolab::animation::makeMocapAlgorithm());
    registrar.addAlgorithm(isolab::animation::makeSkinAlgorithm());
    registrar.addAlgorithm(isolab::animation::makeClothAlgorithm());
    registrar.addAlgorithm(isolab::animation::makeIkAlgorithm());
    registrar.addAlgorithm(isolab::animation::makeAnimateAlgorithm());
    registrar.addAlgorithm(isolab::animation::makeGltfAlgorithm());
    registrar.addAlgorithm(isolab::animation::makeFluidAlgorithm());
    registrar.addAlgorithm(isolab::animation::makeSmokeAlgorithm());
    registrar.addVideoExporter(isolab::animation::makeVideoExporter());
}
}  // namespace

ISOLAB_PLUGIN("animation", "1.0.0",
              "Animation: BVH motion capture on keyed figures, retargeting, inverse kinematics, linear-blend and dual-quaternion skinning "
              "with automatic weights, cloth",
              registerAnimation)
