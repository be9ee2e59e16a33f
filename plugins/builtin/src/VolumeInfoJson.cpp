#include "VolumeInfoJson.h"

#include <cmath>

namespace isolab::builtin {
using nlohmann::json;

namespace {
json vec(const geom::Vec3d& v) { return json::array({v.x, v.y, v.z}); }
json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
}  // namespace

json geometryReportJson(const volume::GeometryReport& report, const volume::VolumeGeometry& geometry) {
    json g;
    g["uniform"] = report.uniform;
    g["tilt_degrees"] = report.tiltDegrees;
    g["nominal_slice_spacing_mm"] = report.nominalSliceSpacingMm;
    g["per_slice_positions"] = !geometry.isAffine();
    g["placed_in_patient_space"] = report.placedInPatientSpace;
    json gaps = json::array();
    for (const auto& gap : report.gaps)
        gaps.push_back({{"after_slice", gap.afterSlice}, {"spacing_mm", gap.spacingMm}, {"missing_slices", gap.missingSlices}});
    g["gaps"] = gaps;
    json histogram = json::array();
    for (const auto& bin : report.spacingHistogram) histogram.push_back({{"spacing_mm", bin.spacingMm}, {"count", bin.count}});
    g["spacing_histogram"] = histogram;
    return g;
}

json volumeInfoJson(const volume::LoadedVolume& loaded) {
    const volume::Volume& v = loaded.volume;
    json j;
    j["format"] = volume::volumeFormatName(loaded.format);
    j["dims"] = json::array({v.dims()[0], v.dims()[1], v.dims()[2]});
    j["spacing"] = json::array({v.geometry.spacingMm[0], v.geometry.spacingMm[1], v.geometry.spacingMm[2]});
    j["origin"] = vec(v.geometry.originMm);
    // Columns of the direction matrix: the LPS directions of the i, j and k axes.
    j["direction"] = json::array({vec(v.geometry.direction.column(0)), vec(v.geometry.direction.column(1)), vec(v.geometry.direction.column(2))});
    j["scalar_type"] = volume::scalarTypeName(v.scalarType());
    const auto range = v.range();
    j["range"] = json::array({number(range[0]), number(range[1])});
    j["geometry"] = geometryReportJson(v.report, v.geometry);
    j["warnings"] = v.report.warnings;
    if (auto it = v.metadata.find("Modality"); it != v.metadata.end()) j["modality"] = it->second;
    if (v.colour) j["colour"] = {{"photometric", v.colour->photometric}, {"stored_bits", v.colour->storedBits}};
    if (loaded.format == volume::VolumeFormat::DicomSeries) {
        json series = json::array();
        for (const auto& s : loaded.series) {
            json entry = {{"uid", s.uid}, {"description", s.description}, {"modality", s.modality}, {"slices", s.slices},
                          {"rows", s.rows}, {"columns", s.columns}, {"kind", s.kind}, {"files", s.files}, {"openable", s.openable},
                          {"placed", s.placed}, {"volumes", s.volumes}};
            if (!s.openable) entry["reason"] = s.reason;
            series.push_back(std::move(entry));
        }
        j["series"] = series;
        j["selected_series"] = loaded.selectedSeries;
    }
    return j;
}

}  // namespace isolab::builtin
