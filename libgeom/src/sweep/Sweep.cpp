#include "isolab/geom/Sweep.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <utility>

#include "isolab/geom/Math.h"
#include "isolab/geom/MeshNormals.h"
#include "primitives/MeshBuilder.h"

namespace isolab::geom {

using detail::MeshBuilder;
using detail::Row;

namespace {

double orient(const Point2& a, const Point2& b, const Point2& c) {
    return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

bool onSegment(const Point2& a, const Point2& b, const Point2& p) {
    return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
           p.y <= std::max(a.y, b.y);
}

/// Closed segments ab and cd share a point (touching counts).
bool segmentsIntersect(const Point2& a, const Point2& b, const Point2& c, const Point2& d) {
    const double o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
    if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0))) return true;
    if (o1 == 0 && onSegment(a, b, c)) return true;
    if (o2 == 0 && onSegment(a, b, d)) return true;
    if (o3 == 0 && onSegment(c, d, a)) return true;
    if (o4 == 0 && onSegment(c, d, b)) return true;
    return false;
}

double signedArea(const std::vector<Point2>& p) {
    double a = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const Point2& q = p[i];
        const Point2& r = p[(i + 1) % p.size()];
        a += q.x * r.y - r.x * q.y;
    }
    return a / 2;
}

/// The first pair (i, j) of non-adjacent edges that meet, or nullopt. Edge i joins point i to
/// point i + 1 (and, closed, the last point back to 0).
std::optional<std::pair<std::size_t, std::size_t>> findCrossing(const std::vector<Point2>& p, bool closed) {
    const std::size_t n = p.size();
    const std::size_t edges = closed ? n : n - 1;
    for (std::size_t i = 0; i < edges; ++i)
        for (std::size_t j = i + 2; j < edges; ++j) {
            if (closed && i == 0 && j == n - 1) continue;  // adjacent through the closing edge
            if (segmentsIntersect(p[i], p[(i + 1) % n], p[j], p[(j + 1) % n])) return std::pair{i, j};
        }
    return std::nullopt;
}

/// Zero-length edges and crossings; a diagnostic location naming the index on failure.
Status checkPlanarPolyline(const std::vector<Point2>& p, bool closed, const char* what) {
    const std::size_t n = p.size();
    const std::size_t edges = closed ? n : n - 1;
    for (std::size_t i = 0; i < n; ++i)
        if (!std::isfinite(p[i].x) || !std::isfinite(p[i].y))
            return Status::failure("coordinates are not finite", std::string(what) + " point " + std::to_string(i));
    for (std::size_t i = 0; i < edges; ++i) {
        const Point2& a = p[i];
        const Point2& b = p[(i + 1) % n];
        if (a == b)
            return Status::failure("zero-length edge: point " + std::to_string((i + 1) % n) + " repeats point " + std::to_string(i),
                                   std::string(what) + " edge " + std::to_string(i));
    }
    if (const auto crossing = findCrossing(p, closed))
        return Status::failure("self-intersecting: edges " + std::to_string(crossing->first) + " and " +
                                   std::to_string(crossing->second) + " intersect",
                               std::string(what) + " edge " + std::to_string(crossing->second));
    return Ok{};
}

Vector3 rotateAbout(const Vector3& u, const Vector3& t, double angle) {
    // Rodrigues for u ⊥ t.
    return u * std::cos(angle) + cross(t, u) * std::sin(angle);
}

std::string pathLocation(const Curve& path, double t, std::size_t sample) {
    if (dynamic_cast<const PolylineCurve*>(&path) && std::abs(t - std::round(t)) < 1e-12)
        return "path vertex " + std::to_string(static_cast<long long>(std::round(t)));
    return "path sample " + std::to_string(sample) + " (t = " + std::to_string(t) + ")";
}

}  // namespace

CrossSection circleSection(double radius, int segments) {
    const int n = std::max(3, segments);
    CrossSection s;
    for (int i = 0; i < n; ++i) {
        const double a = 2 * kPi * i / n;
        s.points.push_back({radius * std::cos(a), radius * std::sin(a)});
    }
    s.closed = true;
    return s;
}

std::vector<std::array<std::uint32_t, 3>> triangulatePolygon(const std::vector<Point2>& polygon) {
    std::vector<std::array<std::uint32_t, 3>> out;
    const std::size_t n = polygon.size();
    if (n < 3) return out;
    std::vector<std::uint32_t> ring(n);
    for (std::size_t i = 0; i < n; ++i) ring[i] = static_cast<std::uint32_t>(i);
    const auto inside = [&](const Point2& a, const Point2& b, const Point2& c, const Point2& p) {
        return orient(a, b, p) >= 0 && orient(b, c, p) >= 0 && orient(c, a, p) >= 0;
    };
    std::size_t guard = 0;
    std::size_t i = 0;
    while (ring.size() > 3) {
        const std::size_t m = ring.size();
        const std::uint32_t ia = ring[(i + m - 1) % m], ib = ring[i % m], ic = ring[(i + 1) % m];
        const Point2 &a = polygon[ia], &b = polygon[ib], &c = polygon[ic];
        bool ear = orient(a, b, c) > 0;
        for (std::size_t k = 0; ear && k < m; ++k) {
            const std::uint32_t v = ring[k];
            if (v == ia || v == ib || v == ic) continue;
            const Point2& p = polygon[v];
            if (p == a || p == b || p == c) continue;
            if (inside(a, b, c, p)) ear = false;
        }
        if (ear) {
            out.push_back({ia, ib, ic});
            ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(i % m));
            guard = 0;
            if (i >= ring.size()) i = 0;
        } else {
            i = (i + 1) % m;
            if (++guard > m) return {};  // no ear in a full pass: not a simple polygon
        }
    }
    if (orient(polygon[ring[0]], polygon[ring[1]], polygon[ring[2]]) > 0) out.push_back({ring[0], ring[1], ring[2]});
    return out;
}

namespace {

/// The rotation about a × b taking unit a onto unit b (the minimal one), applied to @p u.
Vector3 minimalRotation(const Vector3& a, const Vector3& b, const Vector3& u) {
    const Vector3 axis = cross(a, b);
    const double s = length(axis), c = dot(a, b);
    if (s < 1e-15) return u;
    const Vector3 k = axis / s;
    return u * c + cross(k, u) * s + k * (dot(k, u) * (1 - c));
}

}  // namespace

std::vector<PathFrame> rotationMinimisingFrames(const std::vector<Point3>& points, const std::vector<Vector3>& tangents,
                                                Vector3 initialU, bool closed, const std::vector<bool>& corners) {
    const std::size_t n = points.size();
    std::vector<PathFrame> frames(n);
    if (n == 0) return frames;
    const auto project = [](const Vector3& u, const Vector3& t) { return normalized(u - t * dot(u, t)); };
    const auto isCorner = [&](std::size_t i) { return i < corners.size() && corners[i]; };
    const auto direction = [&](std::size_t from, std::size_t to) { return normalized(points[to] - points[from]); };
    // Double reflection (Wang et al. 2008, algorithm 1): reflect in the bisector plane of x0x1,
    // then in the plane that takes the reflected tangent onto t1. Along a straight segment with
    // t0 = t1 = the segment direction the two reflections cancel: the frame does not turn.
    const auto transport = [&](const Point3& x0, const Vector3& t0, const Vector3& r0, const Point3& x1, const Vector3& t1) {
        const Vector3 v1 = x1 - x0;
        const double c1 = dot(v1, v1);
        if (c1 <= 0) return r0;
        const Vector3 rL = r0 - v1 * (2 / c1 * dot(v1, r0));
        const Vector3 tL = t0 - v1 * (2 / c1 * dot(v1, t0));
        const Vector3 v2 = t1 - tL;
        const double c2 = dot(v2, v2);
        const Vector3 r1 = c2 > 1e-30 ? rL - v2 * (2 / c2 * dot(v2, rL)) : rL;
        return project(r1, t1);
    };
    Vector3 r = lengthSquared(initialU) > 0 ? project(initialU, tangents[0]) : anyPerpendicular(tangents[0]);
    if (lengthSquared(r) == 0) r = anyPerpendicular(tangents[0]);
    frames[0] = {points[0], tangents[0], r, cross(tangents[0], r)};
    // The moving state (point, tangent, u) between samples. At a polyline corner the section plane
    // is the bisector and the frames of the two segments differ by the minimal rotation about
    // their common normal, so each straight piece is an exact (mitred) prism.
    Point3 x = points[0];
    Vector3 t = tangents[0];
    if (isCorner(0) && closed) {
        const Vector3 out = direction(0, 1);
        r = project(minimalRotation(t, out, r), out);
        t = out;
    }
    const auto arrive = [&](std::size_t i, Vector3& u) {
        if (isCorner(i)) {
            const std::size_t prev = (i + n - 1) % n;
            const Vector3 in = direction(prev, i);
            u = transport(x, t, u, points[i], in);
            return project(minimalRotation(in, tangents[i], u), tangents[i]);
        }
        u = transport(x, t, u, points[i], tangents[i]);
        return u;
    };
    for (std::size_t i = 1; i < n; ++i) {
        const Vector3 u = arrive(i, r);
        frames[i] = {points[i], tangents[i], u, cross(tangents[i], u)};
        if (isCorner(i)) {
            const std::size_t next = (i + 1) % n;
            const Vector3 in = direction(i - 1, i), out = direction(i, next);
            r = project(minimalRotation(in, out, r), out);
            t = out;
        } else {
            r = u;
            t = tangents[i];
        }
        x = points[i];
    }
    if (closed && n > 2) {
        // Carry the frame once more round to the start, and spread the remaining angle (the
        // holonomy of the loop) over the arc length so the last band joins the first.
        const Vector3 back = arrive(0, r);
        const Vector3& t0 = tangents[0];
        const double delta = std::atan2(dot(cross(back, frames[0].u), t0), dot(back, frames[0].u));
        std::vector<double> arc(n + 1, 0.0);
        for (std::size_t i = 1; i <= n; ++i) arc[i] = arc[i - 1] + distance(points[i - 1], points[i % n]);
        for (std::size_t i = 1; i < n; ++i) {
            const double angle = delta * arc[i] / arc[n];
            frames[i].u = rotateAbout(frames[i].u, frames[i].tangent, angle);
            frames[i].v = cross(frames[i].tangent, frames[i].u);
        }
    }
    return frames;
}

Result<TriangleMesh> sweep(const CrossSection& inputSection, const Curve& path, const SweepOptions& options) {
    std::vector<Diagnostic> warnings;
    // --- The cross-section.
    std::vector<Point2> section = inputSection.points;
    const bool sectionClosed = inputSection.closed;
    if (section.size() < (sectionClosed ? 3u : 2u))
        return Result<TriangleMesh>::failure("a cross-section needs at least " + std::string(sectionClosed ? "3" : "2") +
                                                 " points, got " + std::to_string(section.size()),
                                             "section");
    if (auto ok = checkPlanarPolyline(section, sectionClosed, "section"); !ok) return Result<TriangleMesh>::failureFrom(ok);
    if (sectionClosed) {
        const double area = signedArea(section);
        if (area == 0) return Result<TriangleMesh>::failure("the cross-section encloses no area", "section");
        if (area < 0) {
            std::reverse(section.begin(), section.end());
            warnings.push_back({Severity::Warning, "clockwise cross-section reversed to counter-clockwise", "section"});
        }
    }
    double sectionRadius = 0;
    for (const auto& p : section) sectionRadius = std::max(sectionRadius, std::hypot(p.x, p.y));

    // --- The path, sampled.
    const bool closedPath = path.closed();
    const std::vector<double> params = path.sampleParameters(std::max(0, options.pathSamples));
    const std::size_t n = params.size();
    if (n < (closedPath ? 3u : 2u))
        return Result<TriangleMesh>::failure("the path has too few points to sweep along", "path");
    std::vector<Point3> points(n);
    for (std::size_t i = 0; i < n; ++i) points[i] = path.evaluate(params[i]);
    const std::size_t segments = closedPath ? n : n - 1;
    std::vector<Vector3> dirs(segments);
    std::vector<double> lengths(segments);
    double total = 0;
    for (std::size_t i = 0; i < segments; ++i) {
        const Vector3 d = points[(i + 1) % n] - points[i];
        lengths[i] = length(d);
        if (!(lengths[i] > 0) || !std::isfinite(lengths[i])) {
            const std::size_t j = (i + 1) % n;
            return Result<TriangleMesh>::failure("zero-length path segment: the path does not move between " +
                                                     pathLocation(path, params[i], i) + " and the next point",
                                                 pathLocation(path, params[j], j));
        }
        dirs[i] = d / lengths[i];
        total += lengths[i];
    }
    const double cuspCos = std::cos(radiansFromDegrees(179.0));
    std::vector<Vector3> tangents(n);
    std::vector<bool> corner(n, false);
    for (std::size_t i = 0; i < n; ++i) {
        const bool hasPrev = closedPath || i > 0;
        const bool hasNext = closedPath || i + 1 < n;
        const Vector3 dPrev = hasPrev ? dirs[(i + segments - 1) % segments] : Vector3{};
        const Vector3 dNext = hasNext ? dirs[i % segments] : Vector3{};
        if (hasPrev && hasNext && dot(dPrev, dNext) <= cuspCos)
            return Result<TriangleMesh>::failure("the path turns back on itself (a cusp: a turn of " +
                                                     std::to_string(degreesFromRadians(std::acos(std::clamp(dot(dPrev, dNext), -1.0, 1.0)))) +
                                                     " degrees)",
                                                 pathLocation(path, params[i], i));
        Vector3 t;
        if (path.smoothAt(params[i])) t = normalized(path.tangent(params[i]));
        if (lengthSquared(t) == 0 || !path.smoothAt(params[i])) {
            t = normalized((hasPrev ? dPrev : Vector3{}) + (hasNext ? dNext : Vector3{}));
            corner[i] = hasPrev && hasNext && !path.smoothAt(params[i]);
        }
        tangents[i] = t;
    }

    // --- Twist and scale against the arc-length fraction.
    std::vector<double> s(n, 0.0);
    for (std::size_t i = 1; i < n; ++i) s[i] = s[i - 1] + lengths[i - 1] / total;
    std::vector<double> twist(n), scale(n);
    for (std::size_t i = 0; i < n; ++i) {
        twist[i] = options.twistAt ? options.twistAt(s[i]) : options.twistRadians * s[i];
        scale[i] = options.scaleAt ? options.scaleAt(s[i]) : options.startScale + (options.endScale - options.startScale) * s[i];
        if (!(scale[i] > 0) || !std::isfinite(scale[i]))
            return Result<TriangleMesh>::failure("the section scale must be positive, got " + std::to_string(scale[i]),
                                                 pathLocation(path, params[i], i));
    }

    // --- Frames.
    std::vector<PathFrame> frames = rotationMinimisingFrames(points, tangents, options.initialU, closedPath, corner);
    if (options.frames == SweepFrames::Fixed)
        for (std::size_t i = 1; i < n; ++i) frames[i] = {points[i], frames[0].tangent, frames[0].u, frames[0].v};

    // --- Consecutive section copies must not cross: the extent of copy i along segment i is
    // ρ·sin θ (ρ·tan θ with the mitre), θ the tilt of its plane against the segment.
    const auto extentAlong = [&](std::size_t i, const Vector3& d) {
        const double c = std::clamp(std::abs(dot(frames[i].tangent, d)), 0.0, 1.0);
        const double sn = std::sqrt(1 - c * c);
        const double rho = sectionRadius * scale[i] * (options.mitreCorners && corner[i] && c > 0 ? 1 / c : 1.0);
        return rho * sn;
    };
    for (std::size_t i = 0; i < segments; ++i) {
        const std::size_t j = (i + 1) % n;
        if (extentAlong(i, dirs[i]) + extentAlong(j, dirs[i]) >= lengths[i]) {
            const std::size_t at = corner[i] || !corner[j] ? i : j;
            return Result<TriangleMesh>::failure(
                "the path bends too tightly for the section (radius " + std::to_string(sectionRadius) +
                    " mm): consecutive copies of the section would cross",
                pathLocation(path, params[at], at));
        }
    }

    // --- Vertices: the section placed in every frame.
    MeshBuilder b;
    const std::size_t m = section.size();
    for (std::size_t i = 0; i < n; ++i) {
        const PathFrame& f = frames[i];
        const double c = std::cos(twist[i]), sn = std::sin(twist[i]);
        Vector3 bend;
        double stretch = 1;
        if (options.mitreCorners && corner[i]) {
            const Vector3 dPrev = dirs[(i + segments - 1) % segments];
            const Vector3 dNext = dirs[i % segments];
            bend = normalized(dNext - dPrev);
            const double cosHalf = std::abs(dot(f.tangent, dNext));
            if (cosHalf > 0) stretch = 1 / cosHalf;
        }
        for (const Point2& p : section) {
            const double u = c * p.x - sn * p.y, v = sn * p.x + c * p.y;
            Vector3 x = (f.u * u + f.v * v) * scale[i];
            if (stretch != 1) x += bend * (dot(x, bend) * (stretch - 1));
            b.vertex(f.origin + x);
        }
    }
    std::vector<Row> rows;
    for (std::size_t i = 0; i < n; ++i) rows.push_back({static_cast<std::uint32_t>(i * m), false});
    if (closedPath) rows.push_back(rows.front());
    detail::stitchRows(b, rows, static_cast<int>(sectionClosed ? m : m - 1), sectionClosed);

    // --- Caps: the section polygon, reversed at the start (it faces back along the path).
    if (sectionClosed && !closedPath && options.capped) {
        const auto tris = triangulatePolygon(section);
        if (tris.size() != m - 2)
            return Result<TriangleMesh>::failure("the cross-section could not be triangulated for the caps", "section");
        const auto last = static_cast<std::uint32_t>((n - 1) * m);
        for (const auto& t : tris) {
            b.triangle(t[0], t[2], t[1]);
            b.triangle(last + t[0], last + t[1], last + t[2]);
        }
    }
    TriangleMesh mesh = b.take();
    computeVertexNormals(mesh);
    return Result<TriangleMesh>(std::move(mesh), std::move(warnings));
}

Result<TriangleMesh> extrude(const CrossSection& section, const ExtrusionSpec& spec) {
    if (!(spec.height > 0) || !std::isfinite(spec.height))
        return Result<TriangleMesh>::failure("the extrusion height must be positive, got " + std::to_string(spec.height),
                                             "height");
    const PolylineCurve path({{0, 0, 0}, {0, 0, spec.height}});
    SweepOptions options;
    options.pathSamples = std::max(1, spec.segments) + 1;
    options.twistRadians = spec.twistRadians;
    options.endScale = spec.endScale;
    options.initialU = {1, 0, 0};
    options.capped = spec.capped;
    return sweep(section, path, options);
}

Result<TriangleMesh> revolve(const RevolutionSpec& spec) {
    std::vector<Diagnostic> warnings;
    std::vector<Point2> profile = spec.profile;
    const bool closed = spec.closedProfile;
    const std::size_t n = profile.size();
    if (n < (closed ? 3u : 2u))
        return Result<TriangleMesh>::failure("a profile needs at least " + std::string(closed ? "3" : "2") + " points, got " +
                                                 std::to_string(n),
                                             "profile");
    if (!(spec.angleRadians > 0) || spec.angleRadians > 2 * kPi + 1e-9)
        return Result<TriangleMesh>::failure("the revolution angle must be in (0, 2π], got " + std::to_string(spec.angleRadians),
                                             "angle");
    for (std::size_t i = 0; i < n; ++i) {
        if (profile[i].x < 0)
            return Result<TriangleMesh>::failure("the profile crosses the axis (r = " + std::to_string(profile[i].x) + " < 0)",
                                                 "profile point " + std::to_string(i));
        const bool end = !closed && (i == 0 || i + 1 == n);
        if (profile[i].x == 0 && !end)
            return Result<TriangleMesh>::failure(
                std::string("the profile touches the axis (only the ends of an open profile may lie on it)"),
                "profile point " + std::to_string(i));
    }
    if (!closed && n == 2 && profile[0].x == 0 && profile[1].x == 0)
        return Result<TriangleMesh>::failure("the profile lies on the axis", "profile");
    if (auto ok = checkPlanarPolyline(profile, closed, "profile"); !ok) return Result<TriangleMesh>::failureFrom(ok);
    if (closed || (profile.front().x == 0 && profile.back().x == 0)) {
        const double area = signedArea(profile);  // closed along the axis for open profiles
        if (area == 0) return Result<TriangleMesh>::failure("the profile encloses no area", "profile");
        if (area < 0) {
            std::reverse(profile.begin(), profile.end());
            warnings.push_back({Severity::Warning, "clockwise profile reversed to counter-clockwise in (r, z)", "profile"});
        }
    }
    const bool full = spec.angleRadians >= 2 * kPi - 1e-12;
    const int segments = std::max(3, spec.segments);
    const int ringSize = full ? segments : segments + 1;
    MeshBuilder b;
    std::vector<Row> rows;
    for (const Point2& p : profile) {
        if (p.x == 0) {
            rows.push_back({b.vertex({0, 0, p.y}), true});
            continue;
        }
        rows.push_back({static_cast<std::uint32_t>(b.mesh().positions.size()), false});
        for (int k = 0; k < ringSize; ++k) {
            double c = 1, sn = 0;
            if (!(full && k == 0) && !(k == segments && full)) {
                const double a = spec.angleRadians * k / segments;
                c = std::cos(a);
                sn = std::sin(a);
            }
            b.vertex({p.x * c, p.x * sn, p.y});
        }
    }
    if (closed) rows.push_back(rows.front());
    // Rows run along the profile, rings along θ: ∂θ × ∂s faces right of the profile's travel.
    detail::stitchRows(b, rows, segments, full);
    if (full && spec.capped && !closed) {
        const auto s = static_cast<std::uint32_t>(segments);
        if (!rows.front().pole) {
            const std::uint32_t c = b.vertex({0, 0, profile.front().y});
            for (std::uint32_t j = 0; j < s; ++j) b.triangle(c, rows.front().first + (j + 1) % s, rows.front().first + j);
        }
        if (!rows.back().pole) {
            const std::uint32_t c = b.vertex({0, 0, profile.back().y});
            for (std::uint32_t j = 0; j < s; ++j) b.triangle(c, rows.back().first + j, rows.back().first + (j + 1) % s);
        }
    }
    TriangleMesh mesh = b.take();
    computeVertexNormals(mesh);
    return Result<TriangleMesh>(std::move(mesh), std::move(warnings));
}

}  // namespace isolab::geom
