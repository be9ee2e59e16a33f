// The sweeps plugin's ui module (sweeps.ui.so): panels for extrusion, revolution and spec sweeps.
#include "isolab/spec/AlgorithmPanel.h"

namespace {
void registerSweepsUi(isolab::plugin::UiRegistrar& registrar) {
    using isolab::spec::AlgorithmPanelFactory;
    registrar.addPanel(std::make_unique<AlgorithmPanelFactory>("sweeps.extrude", QObject::tr("Extrusion")));
    registrar.addPanel(std::make_unique<AlgorithmPanelFactory>("sweeps.revolve", QObject::tr("Surface of revolution")));
    registrar.addPanel(std::make_unique<AlgorithmPanelFactory>("sweeps.sweep", QObject::tr("Sweep from spec")));
}
}  // namespace

ISOLAB_PLUGIN_UI("sweeps", registerSweepsUi)
