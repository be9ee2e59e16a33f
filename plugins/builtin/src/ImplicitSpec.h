#pragma once
// The JSON spec of `isolab-cli implicit` (docs/implicit-spec.md): parsed and validated strictly
// (unknown keys, wrong types and bad values are errors naming the JSON pointer), by the one spec
// reader of plugins/shared (isolab/spec/SpecReader.h).
#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "isolab/geom/ImplicitField.h"
#include "isolab/geom/Result.h"

namespace isolab::builtin {

struct ImplicitVolumeSpec {
    std::filesystem::path path;  ///< resolved against the spec's folder
    double level = 0;            ///< iso value of the volume's surface (its units, HU for CT)
    double gain = 1;             ///< field units per mm of signed distance
    std::optional<std::string> series;  ///< DICOM SeriesInstanceUID
};

struct ImplicitSpec {
    double level = 0.5;
    std::optional<double> resolutionMm;
    /// The combination tree; "volume" leaves are External nodes without a distance field yet.
    geom::ImplicitNode root;
    std::optional<ImplicitVolumeSpec> volume;
    /// The widest smooth-union blend above a volume leaf, converted to mm (for the distance band).
    double volumeBlendMm = 0;
};

/// Parses a spec. Errors read "/sources/2/radius: must be positive (got -2)" (the caller prefixes the file).
Result<ImplicitSpec> parseImplicitSpec(const nlohmann::json& spec, const std::filesystem::path& specFolder);

/// Attaches a distance field to every volume leaf of the tree.
void attachVolumeDistance(geom::ImplicitNode& node, const std::shared_ptr<const geom::DistanceFunction>& distance);

}  // namespace isolab::builtin
