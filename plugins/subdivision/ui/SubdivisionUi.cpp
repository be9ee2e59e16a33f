// The subdivision plugin's ui module (subdivision.ui.so): panels for the surface and curve verbs,
// generated from their parameter tables, with live preview (the level changed live).
#include "isolab/spec/AlgorithmPanel.h"

namespace {
void registerSubdivisionUi(isolab::plugin::UiRegistrar& registrar) {
    using isolab::spec::AlgorithmPanelFactory;
    registrar.addPanel(std::make_unique<AlgorithmPanelFactory>("subdivision.surface", QObject::tr("Subdivision surface"), true));
    registrar.addPanel(std::make_unique<AlgorithmPanelFactory>("subdivision.curve", QObject::tr("Subdivision curve"), true));
}
}  // namespace

ISOLAB_PLUGIN_UI("subdivision", registerSubdivisionUi)
