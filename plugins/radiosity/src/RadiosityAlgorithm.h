#pragma once
/// @file RadiosityAlgorithm.h
/// @brief What the radiosity plugin registers: the "radiosity.solve" algorithm (verb `radiosity`:
/// mesh the document's surfaces, solve, bake the radiosity into their meshes' vertex colours,
/// write a coloured PLY and a final-gather image) and the "radiosity.gather" scene renderer.

#include <memory>

#include "isolab/plugin/Algorithm.h"
#include "isolab/plugin/SceneRenderer.h"

namespace isolab::radiosity {

std::unique_ptr<plugin::Algorithm> makeSolveAlgorithm();
plugin::SceneRenderer makeGatherRenderer();

}  // namespace isolab::radiosity
