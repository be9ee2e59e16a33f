#pragma once
/// @file GltfExport.h
/// @brief An animated figure as glTF 2.0 through tinygltf (Debian's libtinygltf): a node per joint
/// (translation and rotation, the rest pose), the motion as one animation (a rotation channel per
/// joint, translation channels where the joint moves, LINEAR samplers, i.e. slerp, at the key
/// times), and optionally a mesh skinned to the joints (JOINTS_0 / WEIGHTS_0, inverse bind
/// matrices of the rest pose), so any glTF viewer plays the figure. Qt- and VTK-free.
///
/// Units and axes: glTF's, metres and +y up. The skeleton's file units become metres through
/// mmPerUnit / 1000; a mesh given in the scene frame `mocap` and `skin` use (mm, +z up when
/// meshZUp) is turned back onto +y up and scaled to metres. Written to a temporary name and renamed
/// (a failure leaves an older file as it was): binary .glb, or .gltf with the buffer embedded.

#include <filesystem>
#include <string>
#include <vector>

#include "Bvh.h"
#include "Skinning.h"
#include "isolab/geom/Result.h"
#include "isolab/geom/TriangleMesh.h"

namespace isolab::animation {

struct GltfFigureOptions {
    std::string name = "figure";
    double mmPerUnit = 1;       ///< file units to mm (the file is written in metres)
    bool meshZUp = true;        ///< the skinned mesh stands along +z (the scene frame of `mocap`)
    double keysPerSecond = 30;  ///< 0: one key per frame of the motion
    double startSeconds = 0, endSeconds = 0;  ///< the keyed span (end 0: the motion's end)
};

/// A mesh bound to the figure: @c binding's bone b moves with joint @c boneJoints[b].
struct GltfSkin {
    const geom::TriangleMesh* mesh = nullptr;
    const SkinBinding* binding = nullptr;
    std::vector<int> boneJoints;
};

struct GltfSummary {
    std::size_t nodes = 0, joints = 0, channels = 0, keys = 0, vertices = 0;
};

/// Writes @p motion (and @p skin when given) to @p path (.glb or .gltf). Fails for another
/// extension, an invalid skeleton or empty motion, a skin whose sizes do not match, more than
/// 65535 joints, or a write error.
Status writeFigureGltf(const Motion& motion, const std::filesystem::path& path, const GltfFigureOptions& options, const GltfSkin* skin = nullptr,
                       GltfSummary* summary = nullptr);

}  // namespace isolab::animation
