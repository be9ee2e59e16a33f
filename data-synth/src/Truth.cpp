// Truth as JSON (nlohmann-json stays inside this file).
#include "isolab/synth/Truth.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "isolab/geom/AtomicFile.h"

namespace isolab::synth {

namespace {

using nlohmann::ordered_json;

ordered_json vec(const geom::Vec3d& v) { return ordered_json::array({v.x, v.y, v.z}); }

ordered_json number(double v) { return std::isfinite(v) ? ordered_json(v) : ordered_json(nullptr); }

ordered_json structureJson(const StructureTruth& s) {
    ordered_json j;
    j["name"] = s.name;
    j["shape"] = s.shape;
    j["value"] = number(s.value);
    j["level"] = number(s.level);
    j["volume_mm3"] = number(s.volumeMm3);
    j["area_mm2"] = number(s.areaMm2);
    j["centroid_lps_mm"] = vec(s.centroidLpsMm);
    ordered_json params = ordered_json::object();
    for (const auto& [name, values] : s.parameters) {
        if (values.size() == 1) params[name] = number(values.front());
        else {
            ordered_json a = ordered_json::array();
            for (double v : values) a.push_back(number(v));
            params[name] = a;
        }
    }
    j["parameters"] = params;
    return j;
}

}  // namespace

std::string truthToJson(const Truth& t) {
    ordered_json j;
    j["format"] = "isolab-synth-truth";
    j["version"] = 1;
    j["kind"] = t.kind;
    j["units"] = {{"length", "mm"}, {"intensity", "stored value"}, {"space", "LPS"}};
    j["scalar_type"] = t.scalarType;
    j["suggested_level"] = number(t.suggestedLevel);
    j["object"] = {{"description", t.objectDescription},
                   {"level", number(t.suggestedLevel)},
                   {"volume_mm3", number(t.volumeMm3)},
                   {"area_mm2", number(t.areaMm2)},
                   {"centroid_lps_mm", vec(t.centroidLpsMm)}};
    j["background_value"] = number(t.backgroundValue);
    j["edge_half_width_mm"] = number(t.edgeHalfWidthMm);
    j["noise"] = {{"sigma", number(t.noiseSigma)}, {"seed", t.seed}};
    ordered_json structures = ordered_json::array();
    for (const auto& s : t.structures) structures.push_back(structureJson(s));
    j["structures"] = structures;

    const GeometryTruth& g = t.geometry;
    ordered_json geo;
    geo["dims"] = g.dims;
    geo["full_dims"] = g.fullDims;
    geo["spacing_mm"] = g.spacingMm;
    geo["slice_step_mm"] = g.sliceStepMm;
    geo["tilt_degrees"] = g.tiltDegrees;
    geo["missing_slices"] = g.missingSlices;
    geo["origin_lps_mm"] = vec(g.originLpsMm);
    geo["direction_columns"] = ordered_json::array({vec(g.direction.column(0)), vec(g.direction.column(1)),
                                                    vec(g.direction.column(2))});
    ordered_json positions = ordered_json::array();
    for (const auto& p : g.slicePositionsMm) positions.push_back(vec(p));
    geo["slice_positions_lps_mm"] = positions;
    j["geometry"] = geo;
    j["notes"] = t.notes;
    return j.dump(2) + "\n";
}

Status writeTruth(const Truth& truth, const std::filesystem::path& path) {
    const std::string text = truthToJson(truth);
    AtomicFile file(path);
    if (auto opened = file.open(); !opened) return opened;
    file.write(text.data(), text.size());
    return file.commit();
}

std::filesystem::path truthPathFor(const std::filesystem::path& volumePath) {
    std::filesystem::path p = volumePath;
    while (!p.empty() && !p.has_filename()) p = p.parent_path();  // "folder/" → "folder"
    std::string name = p.filename().string();
    for (const char* ext : {".nii.gz", ".nii", ".nrrd", ".nhdr", ".mha", ".mhd"}) {
        const std::string e(ext);
        if (name.size() > e.size() && name.compare(name.size() - e.size(), e.size(), e) == 0) {
            name.resize(name.size() - e.size());
            break;
        }
    }
    return p.parent_path() / (name + ".truth.json");
}

}  // namespace isolab::synth
