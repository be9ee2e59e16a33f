// Form factors (course notes 9.2; Cohen and Wallace 1993, ch. 4): the analytic point-to-polygon
// contour integral, the ray-cast point-to-triangle estimate and the area-to-area integrals over
// the receiver. The hemicube is in Hemicube.cpp.
#include "FormFactors.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace isolab::radiosity {

namespace {

/// Newell's normal of a polygon: twice its vector area, towards the side it is counter-clockwise from.
Vector3 newellNormal(std::span<const Point3> polygon) {
    Vector3 sum;
    for (std::size_t k = 0; k < polygon.size(); ++k) {
        const Point3& a = polygon[k];
        const Point3& b = polygon[(k + 1) % polygon.size()];
        sum += Vector3{(a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y)};
    }
    return sum;
}

Point3 vertexMean(std::span<const Point3> polygon) {
    Vector3 sum;
    for (const Point3& v : polygon) sum += v - polygon[0];
    return polygon[0] + sum / static_cast<double>(polygon.size());
}

/// One point of a receiver's quadrature: a position on the patch and the area it stands for.
struct WeightedSample {
    Point3 point;
    double weight = 0;
};

/// An axis-aligned rectangle of a polygon's plane coordinates.
struct Rectangle {
    double u0, u1, v0, v1;
    double area() const { return (u1 - u0) * (v1 - v0); }
};

/// @p polygon (plane coordinates held as z = 0 points) clipped to @p cell by Sutherland-Hodgman
/// against its four sides, into @p out.
void clipToRectangle(std::span<const Point3> polygon, const Rectangle& cell, std::vector<Point3>& out,
                     std::vector<Point3>& scratch) {
    out.assign(polygon.begin(), polygon.end());
    const auto clip = [&](auto&& distance) {
        scratch.clear();
        detail::clipToHalfSpace(out, scratch, distance);
        out.swap(scratch);
    };
    clip([&](const Point3& q) { return q.x - cell.u0; });
    clip([&](const Point3& q) { return cell.u1 - q.x; });
    clip([&](const Point3& q) { return q.y - cell.v0; });
    clip([&](const Point3& q) { return cell.v1 - q.y; });
}

/// Area and centroid (plane coordinates) of a counter-clockwise polygon: the shoelace formula,
/// about the corner (u, v) to keep the products small.
WeightedSample areaAndCentroid(std::span<const Point3> polygon, double u, double v) {
    double twiceArea = 0, cu = 0, cv = 0;
    for (std::size_t k = 0; k < polygon.size(); ++k) {
        const Point3& a = polygon[k];
        const Point3& b = polygon[(k + 1) % polygon.size()];
        const double ax = a.x - u, ay = a.y - v, bx = b.x - u, by = b.y - v;
        const double w = ax * by - bx * ay;
        twiceArea += w;
        cu += (ax + bx) * w;
        cv += (ay + by) * w;
    }
    if (!(twiceArea > 0)) return {};
    return {{u + cu / (3 * twiceArea), v + cv / (3 * twiceArea), 0}, 0.5 * twiceArea};
}

/// The receiver quadrature of AreaFormFactorOptions::receiverSamples, four points per cell of
/// area 4 A / count on a grid in the polygon's plane (first axis along its longest edge): a cell
/// inside the polygon gets the 2 x 2 Gauss-Legendre points (exact for bicubics); a cell the
/// boundary cuts is split into 2 x 2 quarters, each clipped to the polygon and standing at its
/// part's centroid with that part's area (exact for linear functions, on cells a quarter the size,
/// where the midpoint rule's error is largest).
std::vector<WeightedSample> receiverSamples(std::span<const Point3> polygon, const Vector3& unitNormal, double area, int count) {
    const auto edge = [&](std::size_t k) { return polygon[(k + 1) % polygon.size()] - polygon[k]; };
    std::size_t longest = 0;
    for (std::size_t k = 1; k < polygon.size(); ++k)
        if (lengthSquared(edge(k)) > lengthSquared(edge(longest))) longest = k;
    const Vector3 axisU = normalized(edge(longest));
    const Vector3 axisV = cross(unitNormal, axisU);
    const Point3 origin = polygon[0];
    const auto at = [&](double u, double v) { return origin + axisU * u + axisV * v; };

    std::vector<Point3> plane;
    plane.reserve(polygon.size());
    Rectangle box{0, 0, 0, 0};
    for (const Point3& corner : polygon) {
        const Vector3 d = corner - origin;
        plane.push_back({dot(d, axisU), dot(d, axisV), 0});
        box = {std::min(box.u0, plane.back().x), std::max(box.u1, plane.back().x), std::min(box.v0, plane.back().y),
               std::max(box.v1, plane.back().y)};
    }
    const double side = std::sqrt(4 * area / std::max(count, 1));
    // The small allowance keeps a side that is a whole number of cells from gaining a sliver column.
    const int columns = std::max(1, static_cast<int>(std::ceil((box.u1 - box.u0) / side - 1e-9)));
    const int rows = std::max(1, static_cast<int>(std::ceil((box.v1 - box.v0) / side - 1e-9)));
    const double du = (box.u1 - box.u0) / columns, dv = (box.v1 - box.v0) / rows;
    constexpr double kGauss[2] = {0.5 - 0.5 / std::numbers::sqrt3, 0.5 + 0.5 / std::numbers::sqrt3};

    std::vector<WeightedSample> samples;
    std::vector<Point3> clipped, part, scratch;
    for (int row = 0; row < rows; ++row)
        for (int column = 0; column < columns; ++column) {
            const Rectangle cell{box.u0 + column * du, column + 1 == columns ? box.u1 : box.u0 + (column + 1) * du,
                                 box.v0 + row * dv, row + 1 == rows ? box.v1 : box.v0 + (row + 1) * dv};
            clipToRectangle(plane, cell, clipped, scratch);
            const double inside = areaAndCentroid(clipped, cell.u0, cell.v0).weight;
            if (!(inside > 0)) continue;
            for (int a = 0; a < 2; ++a)
                for (int b = 0; b < 2; ++b) {
                    if (std::abs(inside - cell.area()) <= 1e-9 * cell.area()) {
                        samples.push_back({at(cell.u0 + kGauss[a] * (cell.u1 - cell.u0), cell.v0 + kGauss[b] * (cell.v1 - cell.v0)),
                                           0.25 * cell.area()});
                        continue;
                    }
                    const double uMid = 0.5 * (cell.u0 + cell.u1), vMid = 0.5 * (cell.v0 + cell.v1);
                    const Rectangle quarter{a ? uMid : cell.u0, a ? cell.u1 : uMid, b ? vMid : cell.v0, b ? cell.v1 : vMid};
                    clipToRectangle(clipped, quarter, part, scratch);
                    const WeightedSample piece = areaAndCentroid(part, quarter.u0, quarter.v0);
                    if (piece.weight > 0) samples.push_back({at(piece.point.x, piece.point.y), piece.weight});
                }
        }
    return samples;
}

std::vector<Triangle> fan(std::span<const Point3> polygon) {
    std::vector<Triangle> triangles;
    for (std::size_t k = 1; k + 1 < polygon.size(); ++k) triangles.push_back({polygon[0], polygon[k], polygon[k + 1]});
    return triangles;
}

}  // namespace

double pointToPolygon(const Point3& p, const Vector3& n, std::span<const Point3> polygon) {
    if (polygon.size() < 3) return 0;
    // Only the front emits: p strictly on the side the polygon is counter-clockwise from.
    if (!(dot(newellNormal(polygon), p - vertexMean(polygon)) > 0)) return 0;

    // The receiver sees only its upper hemisphere: keep n . (x - p) >= 0 (Nishita and Nakamae 1985).
    std::vector<Point3> visible;
    visible.reserve(polygon.size() + polygon.size() / 2 + 2);
    detail::clipToHalfSpace(polygon, visible, [&](const Point3& x) { return dot(n, x - p); });
    if (visible.size() < 3) return 0;

    // Lambert's contour integral: each edge adds its angle at p times the cosine between n and the
    // normal of the plane through p and the edge (Baum, Rushmeier and Winget 1989, eq. 1). Edges
    // the clip laid along the tangent plane add their whole angle, as the horizon should.
    double sum = 0;
    for (std::size_t k = 0; k < visible.size(); ++k) {
        const Vector3 r0 = visible[k] - p, r1 = visible[(k + 1) % visible.size()] - p;
        const Vector3 c = cross(r1, r0);
        const double sine = length(c);
        if (!(sine > 0)) continue;  // p on the edge's line: no angle
        sum += std::atan2(sine, dot(r0, r1)) * dot(n, c) / sine;
    }
    return std::max(0.0, sum / (2 * std::numbers::pi));
}

double pointToTriangleRayCast(const Point3& p, const Vector3& n, const Triangle& source, int samples,
                              const Visibility* visibility, std::uint64_t seed) {
    ISOLAB_CHECK(samples >= 1);
    const Vector3 sourceNormal = source.normal();
    const double area = source.area();
    if (!(area > 0) || !(dot(sourceNormal, p - source.a) > 0)) return 0;

    // Wallace, Elmquist and Haines 1989: each sample stands for a disc of area A/k facing the
    // receiver, dF = (A/k) cos_i cos_j / (pi r^2 + A/k), finite even as r -> 0.
    const double discArea = area / samples;
    const Vector3 edgeB = source.b - source.a, edgeC = source.c - source.a;
    const int rows = std::max(1, static_cast<int>(std::floor(std::sqrt(static_cast<double>(samples)))));
    const int perRow = samples / rows, longerRows = samples % rows;
    std::uint64_t rng = detail::deriveSeed(seed, 0);
    double sum = 0;
    int before = 0;  // cells in the rows below: row r spans s in [before, before + cells) / k
    for (int row = 0; row < rows; ++row) {
        const int cells = perRow + (row < longerRows ? 1 : 0);
        for (int cell = 0; cell < cells; ++cell) {
            const double s = (before + detail::uniform01(rng) * cells) / samples;
            const double t = (cell + detail::uniform01(rng)) / cells;
            const double rootS = std::sqrt(s);
            const Point3 x = source.a + edgeB * (rootS * (1 - t)) + edgeC * (rootS * t);
            const Vector3 d = x - p;
            const double r2 = lengthSquared(d);
            const double receiverCos = dot(n, d), sourceCos = -dot(sourceNormal, d);  // each times r
            if (!(receiverCos > 0) || !(sourceCos > 0)) continue;
            if (visibility && !visibility->visible(p, x)) continue;
            sum += discArea * (receiverCos * sourceCos / r2) / (std::numbers::pi * r2 + discArea);
        }
        before += cells;
    }
    return sum;
}

const char* formFactorMethodName(FormFactorMethod method) {
    switch (method) {
        case FormFactorMethod::Analytic: return "analytic";
        case FormFactorMethod::RayCast: return "ray-cast";
        case FormFactorMethod::Hemicube: return "hemicube";
    }
    return "unknown";
}

double areaToArea(std::span<const Point3> from, std::span<const Point3> to, const AreaFormFactorOptions& options) {
    if (from.size() < 3 || to.size() < 3) return 0;
    const Vector3 newell = newellNormal(from);
    const double area = 0.5 * length(newell);
    if (!(area > 0)) return 0;
    const Vector3 n = newell / (2 * area);
    const std::vector<WeightedSample> receivers = receiverSamples(from, n, area, options.receiverSamples);

    const std::vector<Triangle> sources = fan(to);
    double sourceArea = 0;
    for (const Triangle& t : sources) sourceArea += t.area();
    if (!(sourceArea > 0)) return 0;
    double integral = 0, weights = 0;
    switch (options.method) {
        case FormFactorMethod::Analytic:
            for (const WeightedSample& r : receivers) integral += r.weight * pointToPolygon(r.point, n, to);
            break;
        case FormFactorMethod::RayCast: {
            std::vector<int> counts;
            for (const Triangle& t : sources)
                counts.push_back(std::max(1, static_cast<int>(std::lround(options.sourceSamples * t.area() / sourceArea))));
            for (std::size_t i = 0; i < receivers.size(); ++i) {
                double f = 0;
                for (std::size_t j = 0; j < sources.size(); ++j)
                    f += pointToTriangleRayCast(receivers[i].point, n, sources[j], counts[j], options.visibility,
                                                detail::deriveSeed(detail::deriveSeed(options.seed, i), j));
                integral += receivers[i].weight * f;
            }
            break;
        }
        case FormFactorMethod::Hemicube: {
            const Hemicube hemicube(options.hemicubeResolution);
            std::vector<double> perTriangle;
            for (std::size_t i = 0; i < receivers.size(); ++i) {
                hemicube.formFactors(receivers[i].point, n, sources, perTriangle, -1, detail::deriveSeed(options.seed, i));
                double f = 0;
                for (double value : perTriangle) f += value;
                integral += receivers[i].weight * f;
            }
            break;
        }
    }
    for (const WeightedSample& r : receivers) weights += r.weight;
    return weights > 0 ? integral / weights : 0;
}

}  // namespace isolab::radiosity
