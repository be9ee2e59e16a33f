// The "primitives & CSG" plugin's entry point: the primitive verb and the CSG verb.
#include "CsgAlgorithm.h"
#include "PrimitiveAlgorithm.h"
#include "isolab/plugin/Plugin.h"

namespace {
void registerPrimitives(isolab::plugin::Registrar& registrar) {
    registrar.addAlgorithm(isolab::primitives::makePrimitiveAlgorithm());
    registrar.addAlgorithm(isolab::primitives::makeCsgAlgorithm());
}
}  // namespace

ISOLAB_PLUGIN("primitives", "1.0.0", "Primitives (course notes 3.5) and CSG trees through level sets (8.2)", registerPrimitives)
