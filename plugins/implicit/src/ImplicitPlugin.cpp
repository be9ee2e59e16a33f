// The implicit-surfaces plugin's entry point: the blobs verb.
#include "BlobsAlgorithm.h"
#include "isolab/plugin/Plugin.h"

namespace {
void registerImplicit(isolab::plugin::Registrar& registrar) { registrar.addAlgorithm(isolab::implicit::makeBlobsAlgorithm()); }
}  // namespace

ISOLAB_PLUGIN("implicit", "1.0.0", "Implicit surfaces: blobs, metaballs and soft objects blended with a CT surface (course notes 8.3)",
              registerImplicit)
