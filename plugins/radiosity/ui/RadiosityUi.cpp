// The radiosity plugin's ui module (radiosity.ui.so): the Radiosity panel, generated from the
// radiosity.solve parameters (solver, form factors, element size, tolerance, ...); Run lights the
// document and, with add-to-scene, bakes the solution into the lit nodes' meshes (one undo step).
#include "isolab/spec/AlgorithmPanel.h"

namespace {
void registerRadiosityUi(isolab::plugin::UiRegistrar& registrar) {
    registrar.addPanel(std::make_unique<isolab::spec::AlgorithmPanelFactory>("radiosity.solve", QObject::tr("Radiosity")));
}
}  // namespace

ISOLAB_PLUGIN_UI("radiosity", registerRadiosityUi)
