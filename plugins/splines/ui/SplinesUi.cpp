// The splines plugin's ui module (splines.ui.so): panels for the curve and surface verbs, with
// live preview on (both are quick at their default sizes), generated from their parameter tables.
#include "isolab/spec/AlgorithmPanel.h"

namespace {
void registerSplinesUi(isolab::plugin::UiRegistrar& registrar) {
    using isolab::spec::AlgorithmPanelFactory;
    registrar.addPanel(std::make_unique<AlgorithmPanelFactory>("splines.curve", QObject::tr("Spline curve"), true));
    registrar.addPanel(std::make_unique<AlgorithmPanelFactory>("splines.surface", QObject::tr("Spline surface"), true));
}
}  // namespace

ISOLAB_PLUGIN_UI("splines", registerSplinesUi)
