// The sweep spec (docs/sweep-spec.md) to a mesh: strict JSON reading, then libgeom's sweep,
// extrude and revolve (course notes 8.1).
#include "isolab/spec/SweepSpec.h"

#include <cmath>
#include <numbers>

#include "isolab/spec/SpecReader.h"
#include "isolab/geom/Sweep.h"

namespace isolab::spec {

namespace {

constexpr double kDegrees = std::numbers::pi / 180;

/// {"points": [[u, v], ...], "closed": true} | {"circle": {"radius", "segments"}} |
/// {"ellipse": {"radii": [a, b], "segments"}}.
geom::CrossSection readSection(const nlohmann::json& json, const std::string& path) {
    ObjectReader r(json, path);
    const int shapes = int(r.has("points")) + int(r.has("circle")) + int(r.has("ellipse"));
    if (shapes != 1) throw SpecError{path, "needs exactly one of points, circle, ellipse"};
    geom::CrossSection section;
    if (r.has("circle")) {
        ObjectReader c(r.required("circle"), r.pathOf("circle"));
        const double radius = c.number("radius", std::nullopt, Range::positive());
        const int segments = c.integer("segments", 32, 3, 100000);
        c.finish();
        section = geom::circleSection(radius, segments);
    } else if (r.has("ellipse")) {
        ObjectReader e(r.required("ellipse"), r.pathOf("ellipse"));
        const auto radii = e.numbers("radii", 2, std::nullopt, Range::positive());
        const int segments = e.integer("segments", 32, 3, 100000);
        e.finish();
        for (int i = 0; i < segments; ++i) {
            const double a = 2 * std::numbers::pi * i / segments;
            section.points.push_back({radii[0] * std::cos(a), radii[1] * std::sin(a)});
        }
    } else {
        section.closed = r.boolean("closed", true);
        section.points = r.points2("points", section.closed ? 3 : 2);
    }
    r.finish();
    return section;
}

/// A libgeom failure with the JSON path of the part it concerns put in front of its location.
Result<geom::TriangleMesh> located(Result<geom::TriangleMesh> mesh, const std::filesystem::path& file, const std::string& path) {
    if (mesh) return mesh;
    std::vector<Diagnostic> diagnostics = mesh.diagnostics();
    for (auto& d : diagnostics) {
        // Point at the part of the spec libgeom names ("path vertex 3", "section edges 2 and 7").
        const std::string where = d.location + " " + d.message;
        const std::string part = where.find("path") != std::string::npos      ? "path"
                                 : where.find("section") != std::string::npos ? "section"
                                 : where.find("profile") != std::string::npos ? "profile"
                                                                              : "";
        d.location = file.string() + ": " + displayPath(part.empty() ? path : childPath(path, part)) + (d.location.empty() ? "" : " (" + d.location + ")");
    }
    return Result<geom::TriangleMesh>::failure(std::move(diagnostics));
}

Result<geom::TriangleMesh> general(ObjectReader& r, const std::filesystem::path& file) {
    const geom::CrossSection section = readSection(r.required("section"), r.pathOf("section"));
    ObjectReader p(r.required("path"), r.pathOf("path"));
    const bool closed = p.boolean("closed", false);
    std::vector<geom::Point3> points = p.points3("points", closed ? 3 : 2);
    p.finish();
    geom::SweepOptions options;
    options.pathSamples = r.integer("samples", 0, 0, 1000000);
    options.twistRadians = r.number("twist_deg", 0.0) * kDegrees;
    const auto scale = r.numbers("scale", 2, std::vector<double>{1, 1}, Range::positive());
    options.startScale = scale[0];
    options.endScale = scale[1];
    options.frames = r.choice("frames", {"rotation-minimising", "fixed"}, "rotation-minimising") == "fixed" ? geom::SweepFrames::Fixed
                                                                                                       : geom::SweepFrames::RotationMinimising;
    if (r.has("initial_u")) {
        const auto u = r.numbers("initial_u", 3);
        options.initialU = {u[0], u[1], u[2]};
    }
    options.mitreCorners = r.boolean("mitre", true);
    options.capped = r.boolean("caps", true);
    r.finish();
    const geom::PolylineCurve curve(std::move(points), closed);
    return located(geom::sweep(section, curve, options), file, r.path());
}

Result<geom::TriangleMesh> extrusion(ObjectReader& r, const std::filesystem::path& file) {
    const geom::CrossSection section = readSection(r.required("section"), r.pathOf("section"));
    geom::ExtrusionSpec spec;
    spec.height = r.number("height", std::nullopt, Range::positive());
    spec.segments = r.integer("segments", 1, 1, 1000000);
    spec.twistRadians = r.number("twist_deg", 0.0) * kDegrees;
    spec.endScale = r.number("end_scale", 1.0, Range::positive());
    spec.capped = r.boolean("caps", true);
    r.finish();
    return located(geom::extrude(section, spec), file, r.path());
}

Result<geom::TriangleMesh> revolution(ObjectReader& r, const std::filesystem::path& file) {
    ObjectReader p(r.required("profile"), r.pathOf("profile"));
    geom::RevolutionSpec spec;
    spec.closedProfile = p.boolean("closed", false);
    spec.profile = p.points2("points", spec.closedProfile ? 3 : 2);
    p.finish();
    for (std::size_t i = 0; i < spec.profile.size(); ++i)
        if (spec.profile[i].x < 0)
            throw SpecError{childPath(childPath(p.pathOf("points"), i), std::size_t{0}), "the radius must be >= 0 (got " + formatNumber(spec.profile[i].x) + ")"};
    spec.angleRadians = r.number("angle_deg", 360.0, Range{0, 360, true}) * kDegrees;
    spec.segments = r.integer("segments", 64, 3, 1000000);
    spec.capped = r.boolean("caps", true);
    r.finish();
    return located(geom::revolve(spec), file, r.path());
}

}  // namespace

Result<geom::TriangleMesh> sweepFromSpec(const nlohmann::json& json, const std::string& path, const std::filesystem::path& file) {
    try {
        ObjectReader r(json, path);
        const std::string kind = r.choice("kind", {"general", "extrusion", "revolution"}, "general");
        r.has("name");  // a label for the reader, not used
        if (kind == "extrusion") return extrusion(r, file);
        if (kind == "revolution") return revolution(r, file);
        return general(r, file);
    } catch (const SpecError& e) {
        return Result<geom::TriangleMesh>::failure({specDiagnostic(file, e)});
    }
}

}  // namespace isolab::spec
