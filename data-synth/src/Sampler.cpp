// Sampling grid and rasteriser of the phantoms.
#include "Sampler.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <type_traits>

#include "isolab/geom/Parallel.h"

namespace isolab::synth::detail {

namespace {

bool finitePositive(double v) { return std::isfinite(v) && v > 0; }

std::string join(const std::array<double, 3>& v) {
    return std::to_string(v[0]) + "," + std::to_string(v[1]) + "," + std::to_string(v[2]);
}

/// SplitMix64 (Steele, Lea & Flood 2014): decorrelates (seed, slice) into an mt19937 seed.
uint64_t splitMix64(uint64_t x) {
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

/// Box–Muller on std::mt19937 (whose output sequence the standard fixes), so the noise does not
/// depend on the library's std::normal_distribution.
class GaussianSource {
public:
    explicit GaussianSource(uint32_t seed) : m_rng(seed) {}
    double next() {
        if (m_hasSpare) {
            m_hasSpare = false;
            return m_spare;
        }
        const double u1 = (static_cast<double>(m_rng()) + 0.5) / 4294967296.0;  // (0, 1)
        const double u2 = static_cast<double>(m_rng()) / 4294967296.0;          // [0, 1)
        const double r = std::sqrt(-2.0 * std::log(u1));
        const double a = 2.0 * geom::kPi * u2;
        m_spare = r * std::sin(a);
        m_hasSpare = true;
        return r * std::cos(a);
    }

private:
    std::mt19937 m_rng;
    double m_spare = 0;
    bool m_hasSpare = false;
};

template <class T>
T storeAs(double v) {
    if constexpr (std::is_floating_point_v<T>) {
        return static_cast<T>(v);
    } else {
        constexpr double lo = static_cast<double>(std::numeric_limits<T>::lowest());
        constexpr double hi = static_cast<double>(std::numeric_limits<T>::max());
        return static_cast<T>(std::clamp(std::nearbyint(v), lo, hi));
    }
}

struct ActiveLayer {
    const Layer* layer;
    int64_t i0, i1;
};

struct PreparedLayer {
    const Layer* layer;
    Vec3d lo, hi;  // bounds grown by w
};

}  // namespace

std::array<double, 3> Grid::inscribedExtentsMm() const {
    return {static_cast<double>(fullDims[0] - 1) * spacingMm[0],
            static_cast<double>(fullDims[1] - 1) * spacingMm[1] * std::cos(tiltRad),
            static_cast<double>(fullDims[2] - 1) * spacingMm[2]};
}

Result<Grid> makeGrid(const PhantomOptions& o) {
    for (int a = 0; a < 3; ++a)
        if (o.dims[a] < 1)
            return Result<Grid>::failure("dims must be at least 1 in every direction (got " + std::to_string(o.dims[0]) +
                                         "x" + std::to_string(o.dims[1]) + "x" + std::to_string(o.dims[2]) + ")");
    for (int a = 0; a < 3; ++a)
        if (!finitePositive(o.spacingMm[a]))
            return Result<Grid>::failure("spacing must be positive and finite (got " + join(o.spacingMm) + " mm)");
    if (!std::isfinite(o.tiltDegrees) || std::abs(o.tiltDegrees) > 60)
        return Result<Grid>::failure("tilt must be within ±60 degrees (got " + std::to_string(o.tiltDegrees) + ")");
    if (!std::isfinite(o.noiseSigma) || o.noiseSigma < 0)
        return Result<Grid>::failure("noise sigma must be zero or positive (got " + std::to_string(o.noiseSigma) + ")");
    if (o.threads < 0) return Result<Grid>::failure("threads must be zero (all) or positive");
    if (!std::isfinite(o.centreMm.x) || !std::isfinite(o.centreMm.y) || !std::isfinite(o.centreMm.z))
        return Result<Grid>::failure("centre must be finite");

    Grid g;
    g.fullDims = o.dims;
    g.spacingMm = o.spacingMm;
    g.tiltRad = geom::radiansFromDegrees(o.tiltDegrees);
    const double c = std::cos(g.tiltRad), s = std::sin(g.tiltRad);
    g.stepMm = o.spacingMm[2] / c;
    g.d0 = {1, 0, 0};
    g.d1 = {0, c, -s};
    g.d2 = {0, 0, 1};
    g.normal = cross(g.d0, g.d1);  // (0, sin t, cos t)
    g.centreMm = o.centreMm;
    const double hx = 0.5 * static_cast<double>(o.dims[0] - 1), hy = 0.5 * static_cast<double>(o.dims[1] - 1),
                 hz = 0.5 * static_cast<double>(o.dims[2] - 1);
    g.fullOriginMm = o.centreMm - g.d0 * (hx * o.spacingMm[0]) - g.d1 * (hy * o.spacingMm[1]) - g.d2 * (hz * g.stepMm);

    std::set<int64_t> missing;
    for (int64_t k : o.missingSlices) {
        if (k < 0 || k >= o.dims[2])
            return Result<Grid>::failure("missing slice " + std::to_string(k) + " is outside 0.." +
                                         std::to_string(o.dims[2] - 1));
        missing.insert(k);
    }
    g.missing.assign(missing.begin(), missing.end());
    for (int64_t k = 0; k < o.dims[2]; ++k)
        if (!missing.count(k)) g.kept.push_back(k);
    if (g.kept.empty()) return Result<Grid>::failure("every slice is listed as missing");
    for (int64_t k : g.kept) g.sliceOriginsMm.push_back(g.fullOriginMm + g.d2 * (static_cast<double>(k) * g.stepMm));

    int64_t longestStep = 1;
    for (std::size_t n = 1; n < g.kept.size(); ++n) longestStep = std::max(longestStep, g.kept[n] - g.kept[n - 1]);
    g.uneven = longestStep > 1;
    const double longestEdge = std::max({o.spacingMm[0], o.spacingMm[1], static_cast<double>(longestStep) * g.stepMm});
    g.edgeHalfWidthMm = 1.5 * longestEdge;
    return g;
}

volume::VolumeGeometry geometryOf(const Grid& g) {
    volume::VolumeGeometry geo;
    geo.spacingMm = {g.spacingMm[0], g.spacingMm[1], g.stepMm};
    geo.originMm = g.sliceOriginsMm.front();
    geo.direction = Mat3d::fromColumns(g.d0, g.d1, g.d2);
    if (g.uneven) geo.slicePositionsMm = g.sliceOriginsMm;
    return geo;
}

volume::GeometryReport reportOf(const Grid& g) {
    volume::GeometryReport r;
    r.tiltDegrees = geom::degreesFromRadians(g.tiltRad);
    std::vector<double> steps;
    for (std::size_t n = 1; n < g.sliceOriginsMm.size(); ++n)
        steps.push_back(dot(g.sliceOriginsMm[n] - g.sliceOriginsMm[n - 1], g.normal));
    if (steps.empty()) {
        r.nominalSliceSpacingMm = g.spacingMm[2];
    } else {
        std::vector<double> sorted = steps;
        std::sort(sorted.begin(), sorted.end());
        r.nominalSliceSpacingMm = sorted[sorted.size() / 2];
    }
    for (std::size_t n = 0; n < steps.size(); ++n) {
        auto bin = std::find_if(r.spacingHistogram.begin(), r.spacingHistogram.end(), [&](const volume::SpacingBin& b) {
            return std::abs(b.spacingMm - steps[n]) <= 0.01 * b.spacingMm;
        });
        if (bin == r.spacingHistogram.end()) r.spacingHistogram.push_back({steps[n], 1});
        else ++bin->count;
        if (steps[n] > 1.01 * r.nominalSliceSpacingMm) {
            const double missingCount = std::round(steps[n] / r.nominalSliceSpacingMm) - 1.0;
            r.gaps.push_back({static_cast<int64_t>(n), steps[n], missingCount});
        }
    }
    r.uniform = r.gaps.empty() && r.spacingHistogram.size() <= 1 && g.tiltRad == 0;
    if (!r.gaps.empty())
        r.warnings.push_back(std::to_string(g.missing.size()) + " slice(s) missing: uneven slice positions are kept, not resampled");
    if (g.tiltRad != 0)
        r.warnings.push_back("gantry tilt " + std::to_string(r.tiltDegrees) + " degrees: sheared grid");
    return r;
}

GeometryTruth geometryTruthOf(const Grid& g) {
    GeometryTruth t;
    t.dims = g.storedDims();
    t.fullDims = g.fullDims;
    t.spacingMm = g.spacingMm;
    t.sliceStepMm = g.stepMm;
    t.tiltDegrees = geom::degreesFromRadians(g.tiltRad);
    t.missingSlices = g.missing;
    t.originLpsMm = g.sliceOriginsMm.front();
    t.direction = Mat3d::fromColumns(g.d0, g.d1, g.d2);
    t.slicePositionsMm = g.sliceOriginsMm;
    return t;
}

bool containsShape(const Grid& g, const Shape& shape, double margin) {
    // The sampled region is the intersection of three slabs: x (rows), y (the faces spanned by the
    // row and step directions) and the slice normal (first to last stored slice).
    const Vec3d o = g.sliceOriginsMm.front();
    const Vec3d last = g.sliceOriginsMm.back();
    const double ex = static_cast<double>(g.fullDims[0] - 1) * g.spacingMm[0];
    const double ey = static_cast<double>(g.fullDims[1] - 1) * g.spacingMm[1] * std::cos(g.tiltRad);
    const Vec3d axes[3] = {{1, 0, 0}, {0, 1, 0}, g.normal};
    const double lows[3] = {o.x, o.y, dot(o, g.normal)};
    const double highs[3] = {o.x + ex, o.y + ey, dot(last, g.normal)};
    auto support = [&](const Vec3d& n) {
        // max over the shape of n·p: exact for spheres and ellipsoids, box corners otherwise.
        if (shape.kind == ShapeKind::Sphere) return dot(shape.centreMm, n) + shape.radiiMm.x;
        const Vec3d nl = shape.rotation.transposed() * n;
        if (shape.kind == ShapeKind::Ellipsoid) {
            const Vec3d& r = shape.radiiMm;
            return dot(shape.centreMm, n) + std::sqrt(std::pow(nl.x * r.x, 2) + std::pow(nl.y * r.y, 2) + std::pow(nl.z * r.z, 2));
        }
        Vec3d half = shape.radiiMm;
        if (shape.kind == ShapeKind::Torus || shape.kind == ShapeKind::CappedTorus) {
            const double e = shape.majorRadiusMm + shape.minorRadiusMm;
            half = {e, e, shape.minorRadiusMm};
        }
        return dot(shape.centreMm, n) + std::abs(nl.x) * half.x + std::abs(nl.y) * half.y + std::abs(nl.z) * half.z;
    };
    for (int a = 0; a < 3; ++a) {
        if (support(axes[a]) + margin > highs[a] + 1e-9) return false;
        if (-support(-axes[a]) - margin < lows[a] - 1e-9) return false;
    }
    return true;
}

void rasterise(volume::Volume& volume, const Grid& g, double background, const std::vector<Layer>& layers,
               double noiseSigma, uint32_t seed, int threads) {
    ISOLAB_CHECK(volume.dims() == g.storedDims());
    ISOLAB_CHECK(g.d0.x == 1 && g.d0.y == 0 && g.d0.z == 0);  // rows run along x: row culling below relies on it
    const double w = g.edgeHalfWidthMm;
    std::vector<PreparedLayer> prepared;
    prepared.reserve(layers.size());
    for (const Layer& layer : layers) {
        PreparedLayer p{&layer, {}, {}};
        layer.shape.boundsMm(p.lo, p.hi);
        p.lo -= Vec3d{w, w, w};
        p.hi += Vec3d{w, w, w};
        prepared.push_back(p);
    }
    const int64_t nx = g.fullDims[0], ny = g.fullDims[1], nz = static_cast<int64_t>(g.kept.size());
    const double sx = g.spacingMm[0], sy = g.spacingMm[1];
    const double invTwoW = 1.0 / (2.0 * w);

    volume.visitMutable([&](auto* data) {
        using T = std::remove_pointer_t<decltype(data)>;
        // A slice a task (geom::parallelFor, oneTBB); each slice's noise is seeded by its index.
        auto slices = [&](int64_t k0, int64_t k1) {
            std::vector<ActiveLayer> active;
            active.reserve(prepared.size());
            for (int64_t k = k0; k < k1; ++k) {
                const uint64_t sliceSeed = splitMix64((static_cast<uint64_t>(seed) << 32) ^ static_cast<uint64_t>(g.kept[k]));
                GaussianSource noise(static_cast<uint32_t>(sliceSeed ^ (sliceSeed >> 32)));
                T* slice = data + k * nx * ny;
                for (int64_t j = 0; j < ny; ++j) {
                    const Vec3d rowStart = g.sliceOriginsMm[k] + g.d1 * (static_cast<double>(j) * sy);
                    active.clear();
                    for (const PreparedLayer& p : prepared) {
                        if (rowStart.y < p.lo.y || rowStart.y > p.hi.y || rowStart.z < p.lo.z || rowStart.z > p.hi.z) continue;
                        const int64_t i0 = std::max<int64_t>(0, static_cast<int64_t>(std::ceil((p.lo.x - rowStart.x) / sx)));
                        const int64_t i1 = std::min<int64_t>(nx - 1, static_cast<int64_t>(std::floor((p.hi.x - rowStart.x) / sx)));
                        if (i0 <= i1) active.push_back({p.layer, i0, i1});
                    }
                    T* row = slice + j * nx;
                    for (int64_t i = 0; i < nx; ++i) {
                        double v = background;
                        if (!active.empty()) {
                            const Vec3d p{rowStart.x + static_cast<double>(i) * sx, rowStart.y, rowStart.z};
                            for (const ActiveLayer& a : active) {
                                if (i < a.i0 || i > a.i1) continue;
                                const double d = a.layer->shape.signedDistanceMm(p);
                                double cov = 0.5 - d * invTwoW;
                                if (cov <= 0) continue;
                                if (cov > 1) cov = 1;
                                v += (a.layer->value - v) * cov;
                            }
                        }
                        if (noiseSigma > 0) v += noiseSigma * noise.next();
                        row[i] = storeAs<T>(v);
                    }
                }
            }
            return true;
        };
        geom::ParallelOptions parallel;
        parallel.threads = threads;
        geom::parallelFor(nz, slices, parallel);
    });
}

}  // namespace isolab::synth::detail
