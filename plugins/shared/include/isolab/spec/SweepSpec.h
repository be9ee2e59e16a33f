#pragma once
/// @file SweepSpec.h
/// @brief The sweep spec (docs/sweep-spec.md): a JSON object describing an extrusion, a surface of
/// revolution or a general sweep (section polygon, path polyline, twist, scale, frames, caps),
/// read strictly (SpecReader.h) and turned into a mesh through libgeom (Sweep.h). In
/// isolab_plugin_shared (plugins/shared): used by the sweeps plugin's `sweep` verb and by the CSG
/// spec's "sweep" leaves (primitives plugin). Qt-free.

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "isolab/geom/Result.h"
#include "isolab/geom/TriangleMesh.h"

namespace isolab::spec {

/// Builds the mesh a sweep spec describes. @p json is the spec object found at the JSON pointer
/// @p path ("" for a whole file, "/root/children/2/sweep" inside a CSG spec); @p file names the
/// spec in messages. Fails with one diagnostic "file: /pointer/key: problem" for a malformed spec,
/// and with the pointer of the section, profile or path for geometry libgeom refuses (cusps,
/// zero-length segments, self-intersecting sections).
Result<geom::TriangleMesh> sweepFromSpec(const nlohmann::json& json, const std::string& path, const std::filesystem::path& file);

}  // namespace isolab::spec
