#pragma once
/// @file RenderAlgorithm.h
/// @brief raytracer.render: renders a JSON scene (SceneJson.h), a POV-subset scene (PovParser.h) or a
/// document scene file ("format": "isolab-scene", through DocumentScene.h) to a PNG; its parameter
/// table is the CLI verb `isolab-cli render SCENE -o OUT.png --width W --height H [--aa N]
/// [--threads N] [--camera NODE_ID]`.

#include <memory>

#include "isolab/plugin/Algorithm.h"

namespace isolab::raytracer {

std::unique_ptr<plugin::Algorithm> makeRenderAlgorithm();

}  // namespace isolab::raytracer
