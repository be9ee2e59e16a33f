// The animation plugin's ui module (animation.ui.so): the Motion capture, Skin mesh and Cloth
// panels, generated from the animation.mocap, animation.skin and animation.cloth parameters. The
// keys themselves are set in the app's Timeline dock.
#include "isolab/spec/AlgorithmPanel.h"

namespace {
void registerAnimationUi(isolab::plugin::UiRegistrar& registrar) {
    registrar.addPanel(std::make_unique<isolab::spec::AlgorithmPanelFactory>("animation.mocap", QObject::tr("Motion capture")));
    registrar.addPanel(std::make_unique<isolab::spec::AlgorithmPanelFactory>("animation.skin", QObject::tr("Skin mesh")));
    registrar.addPanel(std::make_unique<isolab::spec::AlgorithmPanelFactory>("animation.cloth", QObject::tr("Cloth")));
    registrar.addPanel(std::make_unique<isolab::spec::AlgorithmPanelFactory>("animation.ik", QObject::tr("Inverse kinematics")));
    registrar.addPanel(std::make_unique<isolab::spec::AlgorithmPanelFactory>("animation.animate", QObject::tr("Render animation")));
    registrar.addPanel(std::make_unique<isolab::spec::AlgorithmPanelFactory>("animation.gltf", QObject::tr("Export figure (glTF)")));
    registrar.addPanel(std::make_unique<isolab::spec::AlgorithmPanelFactory>("animation.fluid", QObject::tr("Liquid")));
    registrar.addPanel(std::make_unique<isolab::spec::AlgorithmPanelFactory>("animation.smoke", QObject::tr("Smoke")));
}
}  // namespace

ISOLAB_PLUGIN_UI("animation", registerAnimationUi)
