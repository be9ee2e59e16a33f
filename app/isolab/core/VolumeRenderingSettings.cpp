#include "VolumeRenderingSettings.h"

#include <QJsonArray>

#include <algorithm>
#include <cmath>
#include <utility>

namespace isolab::app {

const char* renderModeName(VolumeRenderMode mode) {
    switch (mode) {
    case VolumeRenderMode::Composite: return "composite";
    case VolumeRenderMode::MaximumIntensity: return "mip";
    case VolumeRenderMode::MinimumIntensity: return "minip";
    }
    return "composite";
}

std::optional<VolumeRenderMode> renderModeFromName(const std::string& name) {
    for (auto mode : {VolumeRenderMode::Composite, VolumeRenderMode::MaximumIntensity, VolumeRenderMode::MinimumIntensity})
        if (name == renderModeName(mode)) return mode;
    return std::nullopt;
}

const std::vector<std::string>& volumeRenderingPresetNames() {
    static const std::vector<std::string> names{"CT bone", "CT soft tissue", "CT lung", "CT MIP", "MR default", "MR MIP"};
    return names;
}

bool isCtPreset(const std::string& name) { return name.rfind("CT ", 0) == 0; }

std::optional<VolumeRenderingSettings> volumeRenderingPreset(const std::string& name, double lo, double hi, const VolumeRenderingSettings& base) {
    VolumeRenderingSettings s = base;
    s.preset = name;
    s.gradientOpacity.clear();
    s.mode = VolumeRenderMode::Composite;
    s.shading = true;
    s.ambient = 0.2;
    s.diffuse = 0.8;
    s.specular = 0.3;
    s.specularPower = 20;
    if (!(hi > lo)) hi = lo + 1;
    const double r = hi - lo;
    using C = std::array<double, 3>;
    if (name == "CT bone") {
        // After 3D Slicer's "CT-Bone", its ramp started above soft tissue (150 HU) so that the
        // skeleton shows through the body rather than behind a red haze of muscle.
        s.points = {{-1024, 0, C{0, 0, 0}}, {150, 0, C{0.73, 0.25, 0.30}}, {300, 0.3, C{0.91, 0.82, 0.55}}, {700, 0.7, C{1, 0.97, 0.9}},
                    {3071, 0.8, C{1, 1, 1}}};
    } else if (name == "CT soft tissue") {
        s.points = {{-1024, 0, C{0, 0, 0}}, {-220, 0, C{0.55, 0.25, 0.15}}, {-100, 0.02, C{0.88, 0.72, 0.45}}, {40, 0.08, C{0.80, 0.33, 0.26}},
                    {120, 0.15, C{0.90, 0.55, 0.45}}, {300, 0.60, C{1, 0.96, 0.88}}, {3071, 0.80, C{1, 1, 1}}};
        s.gradientOpacity = {{0, 0.3}, {40, 1}};
    } else if (name == "CT lung") {
        s.points = {{-1024, 0, C{0, 0, 0}}, {-950, 0, C{0.25, 0.15, 0.15}}, {-780, 0.12, C{0.85, 0.55, 0.48}}, {-550, 0.25, C{1, 0.82, 0.72}},
                    {-300, 0, C{1, 0.9, 0.8}}, {3071, 0, C{1, 1, 1}}};
    } else if (name == "CT MIP") {
        s.mode = VolumeRenderMode::MaximumIntensity;
        s.shading = false;
        // Opaque grey from soft tissue up: the brightest voxel along each ray, on black.
        s.points = {{-200, 0, C{0, 0, 0}}, {100, 1, C{0.2, 0.2, 0.2}}, {1300, 1, C{1, 1, 1}}};
    } else if (name == "MR default") {
        s.points = {{lo, 0, C{0, 0, 0}}, {lo + 0.15 * r, 0, C{0.45, 0.25, 0.20}}, {lo + 0.5 * r, 0.3, C{0.90, 0.70, 0.60}}, {hi, 0.8, C{1, 1, 1}}};
    } else if (name == "MR MIP") {
        s.mode = VolumeRenderMode::MaximumIntensity;
        s.shading = false;
        s.points = {{lo, 0, C{0, 0, 0}}, {hi, 1, C{1, 1, 1}}};
    } else {
        return std::nullopt;
    }
    return s;
}

VolumeRenderingSettings defaultVolumeRendering(bool ct, double lo, double hi, const std::optional<std::array<double, 6>>& boundsMm) {
    auto s = volumeRenderingPreset(ct ? "CT bone" : "MR default", lo, hi);
    s->enabled = false;
    if (boundsMm) s->cropMm = *boundsMm;
    return *s;
}

std::array<double, 6> volumeBoundsMm(const volume::Volume& volume) {
    std::array<double, 6> b{1e300, -1e300, 1e300, -1e300, 1e300, -1e300};
    const auto& d = volume.dims();
    for (int64_t k = 0; k < d[2]; k += std::max<int64_t>(1, d[2] - 1))
        for (int64_t j : {int64_t{0}, d[1] - 1})
            for (int64_t i : {int64_t{0}, d[0] - 1}) {
                const auto p = volume.geometry.patientFromVoxel(static_cast<double>(i), static_cast<double>(j), static_cast<double>(k));
                for (int a = 0; a < 3; ++a) {
                    b[2 * a] = std::min(b[2 * a], p[a]);
                    b[2 * a + 1] = std::max(b[2 * a + 1], p[a]);
                }
            }
    return b;
}

TransferPoint evaluateTransfer(const std::vector<TransferPoint>& points, double value) {
    if (points.empty()) return {value, 0, {0, 0, 0}};
    if (value <= points.front().value) return {value, points.front().opacity, points.front().colour};
    if (value >= points.back().value) return {value, points.back().opacity, points.back().colour};
    auto upper = std::upper_bound(points.begin(), points.end(), value, [](double v, const TransferPoint& p) { return v < p.value; });
    const TransferPoint& b = *upper;
    const TransferPoint& a = *(upper - 1);
    const double f = b.value > a.value ? (value - a.value) / (b.value - a.value) : 0;
    TransferPoint t{value, a.opacity + f * (b.opacity - a.opacity), {}};
    for (std::size_t c = 0; c < 3; ++c) t.colour[c] = a.colour[c] + f * (b.colour[c] - a.colour[c]);
    return t;
}

namespace {

QJsonArray numbers(const double* v, int n) {
    QJsonArray a;
    for (int i = 0; i < n; ++i) a.append(v[i]);
    return a;
}

bool readNumbers(const QJsonValue& value, double* out, int n) {
    const QJsonArray a = value.toArray();
    if (a.size() != n) return false;
    for (int i = 0; i < n; ++i) {
        if (!a[i].isDouble()) return false;
        out[i] = a[i].toDouble();
    }
    return true;
}

}  // namespace

QJsonObject volumeRenderingToJson(const VolumeRenderingSettings& s) {
    QJsonObject o;
    o["enabled"] = s.enabled;
    o["preset"] = QString::fromStdString(s.preset);
    o["mode"] = renderModeName(s.mode);
    o["shading"] = s.shading;
    o["lighting"] = QJsonArray{s.ambient, s.diffuse, s.specular, s.specularPower};
    QJsonArray points;
    for (const auto& p : s.points) points.append(QJsonArray{p.value, p.opacity, p.colour[0], p.colour[1], p.colour[2]});
    o["points"] = points;
    QJsonArray gradient;
    for (const auto& g : s.gradientOpacity) gradient.append(QJsonArray{g.magnitude, g.opacity});
    o["gradientOpacity"] = gradient;
    o["cropping"] = s.cropping;
    o["cropMm"] = numbers(s.cropMm.data(), 6);
    QJsonArray planes;
    for (const auto& c : s.clipPlanes) planes.append(QJsonObject{{"originMm", numbers(c.originMm.data(), 3)}, {"normal", numbers(c.normal.data(), 3)}});
    o["clipPlanes"] = planes;
    o["interactiveQuality"] = s.interactiveQuality;
    o["interactiveFactor"] = s.interactiveFactor;
    o["sampleDistanceMm"] = s.sampleDistanceMm;
    return o;
}

Result<VolumeRenderingSettings> volumeRenderingFromJson(const QJsonObject& o) {
    using R = Result<VolumeRenderingSettings>;
    VolumeRenderingSettings s;
    auto boolean = [&](const char* key, bool& out) {
        if (!o.contains(key)) return true;
        if (!o[key].isBool()) return false;
        out = o[key].toBool();
        return true;
    };
    auto real = [&](const char* key, double& out) {
        if (!o.contains(key)) return true;
        if (!o[key].isDouble()) return false;
        out = o[key].toDouble();
        return true;
    };
    const std::pair<const char*, bool*> flags[] = {
        {"enabled", &s.enabled}, {"shading", &s.shading}, {"cropping", &s.cropping}, {"interactiveQuality", &s.interactiveQuality}};
    for (const auto& [key, target] : flags)
        if (!boolean(key, *target)) return R::failure(std::string("volumeRendering.") + key + " must be true or false");
    if (!real("interactiveFactor", s.interactiveFactor) || !(s.interactiveFactor >= 1 && s.interactiveFactor <= 16))
        return R::failure("volumeRendering.interactiveFactor must be a number from 1 to 16");
    if (!real("sampleDistanceMm", s.sampleDistanceMm) || s.sampleDistanceMm < 0)
        return R::failure("volumeRendering.sampleDistanceMm must be a number, 0 or more");
    s.preset = o["preset"].toString(QString::fromStdString(s.preset)).toStdString();
    const auto mode = renderModeFromName(o["mode"].toString("composite").toStdString());
    if (!mode) return R::failure("volumeRendering.mode must be composite, mip or minip");
    s.mode = *mode;
    if (o.contains("lighting")) {
        double l[4];
        if (!readNumbers(o["lighting"], l, 4)) return R::failure("volumeRendering.lighting must be four numbers");
        s.ambient = l[0], s.diffuse = l[1], s.specular = l[2], s.specularPower = l[3];
    }
    if (o.contains("points")) {
        s.points.clear();
        for (const auto& value : o["points"].toArray()) {
            double v[5];
            if (!readNumbers(value, v, 5)) return R::failure("volumeRendering.points: each point must be five numbers (value, opacity, r, g, b)");
            s.points.push_back({v[0], std::clamp(v[1], 0.0, 1.0), {std::clamp(v[2], 0.0, 1.0), std::clamp(v[3], 0.0, 1.0), std::clamp(v[4], 0.0, 1.0)}});
        }
        if (s.points.size() < 2) return R::failure("volumeRendering.points needs at least two points");
        std::stable_sort(s.points.begin(), s.points.end(), [](const auto& a, const auto& b) { return a.value < b.value; });
    } else {
        s = *volumeRenderingPreset(isCtPreset(s.preset) ? s.preset : "CT bone", 0, 1, s);
    }
    if (o.contains("gradientOpacity")) {
        s.gradientOpacity.clear();
        for (const auto& value : o["gradientOpacity"].toArray()) {
            double v[2];
            if (!readNumbers(value, v, 2)) return R::failure("volumeRendering.gradientOpacity: each point must be two numbers");
            s.gradientOpacity.push_back({v[0], std::clamp(v[1], 0.0, 1.0)});
        }
        std::stable_sort(s.gradientOpacity.begin(), s.gradientOpacity.end(), [](const auto& a, const auto& b) { return a.magnitude < b.magnitude; });
    }
    if (o.contains("cropMm") && !readNumbers(o["cropMm"], s.cropMm.data(), 6)) return R::failure("volumeRendering.cropMm must be six numbers");
    for (const auto& value : o["clipPlanes"].toArray()) {
        ClipPlane c;
        const QJsonObject plane = value.toObject();
        if (!readNumbers(plane["originMm"], c.originMm.data(), 3) || !readNumbers(plane["normal"], c.normal.data(), 3))
            return R::failure("volumeRendering.clipPlanes: each needs originMm and normal (three numbers each)");
        s.clipPlanes.push_back(c);
    }
    return s;
}

}  // namespace isolab::app
