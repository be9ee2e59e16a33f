// (in progress)
#include "Hierarchical.h"
namespace isolab::radiosity {
Result<Solution> solveHierarchical(const Model&, const Visibility&, const SolveOptions&) { return Result<Solution>::failure("hierarchical: in progress"); }
}
