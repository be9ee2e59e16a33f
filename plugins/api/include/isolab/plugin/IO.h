#pragma once
/// @file IO.h
/// @brief File importers and exporters a plugin registers, chosen by file extension: to and from a
/// TriangleMesh, or to and from scene nodes. The host registers OBJ, PLY, STL and OFF (libgeom) as
/// "core".

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "isolab/geom/Result.h"
#include "isolab/geom/TriangleMesh.h"
#include "isolab/plugin/Scene.h"

namespace isolab::plugin {

class Context;

struct MeshImporter {
    std::string id;  ///< "core.ply"
    std::string label;
    std::vector<std::string> extensions;  ///< lower case with the dot: {".ply"}
    std::function<Result<geom::TriangleMesh>(const std::filesystem::path& path, Context& context)> read;
};

struct MeshExporter {
    std::string id;
    std::string label;
    std::vector<std::string> extensions;
    /// Writes atomically (isolab::AtomicFile), failing with a message naming the file.
    std::function<Status(const geom::TriangleMesh& mesh, const std::filesystem::path& path, Context& context)> write;
};

/// Reads a file into nodes (e.g. a POV-Ray scene, a BVH skeleton): the host adds the tree.
struct SceneImporter {
    std::string id;
    std::string label;
    std::vector<std::string> extensions;
    std::function<Result<NodeTree>(const std::filesystem::path& path, Context& context)> read;
};

/// Writes the subtree of a node (the root for the whole scene).
struct SceneExporter {
    std::string id;
    std::string label;
    std::vector<std::string> extensions;
    std::function<Status(const Scene& scene, NodeId subtree, const std::filesystem::path& path, Context& context)> write;
};

/// ".ply" for "a/b.PLY" (lower case; "" when there is none). ".nii.gz"-style double extensions are
/// matched by MatchesExtension below.
std::string lowerExtension(const std::filesystem::path& path);
/// True when the file name ends with one of @p extensions (case-insensitive).
bool matchesExtension(const std::filesystem::path& path, const std::vector<std::string>& extensions);

}  // namespace isolab::plugin
