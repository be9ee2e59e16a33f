#pragma once
/// @file RenderAlgorithm.h
/// @brief raytracer.render: renders a JSON scene (SceneJson.h) to a PNG; its parameter table is the
/// CLI verb `isolab-cli render SCENE.json -o OUT.png --width W --height H [--aa N] [--threads N]`.

#include <memory>

#include "isolab/plugin/Algorithm.h"

namespace isolab::raytracer {

std::unique_ptr<plugin::Algorithm> makeRenderAlgorithm();

}  // namespace isolab::raytracer
