// The one transform dialect of the spec files (SpecTransform.h).
#include "isolab/spec/SpecTransform.h"

#include <numbers>

#include "isolab/spec/SpecReader.h"

namespace isolab::spec {

namespace {

using json = nlohmann::json;

constexpr double kDegrees = std::numbers::pi / 180;
const char* const kRotationForms = "must be {\"axis\": [x, y, z], \"angle_deg\": a} or [rx, ry, rz] (degrees about x, then y, then z)";

geom::Transform axisAngle(const json& j, const std::string& path) {
    ObjectReader r(j, path);
    const auto axis = r.numbers("axis", 3);
    const double angle = r.number("angle_deg");
    r.finish();
    if (axis[0] == 0 && axis[1] == 0 && axis[2] == 0) throw SpecError{r.pathOf("axis"), "must not be the zero vector"};
    return geom::Transform::rotate(angle * kDegrees, {axis[0], axis[1], axis[2]});
}

geom::Transform rotation(const json& j, const std::string& path) {
    if (j.is_object()) return axisAngle(j, path);
    if (!j.is_array()) throw SpecError{path, std::string(kRotationForms) + ", not " + jsonKind(j)};
    if (!j.empty() && j.front().is_number()) {
        const auto r = checkedNumbers(j, path, 3);
        return geom::Transform::rotateZ(r[2] * kDegrees) * geom::Transform::rotateY(r[1] * kDegrees) * geom::Transform::rotateX(r[0] * kDegrees);
    }
    // Also read: a list of axis-angle rotations, the first acting first (CSG specs before the one dialect).
    geom::Transform t;
    for (std::size_t i = 0; i < j.size(); ++i) {
        const std::string p = childPath(path, i);
        if (!j[i].is_object()) throw SpecError{p, std::string(kRotationForms) + ", not " + jsonKind(j[i])};
        t = axisAngle(j[i], p) * t;
    }
    return t;
}

geom::Transform matrix(const json& j, const std::string& path) {
    if (!j.is_array() || (j.size() != 16 && j.size() != 12))
        throw SpecError{path, "must be 16 numbers, a row-major 4x4 affine matrix" +
                                  (j.is_array() ? " (got " + std::to_string(j.size()) + ")" : std::string(", not ") + jsonKind(j))};
    const auto m = checkedNumbers(j, path, j.size());
    geom::Matrix4 matrix;  // the identity: 12 numbers (also read) are its first three rows
    for (std::size_t i = 0; i < m.size(); ++i) matrix(static_cast<int>(i / 4), static_cast<int>(i % 4)) = m[i];
    if (matrix(3, 0) != 0 || matrix(3, 1) != 0 || matrix(3, 2) != 0 || matrix(3, 3) != 1)
        throw SpecError{childPath(path, 12), "the last row must be 0, 0, 0, 1 (an affine transform)"};
    auto t = geom::Transform::fromMatrix(matrix);
    if (!t) throw SpecError{path, "is singular (no inverse)"};
    return *t;
}

/// One {"scale", "rotate", "translate"} or {"matrix"} object.
geom::Transform step(const json& j, const std::string& path) {
    if (!j.is_object()) throw SpecError{path, std::string("must be an object of scale, rotate and translate, or of matrix, not ") + jsonKind(j)};
    ObjectReader r(j, path);
    if (const auto* m = r.optional("matrix")) {
        if (r.has("translate") || r.has("rotate") || r.has("scale"))
            throw SpecError{r.pathOf("matrix"), "cannot be combined with translate, rotate or scale (use an array of transforms)"};
        r.finish();
        return matrix(*m, r.pathOf("matrix"));
    }
    geom::Transform scale;
    if (const auto* s = r.optional("scale")) {
        const std::string p = r.pathOf("scale");
        const std::vector<double> f = s->is_number() ? std::vector<double>(3, checkedNumber(*s, p)) : checkedNumbers(*s, p, 3);
        for (std::size_t i = 0; i < 3; ++i)
            if (f[i] == 0) throw SpecError{p, "factors must not be zero"};
        scale = geom::Transform::scale(f[0], f[1], f[2]);
    }
    geom::Transform rotate;
    if (const auto* rot = r.optional("rotate")) rotate = rotation(*rot, r.pathOf("rotate"));
    geom::Transform translate;
    if (r.has("translate")) {
        const auto d = r.numbers("translate", 3);
        translate = geom::Transform::translate({d[0], d[1], d[2]});
    }
    r.finish();
    return translate * rotate * scale;
}

}  // namespace

geom::Transform readTransform(const json& j, const std::string& path) {
    if (!j.is_array()) return step(j, path);
    geom::Transform t;
    for (std::size_t i = 0; i < j.size(); ++i) t = step(j[i], childPath(path, i)) * t;
    return t;
}

Result<geom::Transform> parseTransform(const json& j, const std::string& path) {
    try {
        return readTransform(j, path);
    } catch (const SpecError& e) {
        return Result<geom::Transform>::failure(e.message, displayPath(e.path));
    }
}

}  // namespace isolab::spec
