#pragma once
/// @file SweepSupport.h
/// @brief What the sweeps plugin's algorithms share: the output and add-to-scene parameters, the
/// AlgorithmInfo of the Sweeps category, the "nothing to do" check, and the common end of a run
/// (write the mesh, report it, add it to the document). Qt-free.

#include <numbers>
#include <string>
#include <vector>

#include "isolab/geom/TriangleMesh.h"
#include "isolab/plugin/Algorithm.h"

namespace isolab::sweeps {

inline constexpr double kDegrees = std::numbers::pi / 180;

/// -o: where to write the mesh (PLY, STL, OBJ or OFF), optional.
plugin::ParameterSpec outputParameter();
/// --add-to-scene: also add the result to the document.
plugin::ParameterSpec addToSceneParameter();

/// The info of a Sweeps algorithm; details list the common report keys.
plugin::AlgorithmInfo sweepInfo(std::string id, std::string label, std::string verb, std::string summary,
                                std::vector<std::string> positionals = {});

/// Fails ("nothing to do") when neither an output nor add-to-scene is given.
Status checkSomethingToDo(const plugin::ParameterValues& values, const std::string& id);

/// Writes (-o), reports and, with add-to-scene, adds @p mesh as a mesh node named @p nodeName:
/// the common end of every mesh-making run.
Result<plugin::RunOutput> finishMesh(const std::string& id, Result<geom::TriangleMesh> mesh, const plugin::ParameterValues& values,
                                     plugin::Context& context, const std::string& nodeName);

}  // namespace isolab::sweeps
