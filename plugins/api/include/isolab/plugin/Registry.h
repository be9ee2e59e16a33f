#pragma once
/// @file Registry.h
/// @brief Everything the loaded plugins offer: algorithms (and their CLI verbs), node types,
/// importers and exporters, scene renderers, video exporters. A plugin adds to a Registrar during registration; the host commits it
/// to the Registry all or nothing, so a plugin that fails half-way leaves no trace.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "isolab/geom/Result.h"
#include "isolab/plugin/Algorithm.h"
#include "isolab/plugin/IO.h"
#include "isolab/plugin/NodeType.h"
#include "isolab/plugin/SceneRenderer.h"
#include "isolab/plugin/VideoExporter.h"

namespace isolab::plugin {

/// What one plugin registers; handed to its registration function.
class Registrar {
public:
    explicit Registrar(std::string pluginName) : m_plugin(std::move(pluginName)) {}
    const std::string& pluginName() const { return m_plugin; }

    void addAlgorithm(std::unique_ptr<Algorithm> algorithm) { m_algorithms.push_back(std::move(algorithm)); }
    void addNodeType(NodeTypeSpec spec) { m_nodeTypes.push_back(std::move(spec)); }
    void addMeshImporter(MeshImporter importer) { m_meshImporters.push_back(std::move(importer)); }
    void addMeshExporter(MeshExporter exporter) { m_meshExporters.push_back(std::move(exporter)); }
    void addSceneImporter(SceneImporter importer) { m_sceneImporters.push_back(std::move(importer)); }
    void addSceneExporter(SceneExporter exporter) { m_sceneExporters.push_back(std::move(exporter)); }
    void addSceneRenderer(SceneRenderer renderer) { m_sceneRenderers.push_back(std::move(renderer)); }
    void addVideoExporter(VideoExporter exporter) { m_videoExporters.push_back(std::move(exporter)); }

private:
    friend class Registry;
    std::string m_plugin;
    std::vector<std::unique_ptr<Algorithm>> m_algorithms;
    std::vector<NodeTypeSpec> m_nodeTypes;
    std::vector<MeshImporter> m_meshImporters;
    std::vector<MeshExporter> m_meshExporters;
    std::vector<SceneImporter> m_sceneImporters;
    std::vector<SceneExporter> m_sceneExporters;
    std::vector<SceneRenderer> m_sceneRenderers;
    std::vector<VideoExporter> m_videoExporters;
};

/// What a plugin contributed, by id (for the plugin report).
struct Contribution {
    std::vector<std::string> algorithms, verbs, nodeTypes, importers, exporters, renderers, videoExporters;
};

class Registry {
public:
    Registry() = default;
    Registry(const Registry&) = delete;
    Registry& operator=(const Registry&) = delete;

    /// Verbs the host has already (isolab-cli's built-ins); an algorithm claiming one is refused.
    void reserveVerbs(const std::vector<std::string>& verbs);

    /// Checks everything in @p registrar (ids and verbs unique and well formed, parameter tables
    /// valid, importers with extensions and functions) and adds it all, or nothing with every
    /// problem listed.
    Status add(Registrar&& registrar);

    const Algorithm* algorithm(const std::string& id) const;
    const Algorithm* algorithmForVerb(const std::string& verb) const;
    std::vector<const Algorithm*> algorithms() const;
    /// The plugin that registered an algorithm, node type, importer or exporter id ("" if none).
    std::string ownerOf(const std::string& id) const;
    /// The same for one kind: "algorithm", "node type", "mesh importer", "mesh exporter",
    /// "scene importer", "scene exporter", "scene renderer", "video exporter".
    std::string ownerOf(const std::string& kind, const std::string& id) const;
    Contribution contributionOf(const std::string& plugin) const;

    const NodeTypes& nodeTypes() const { return m_nodeTypes; }

    /// The first registered importer/exporter whose extensions match the file name, or nullptr.
    const MeshImporter* meshImporterFor(const std::filesystem::path& path) const;
    const MeshExporter* meshExporterFor(const std::filesystem::path& path) const;
    const SceneImporter* sceneImporterFor(const std::filesystem::path& path) const;
    const SceneExporter* sceneExporterFor(const std::filesystem::path& path) const;
    const std::vector<MeshImporter>& meshImporters() const { return m_meshImporters; }
    const std::vector<MeshExporter>& meshExporters() const { return m_meshExporters; }
    const std::vector<SceneImporter>& sceneImporters() const { return m_sceneImporters; }
    const std::vector<SceneExporter>& sceneExporters() const { return m_sceneExporters; }
    /// Renderers in registration order (the first is the default), or by id (nullptr if none).
    const std::vector<SceneRenderer>& sceneRenderers() const { return m_sceneRenderers; }
    const SceneRenderer* sceneRenderer(const std::string& id) const;
    /// The first registered video exporter whose extensions match the file name, or nullptr; all
    /// of them in registration order.
    const VideoExporter* videoExporterFor(const std::filesystem::path& path) const;
    const std::vector<VideoExporter>& videoExporters() const { return m_videoExporters; }

    /// Reads a mesh with the importer for its extension (fails naming the file when there is none).
    Result<geom::TriangleMesh> readMesh(const std::filesystem::path& path, Context& context) const;
    /// Writes a mesh with the exporter for its extension.
    Status writeMesh(const geom::TriangleMesh& mesh, const std::filesystem::path& path, Context& context) const;

    /// Drops everything (before the plugins' code is unloaded).
    void clear();

private:
    struct Owned {
        std::string kind, id, plugin;
    };
    std::vector<std::unique_ptr<Algorithm>> m_algorithms;
    NodeTypes m_nodeTypes;
    std::vector<MeshImporter> m_meshImporters;
    std::vector<MeshExporter> m_meshExporters;
    std::vector<SceneImporter> m_sceneImporters;
    std::vector<SceneExporter> m_sceneExporters;
    std::vector<SceneRenderer> m_sceneRenderers;
    std::vector<VideoExporter> m_videoExporters;
    std::vector<Owned> m_owners;
    std::vector<std::string> m_reservedVerbs;
};

/// Registers the host's own contributions as plugin "core": coreNodeTypes() and OBJ/PLY/STL mesh
/// import and export through libgeom.
void registerCore(Registrar& registrar);

}  // namespace isolab::plugin
