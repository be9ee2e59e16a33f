// The hemicube (Cohen and Greenberg 1985; course notes 9.2): the triangles around a receiver point
// projected onto the five faces of a unit half-cube, z-buffered per cell, and each cell's delta
// form factor given to the nearest triangle.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "FormFactors.h"

namespace isolab::radiosity {

namespace {

// Screen positions are snapped to 1/256 cell so the edge functions are exact integers.
constexpr int kSubpixelBits = 8;
constexpr std::int64_t kSubpixel = std::int64_t{1} << kSubpixelBits;
constexpr std::int64_t kHalfCell = kSubpixel / 2;

/// floor(a / b) and ceil(a / b) for b > 0.
constexpr std::int64_t floorDiv(std::int64_t a, std::int64_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }
constexpr std::int64_t ceilDiv(std::int64_t a, std::int64_t b) { return -floorDiv(-a, b); }

/// A convex polygon of at most 3 + 5 corners (a triangle clipped by a face's five planes).
struct SmallPolygon {
    std::array<Point3, 16> corners;
    std::size_t size = 0;
    void push_back(const Point3& p) { corners[size++] = p; }
    std::span<const Point3> view() const { return {corners.data(), size}; }
};

/// The five faces, as cameras in the hemicube's frame (U, V along the top face, W the normal):
/// X across the face, Y up it, Z the depth. A side's Y is the height W, so its rows start at the
/// receiver's tangent plane; mirror images among the sides do not matter, as the raster fixes
/// each polygon's winding.
enum FaceIndex { kTop, kPlusU, kMinusU, kPlusV, kMinusV };
constexpr Point3 onFace(int face, const Point3& q) {
    switch (face) {
        case kTop: return q;
        case kPlusU: return {q.y, q.z, q.x};
        case kMinusU: return {q.y, q.z, -q.x};
        case kPlusV: return {q.x, q.z, q.y};
        default: return {q.x, q.z, -q.y};
    }
}

/// The planes bounding a face's pyramid, kept where the distance is >= 0: the four through the eye
/// (|X| <= Z and, on the top face, |Y| <= Z; on a side 0 <= Y <= Z) and a near plane just in front
/// of the eye, so that a triangle crossing behind the point keeps only its part in front and
/// nothing divides by 0.
constexpr int kPlanes = 5;
constexpr double planeDistance(int plane, bool top, const Point3& q, double nearDepth) {
    switch (plane) {
        case 0: return q.z - q.x;
        case 1: return q.z + q.x;
        case 2: return q.z - q.y;
        case 3: return top ? q.z + q.y : q.y;
        default: return q.z - nearDepth;
    }
}
/// Bit plane: the face point @p f lies outside that plane (the calls have constant arguments, so
/// the switch folds away).
template <int Face>
std::uint32_t faceOutcode(const Point3& q, double nearDepth) {
    const Point3 f = onFace(Face, q);
    std::uint32_t code = 0;
    for (int plane = 0; plane < kPlanes; ++plane)
        code |= static_cast<std::uint32_t>(planeDistance(plane, Face == kTop, f, nearDepth) < 0) << plane;
    return code << (kPlanes * Face);
}
/// Bit kPlanes * face + plane: the local point @p q lies outside that plane of that face.
inline std::uint32_t outcode(const Point3& q, double nearDepth) {
    return faceOutcode<kTop>(q, nearDepth) | faceOutcode<kPlusU>(q, nearDepth) | faceOutcode<kMinusU>(q, nearDepth) |
           faceOutcode<kPlusV>(q, nearDepth) | faceOutcode<kMinusV>(q, nearDepth);
}

struct Buffers {
    std::vector<float> inverseDepth;  ///< 0: empty
    std::vector<std::int32_t> owner;  ///< the nearest triangle, -1: none (empty or a back face)
};

/// One face's raster: its cells, the lowest Y / Z they show, and where they start in the buffers.
struct Raster {
    int columns = 0, rows = 0;
    double yLow = 0;  ///< -1 for the top face, 0 (the tangent plane) for a side
    float* inverseDepth = nullptr;
    std::int32_t* owner = nullptr;
};

/// Rasterises the triangle (a, b, c) of positive winding (fixed-point screen coordinates), writing
/// @p id where its 1/depth, the plane c0 + cx i + cy j at cell (i, j), beats the buffer. Each row
/// visits only its span, solved from the three edge functions, so slivers cost their length.
void rasterTriangle(const Raster& raster, const std::array<std::int64_t, 2>* v, double c0, double cx, double cy,
                    std::int32_t id) {
    std::int64_t minX = v[0][0], maxX = v[0][0], minY = v[0][1], maxY = v[0][1];
    for (int k = 1; k < 3; ++k) {
        minX = std::min(minX, v[k][0]), maxX = std::max(maxX, v[k][0]);
        minY = std::min(minY, v[k][1]), maxY = std::max(maxY, v[k][1]);
    }
    // Cells whose centres (i + 1/2) lie in the box.
    const std::int64_t i0 = std::max<std::int64_t>(0, ceilDiv(minX - kHalfCell, kSubpixel));
    const std::int64_t i1 = std::min<std::int64_t>(raster.columns - 1, floorDiv(maxX - kHalfCell, kSubpixel));
    const std::int64_t j0 = std::max<std::int64_t>(0, ceilDiv(minY - kHalfCell, kSubpixel));
    const std::int64_t j1 = std::min<std::int64_t>(raster.rows - 1, floorDiv(maxY - kHalfCell, kSubpixel));
    if (i0 > i1 || j0 > j1) return;

    // E(x, y) = (b.x - a.x)(y - a.y) - (b.y - a.y)(x - a.x) is positive inside. A centre on an edge
    // belongs to the triangle only for a top or left edge (dy < 0, or dy = 0 and dx < 0), so the
    // two triangles sharing that edge never both take it, nor both leave it.
    std::array<std::int64_t, 3> stepX{}, stepY{}, originValue{};
    for (int e = 0; e < 3; ++e) {
        const auto& a = v[e];
        const auto& b = v[(e + 1) % 3];
        const std::int64_t dx = b[0] - a[0], dy = b[1] - a[1];
        const bool topLeft = dy < 0 || (dy == 0 && dx < 0);
        const std::int64_t x = i0 * kSubpixel + kHalfCell, y = j0 * kSubpixel + kHalfCell;
        originValue[e] = dx * (y - a[1]) - dy * (x - a[0]) - (topLeft ? 0 : 1);
        stepX[e] = -dy * kSubpixel;
        stepY[e] = dx * kSubpixel;
    }
    // A narrow box tests each cell (three adds); a wide one solves each row's span (three
    // divisions), so a long sliver costs its length, not its box.
    const bool narrow = i1 - i0 < 16;
    std::array<std::int64_t, 3> rowStart = originValue;  // the edge functions at (i0, j)
    for (std::int64_t j = j0; j <= j1; ++j, rowStart[0] += stepY[0], rowStart[1] += stepY[1], rowStart[2] += stepY[2]) {
        float* depth = raster.inverseDepth + j * raster.columns;
        std::int32_t* owner = raster.owner + j * raster.columns;
        const double rowValue = c0 + cy * static_cast<double>(j);
        const auto test = [&](std::int64_t i) {
            const auto z = static_cast<float>(rowValue + cx * static_cast<double>(i));
            if (z > depth[i]) {
                depth[i] = z;
                owner[i] = id;
            }
        };
        if (narrow) {
            std::int64_t e0 = rowStart[0], e1 = rowStart[1], e2 = rowStart[2];
            for (std::int64_t i = i0; i <= i1; ++i, e0 += stepX[0], e1 += stepX[1], e2 += stepX[2])
                if ((e0 | e1 | e2) >= 0) test(i);
            continue;
        }
        std::int64_t first = 0, last = i1 - i0;
        for (int e = 0; e < 3 && first <= last; ++e) {
            if (stepX[e] > 0) first = std::max(first, ceilDiv(-rowStart[e], stepX[e]));
            else if (stepX[e] < 0) last = std::min(last, floorDiv(rowStart[e], -stepX[e]));
            else if (rowStart[e] < 0) last = -1;
        }
        for (std::int64_t i = i0 + first; i <= i0 + last; ++i) test(i);
    }
}

/// Clips the triangle @p corners (face coordinates) to the planes of @p crossed (bits of the
/// face's planes some corner lies outside) and draws what is left (@p clipped, @p scratch: the
/// caller's, so they are not filled afresh for every face).
void drawOnFace(const Raster& raster, const std::array<Point3, 3>& corners, std::uint32_t crossed, double nearDepth,
                std::int32_t id, SmallPolygon& clipped, SmallPolygon& scratch) {
    const bool top = raster.yLow < 0;
    SmallPolygon* polygon = &clipped;
    SmallPolygon* next = &scratch;
    polygon->size = 0;
    for (const Point3& q : corners) polygon->push_back(q);
    for (int plane = 0; plane < kPlanes; ++plane) {
        if (!(crossed >> plane & 1)) continue;
        next->size = 0;
        detail::clipToHalfSpace(polygon->view(), *next, [&](const Point3& q) { return planeDistance(plane, top, q, nearDepth); });
        std::swap(polygon, next);
        if (polygon->size < 3) return;
    }

    // 1/Z is affine on the screen: with the triangle's plane N . q = D in face coordinates, the
    // point seen through (x, y) has 1/Z = (N_x x + N_y y + N_z) / D (x = 2 (i + 1/2) / R - 1 at
    // cell i, y likewise from yLow). From the whole triangle, so clipping does not perturb it.
    const Vector3 normal = cross(corners[1] - corners[0], corners[2] - corners[0]);
    const double plane = dot(normal, corners[0].fromOrigin());
    const double cell = 2.0 / raster.columns;
    const double cx = normal.x * cell / plane, cy = normal.y * cell / plane;
    const double c0 = (normal.x * (0.5 * cell - 1) + normal.y * (0.5 * cell + raster.yLow) + normal.z) / plane;

    std::array<std::array<std::int64_t, 2>, 16> screen;  // no initialiser: filled below, up to size
    const double scale = 0.5 * raster.columns * static_cast<double>(kSubpixel);
    const std::size_t count = polygon->size;
    for (std::size_t k = 0; k < count; ++k) {
        const Point3& q = polygon->corners[k];
        // The clip leaves |X| <= Z up to rounding: clamp the ratios to the face; both scaled
        // coordinates are then >= 0, so adding 1/2 and truncating rounds to nearest.
        const double x = std::clamp(q.x / q.z, -1.0, 1.0), y = std::clamp(q.y / q.z, raster.yLow, 1.0);
        screen[k] = {static_cast<std::int64_t>((x + 1) * scale + 0.5), static_cast<std::int64_t>((y - raster.yLow) * scale + 0.5)};
    }
    const auto twiceArea = [&](std::size_t a, std::size_t b, std::size_t c) {
        return (screen[b][0] - screen[a][0]) * (screen[c][1] - screen[a][1]) -
               (screen[b][1] - screen[a][1]) * (screen[c][0] - screen[a][0]);
    };
    std::int64_t winding = 0;
    for (std::size_t k = 1; k + 1 < count; ++k) winding += twiceArea(0, k, k + 1);
    if (winding == 0) return;
    // A fan of the convex polygon, each piece drawn counter-clockwise; a piece that snapping turned
    // over (a sliver) is left out rather than drawn the other way round.
    for (std::size_t k = 1; k + 1 < count; ++k) {
        const std::size_t b = winding > 0 ? k : k + 1, c = winding > 0 ? k + 1 : k;
        if (twiceArea(0, b, c) <= 0) continue;
        const std::array<std::int64_t, 2> triangle[3] = {screen[0], screen[b], screen[c]};
        rasterTriangle(raster, triangle, c0, cx, cy, id);
    }
}

}  // namespace

Hemicube::Hemicube(int resolution) : m_resolution(resolution) {
    ISOLAB_CHECK(resolution >= 2 && resolution % 2 == 0 && resolution <= 16384);
    const int half = resolution / 2;
    const double cell = 2.0 / resolution, cellArea = cell * cell;
    m_topDelta.resize(static_cast<std::size_t>(resolution) * resolution);
    m_sideDelta.resize(static_cast<std::size_t>(resolution) * half);
    for (int j = 0; j < resolution; ++j)
        for (int i = 0; i < resolution; ++i) {
            const double x = -1 + (i + 0.5) * cell, y = -1 + (j + 0.5) * cell;
            const double d = x * x + y * y + 1;
            m_topDelta[static_cast<std::size_t>(j) * resolution + i] = cellArea / (std::numbers::pi * d * d);
        }
    for (int k = 0; k < half; ++k)
        for (int i = 0; i < resolution; ++i) {
            const double y = -1 + (i + 0.5) * cell, z = (k + 0.5) * cell;
            const double d = y * y + z * z + 1;
            m_sideDelta[static_cast<std::size_t>(k) * resolution + i] = z * cellArea / (std::numbers::pi * d * d);
        }
}

void Hemicube::formFactors(const Point3& p, const Vector3& n, std::span<const Triangle> triangles, std::vector<double>& out,
                           std::int64_t skip, std::uint64_t seed) const {
    ISOLAB_CHECK(triangles.size() < static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()));
    out.assign(triangles.size(), 0.0);
    const int resolution = m_resolution, half = resolution / 2;
    const std::size_t topCells = m_topDelta.size(), sideCells = m_sideDelta.size();

    // The frame, turned about n by an angle from the seed.
    const Vector3 w = normalized(n);
    const Vector3 u0 = anyPerpendicular(w), v0 = cross(w, u0);
    std::uint64_t rng = detail::deriveSeed(seed, 0);
    const double angle = 2 * std::numbers::pi * detail::uniform01(rng);
    const Vector3 u = u0 * std::cos(angle) + v0 * std::sin(angle), v = cross(w, u);

    thread_local Buffers buffers;
    buffers.inverseDepth.assign(topCells + 4 * sideCells, 0.0f);
    buffers.owner.assign(topCells + 4 * sideCells, -1);
    std::array<Raster, 5> rasters;
    for (int face = 0; face < 5; ++face) {
        const std::size_t offset = face == kTop ? 0 : topCells + static_cast<std::size_t>(face - 1) * sideCells;
        rasters[face] = {resolution, face == kTop ? resolution : half, face == kTop ? -1.0 : 0.0,
                         buffers.inverseDepth.data() + offset, buffers.owner.data() + offset};
    }

    SmallPolygon clipped, scratch;
    for (std::size_t j = 0; j < triangles.size(); ++j) {
        if (static_cast<std::int64_t>(j) == skip) continue;
        const Triangle& t = triangles[j];
        const double facing = dot(t.crossEdges(), p - t.a);
        if (facing == 0 || !std::isfinite(facing)) continue;  // edge-on (or degenerate): covers nothing
        std::array<Point3, 3> local;
        double extent = 0;
        bool above = false;
        for (int k = 0; k < 3; ++k) {
            const Vector3 d = (k == 0 ? t.a : k == 1 ? t.b : t.c) - p;
            local[k] = {dot(d, u), dot(d, v), dot(d, w)};
            extent = std::max({extent, std::abs(local[k].x), std::abs(local[k].y), std::abs(local[k].z)});
            above = above || local[k].z > 0;
        }
        if (!above) continue;
        // A back face takes cells (it is opaque) but gives them to no one.
        const std::int32_t id = facing > 0 ? static_cast<std::int32_t>(j) : -1;
        const double nearDepth = 1e-10 * extent;
        const std::uint32_t codes[3] = {outcode(local[0], nearDepth), outcode(local[1], nearDepth), outcode(local[2], nearDepth)};
        const std::uint32_t allOutside = codes[0] & codes[1] & codes[2], someOutside = codes[0] | codes[1] | codes[2];
        constexpr std::uint32_t kFaceBits = (1u << kPlanes) - 1;
        for (int face = 0; face < 5; ++face) {
            if (allOutside >> (kPlanes * face) & kFaceBits) continue;  // wholly outside one of its planes
            const std::array<Point3, 3> corners = {onFace(face, local[0]), onFace(face, local[1]), onFace(face, local[2])};
            drawOnFace(rasters[face], corners, someOutside >> (kPlanes * face) & kFaceBits, nearDepth, id, clipped, scratch);
        }
    }

    for (std::size_t c = 0; c < topCells; ++c)
        if (const std::int32_t id = buffers.owner[c]; id >= 0) out[static_cast<std::size_t>(id)] += m_topDelta[c];
    for (std::size_t c = 0; c < 4 * sideCells; ++c)
        if (const std::int32_t id = buffers.owner[topCells + c]; id >= 0) out[static_cast<std::size_t>(id)] += m_sideDelta[c % sideCells];
}

}  // namespace isolab::radiosity
