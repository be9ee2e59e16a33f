// The Segmentation algorithms and their isolab-cli verbs (registered by registerBuiltinAlgorithms).
#include "isolab/builtin/BuiltinAlgorithms.h"

namespace isolab::builtin {

void registerSegmentationAlgorithms(plugin::Registrar&) {}

std::vector<std::string> segmentationVerbs() { return {}; }

}  // namespace isolab::builtin
