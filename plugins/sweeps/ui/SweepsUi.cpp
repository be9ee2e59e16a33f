// The sweeps plugin's ui module (sweeps.ui.so): panels for extrusion, revolution, spec sweeps and
// sweeps along curve nodes.
#include "isolab/spec/AlgorithmPanel.h"

namespace {
void registerSweepsUi(isolab::plugin::UiRegistrar& registrar) {
    using isolab::spec::AlgorithmPanelFactory;
    registrar.addPanel(std::make_unique<AlgorithmPanelFactory>("sweeps.extrude", QObject::tr("Extrusion")));
    registrar.addPanel(std::make_unique<AlgorithmPanelFactory>("sweeps.revolve", QObject::tr("Surface of revolution")));
    registrar.addPanel(std::make_unique<AlgorithmPanelFactory>("sweeps.sweep", QObject::tr("Sweep from spec")));
    registrar.addPanel(std::make_unique<AlgorithmPanelFactory>("sweeps.curves", QObject::tr("Sweep along a curve")));
}
}  // namespace

ISOLAB_PLUGIN_UI("sweeps", registerSweepsUi)
