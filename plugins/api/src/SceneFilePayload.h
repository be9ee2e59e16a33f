#pragma once
// Mesh sidecar files of scene format versions 2 and 3 (SceneFile.h): which meshes go to a file and its
// name, writing them beside a scene file (and undoing that), deleting old ones, and reading a
// node's reference back. Internal to plugins/api.
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "isolab/geom/Result.h"
#include "isolab/geom/TriangleMesh.h"

namespace isolab::plugin::detail {

/// FNV-1a 64 of the mesh: vertex and triangle counts (uint64 LE), positions, normals (when it has
/// them), colours (when it has them) and triangles (float32 / uint32 LE).
std::uint64_t meshHash(const geom::TriangleMesh& mesh);

/// The meshes of one save that go to sidecar files, and what the save did in the payload folder.
class SidecarPlan {
public:
    explicit SidecarPlan(const std::filesystem::path& sceneFile);

    /// The reference for @p mesh ("<file name>.payload/mesh-<16 hex>.ply"), or empty when the
    /// mesh stays inline (no triangles, a repeated corner, normals or colours that do not match
    /// the vertices, a colour component outside [0, 1]).
    std::string add(const std::shared_ptr<const geom::TriangleMesh>& mesh);
    bool empty() const { return m_meshes.empty(); }

    /// Writes the files not already there with their expected size; on failure deletes what it
    /// wrote. The message names the scene file and the mesh file.
    Status write();
    /// Deletes the files write() created, and the folder when write() created it (the save failed).
    void rollBack();
    /// Deletes the "mesh-*.ply" files of the folder this plan does not name (and the folder when
    /// it is left empty); a warning for each that cannot be deleted.
    std::vector<Diagnostic> removeStale() const;

private:
    std::filesystem::path m_sceneFile;
    std::filesystem::path m_folder;
    std::string m_folderName;
    std::map<std::string, std::shared_ptr<const geom::TriangleMesh>> m_meshes;  ///< by file name
    std::vector<std::filesystem::path> m_created;
    bool m_createdFolder = false;
};

/// Reads the mesh files a scene file's nodes name, each file once (nodes naming the same file
/// share the mesh).
class SidecarReader {
public:
    /// @p baseDir: the scene file's folder; empty: every reference is an error.
    explicit SidecarReader(std::filesystem::path baseDir) : m_baseDir(std::move(baseDir)) {}

    /// Reads the mesh that @p ref ({"file", "vertices", "triangles"}) names. @p location is the
    /// scene file, @p pointer the JSON path of the node's "mesh". Warnings of the PLY reader are
    /// added to @p warnings.
    Result<std::shared_ptr<const geom::TriangleMesh>> read(const nlohmann::json& ref, const std::string& location,
                                                           const std::string& pointer, std::vector<Diagnostic>& warnings);

private:
    std::filesystem::path m_baseDir;
    std::map<std::string, std::shared_ptr<const geom::TriangleMesh>> m_read;
};

}  // namespace isolab::plugin::detail
