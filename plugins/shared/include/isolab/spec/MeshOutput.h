#pragma once
/// @file MeshOutput.h
/// @brief What the primitives and sweeps algorithms do with the mesh they made: write it (when an
/// output is given), measure it for the report (vertices, triangles, volume, area, watertight), and
/// optionally return the scene change that adds it. In isolab_plugin_shared (plugins/shared), linked
/// by both plugins; Qt-free.

#include <filesystem>
#include <memory>
#include <string>

#include "isolab/geom/TriangleMesh.h"
#include "isolab/plugin/Algorithm.h"
#include "isolab/plugin/Command.h"

namespace isolab::spec {

/// Writes @p mesh to @p output (skipped when empty) and fills the common report keys: output,
/// vertices, triangles, volume_mm3, area_mm2, watertight, boundary_edges. Fails (nothing written)
/// when there is no registry or the exporter fails.
Status writeAndReport(const geom::TriangleMesh& mesh, const std::filesystem::path& output, plugin::Context& context,
                      plugin::RunOutput& out);

/// The command adding @p mesh to the document as a mesh node named @p name, source @p source.
std::unique_ptr<plugin::Command> addMeshNode(geom::TriangleMesh mesh, std::string name, const std::string& source);

}  // namespace isolab::spec
