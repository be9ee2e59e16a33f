// A baked sequence of meshes as scene nodes (MeshSequence.h).
#include "MeshSequence.h"

#include <cmath>
#include <memory>

namespace isolab::animation {

using plugin::Node;
using plugin::NodeId;
using plugin::Value;

Result<plugin::NodeTree> meshSequenceTree(const std::string& name, std::vector<geom::TriangleMesh> frames, double start, double fps, const std::string& source) {
    using R = Result<plugin::NodeTree>;
    if (frames.empty()) return R::failure("a mesh sequence needs at least one frame");
    if (!(fps > 0) || !std::isfinite(fps) || !std::isfinite(start)) return R::failure("a mesh sequence needs a positive frame rate and a finite start");
    plugin::NodeTree tree;
    Node group;
    group.id = 0;
    group.type = "group";
    group.name = name;
    tree.nodes.push_back(group);
    NodeId next = 1;
    const std::size_t n = frames.size();
    const auto timeOf = [&](std::size_t k) { return start + static_cast<double>(k) / fps; };
    for (std::size_t k = 0; k < n; ++k) {
        Node mesh;
        mesh.id = next++;
        mesh.type = "mesh";
        mesh.name = name + " frame " + std::to_string(k);
        mesh.properties["source"] = Value(source);
        mesh.mesh = std::make_shared<const geom::TriangleMesh>(std::move(frames[k]));
        tree.nodes[0].children.push_back(mesh.id);
        const std::size_t self = tree.nodes.size();
        tree.nodes.push_back(std::move(mesh));
        if (n == 1) continue;
        // Shown from its time to the next frame's: before the first key the first value holds.
        std::vector<double> times, values;
        if (k > 0) times.push_back(timeOf(0)), values.push_back(0);
        times.push_back(timeOf(k)), values.push_back(1);
        if (k + 1 < n) times.push_back(timeOf(k + 1)), values.push_back(0);
        Node track;
        track.id = next++;
        track.type = "animation";
        track.name = "frame " + std::to_string(k) + " shown";
        track.properties = {{"property", Value(std::string("visible"))}, {"times", Value(times)}, {"values", Value(values)},
                            {"interpolation", Value(std::string("step"))}};
        tree.nodes[self].children.push_back(track.id);
        tree.nodes.push_back(std::move(track));
    }
    return tree;
}

}  // namespace isolab::animation
