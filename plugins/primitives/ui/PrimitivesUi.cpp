// The primitives plugin's ui module (primitives.ui.so): panels for the primitive and CSG verbs.
#include "isolab/spec/AlgorithmPanel.h"

namespace {
void registerPrimitivesUi(isolab::plugin::UiRegistrar& registrar) {
    using isolab::spec::AlgorithmPanelFactory;
    registrar.addPanel(std::make_unique<AlgorithmPanelFactory>("primitives.primitive", QObject::tr("Primitive")));
    registrar.addPanel(std::make_unique<AlgorithmPanelFactory>("primitives.csg", QObject::tr("CSG")));
}
}  // namespace

ISOLAB_PLUGIN_UI("primitives", registerPrimitivesUi)
