#pragma once
/// @file MeshSequence.h
/// @brief A baked sequence of meshes (a cloth's frames, a skinned mesh over a motion) as scene
/// nodes every consumer reads: a group with one "mesh" child per frame whose "visible" is keyed
/// (SceneTime.h, true/false keys switch) so that exactly one frame shows at any time, frame k from
/// its time to the next frame's. Scrubbing the Timeline is a lookup; scene files and sessions keep
/// the frames. Qt- and VTK-free.

#include <string>
#include <vector>

#include "isolab/geom/Result.h"
#include "isolab/geom/TriangleMesh.h"
#include "isolab/plugin/Scene.h"

namespace isolab::animation {

/// The group (id 0 in the tree) named @p name over @p frames, frame k at startSeconds + k /
/// framesPerSecond; each mesh node records @p source. Fails for no frames or a non-positive rate.
Result<plugin::NodeTree> meshSequenceTree(const std::string& name, std::vector<geom::TriangleMesh> frames, double startSeconds, double framesPerSecond,
                                          const std::string& source);

}  // namespace isolab::animation
