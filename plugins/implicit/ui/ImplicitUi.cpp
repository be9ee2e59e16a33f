// The implicit plugin's ui module (implicit.ui.so): the panel of the blobs verb (live preview on).
#include "isolab/spec/AlgorithmPanel.h"

namespace {
void registerImplicitUi(isolab::plugin::UiRegistrar& registrar) {
    registrar.addPanel(std::make_unique<isolab::spec::AlgorithmPanelFactory>("implicit.blobs", QObject::tr("Implicit surface"), true));
}
}  // namespace

ISOLAB_PLUGIN_UI("implicit", registerImplicitUi)
