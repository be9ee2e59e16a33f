#pragma once
// JSON views of libvolume results for isolab-cli (the contract in DESIGN.md, "Headless contract").
#include <nlohmann/json.hpp>

#include "isolab/geom/MeshMetrics.h"
#include "isolab/volume/VolumeIO.h"

namespace isolab::builtin {

nlohmann::json geometryReportJson(const volume::GeometryReport& report, const volume::VolumeGeometry& geometry);
/// format, dims, spacing, origin, direction, scalar_type, range, geometry, warnings (+ series).
nlohmann::json volumeInfoJson(const volume::LoadedVolume& loaded);

}  // namespace isolab::builtin
