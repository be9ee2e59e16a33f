#pragma once
/// @file AnimationAlgorithms.h
/// @brief The animation plugin's algorithms (one file each): animation.mocap (verb `mocap`),
/// animation.skin (verb `skin`), animation.cloth (verb `cloth`), animation.ik (verb `ik`),
/// animation.animate (verb `animate`), animation.gltf (verb `gltf`),
/// animation.fluid (verb `fluid`).

#include <memory>

#include "isolab/plugin/Algorithm.h"

namespace isolab::animation {

std::unique_ptr<plugin::Algorithm> makeMocapAlgorithm();
std::unique_ptr<plugin::Algorithm> makeSkinAlgorithm();
std::unique_ptr<plugin::Algorithm> makeClothAlgorithm();
std::unique_ptr<plugin::Algorithm> makeIkAlgorithm();
std::unique_ptr<plugin::Algorithm> makeAnimateAlgorithm();
std::unique_ptr<plugin::Algorithm> makeGltfAlgorithm();
std::unique_ptr<plugin::Algorithm> makeFluidAlgorithm();

}  // namespace isolab::animation
