// The DicomNetwork algorithms and their isolab-cli verbs (registered by registerBuiltinAlgorithms).
#include "isolab/builtin/BuiltinAlgorithms.h"

namespace isolab::builtin {

void registerDicomNetworkAlgorithms(plugin::Registrar&) {}

std::vector<std::string> dicomNetworkVerbs() { return {}; }

}  // namespace isolab::builtin
