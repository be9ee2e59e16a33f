// Marching Cubes 33 engine (extractIsosurface, method MC33) against an independent account of the
// trilinear interpolant's topology: the interpolant sampled finely inside every cell and the
// boundary of the inside voxels of that fine grid measured component by component.
#include <catch2/catch.hpp>

#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <random>
#include <set>

#include "MeshComponents.h"
#include "SphereCases.h"
#include "TestSupport.h"
#include "isolab/geom/MeshMetrics.h"
#include "isolab/volume/MarchingCubes.h"

using namespace isolab;
using geom::Vec3d;
using test::componentEulerCharacteristics;

namespace {

volume::Volume makeFloatVolume(volume::Dims dims) {
    auto v = volume::Volume::allocate(dims, volume::ScalarType::Float32);
    REQUIRE(v);
    return std::move(*v);
}

/// The trilinear interpolant of a grid of values (cell units, grid point (i, j, k) at (i, j, k)).
struct Grid {
    int nx, ny, nz;
    std::vector<double> values;
    double at(int i, int j, int k) const { return values[static_cast<std::size_t>(i + nx * (j + ny * k))]; }
    double trilinear(double x, double y, double z) const {
        const int i = std::min(static_cast<int>(x), nx - 2), j = std::min(static_cast<int>(y), ny - 2), k = std::min(static_cast<int>(z), nz - 2);
        const double u = x - i, v = y - j, w = z - k;
        double r = 0;
        for (int c = 0; c < 8; ++c) {
            const int dx = c & 1, dy = (c >> 1) & 1, dz = (c >> 2) & 1;
            r += at(i + dx, j + dy, k + dz) * (dx ? u : 1 - u) * (dy ? v : 1 - v) * (dz ? w : 1 - w);
        }
        return r;
    }
};

/// Reference topology: the interpolant sampled on a fine lattice of `s` steps per cell edge, each
/// sample a voxel; the boundary of the inside voxels (value >= level) as a quad mesh; its per-component Euler
/// characteristics. Nothing when that boundary is not a manifold (the sampling cannot resolve a
/// near-critical configuration there).
std::optional<std::vector<long long>> referenceTopology(const Grid& g, double level, int s) {
    // Fine samples on the lattice of step 1/s, the grid points among them (so no corner cap is missed).
    const int fx = (g.nx - 1) * s + 1, fy = (g.ny - 1) * s + 1, fz = (g.nz - 1) * s + 1;
    std::vector<uint8_t> in(static_cast<std::size_t>(fx) * fy * fz);
    for (int c = 0; c < fz; ++c)
        for (int b = 0; b < fy; ++b)
            for (int a = 0; a < fx; ++a)
                in[static_cast<std::size_t>(a + fx * (b + fy * c))] =
                    g.trilinear(double(a) / s, double(b) / s, double(c) / s) >= level ? 1 : 0;
    auto inside = [&](int a, int b, int c) {
        return a >= 0 && b >= 0 && c >= 0 && a < fx && b < fy && c < fz && in[static_cast<std::size_t>(a + fx * (b + fy * c))];
    };
    geom::TriangleMesh mesh;
    std::map<std::array<int, 3>, uint32_t> ids;
    auto vertex = [&](int a, int b, int c) {
        auto [it, fresh] = ids.emplace(std::array<int, 3>{a, b, c}, static_cast<uint32_t>(mesh.positions.size()));
        if (fresh) mesh.positions.push_back({float(a), float(b), float(c)});
        return it->second;
    };
    for (int c = 0; c < fz; ++c)
        for (int b = 0; b < fy; ++b)
            for (int a = 0; a < fx; ++a) {
                if (!inside(a, b, c)) continue;
                for (int axis = 0; axis < 3; ++axis)
                    for (int side = 0; side < 2; ++side) {
                        std::array<int, 3> n{a, b, c};
                        n[static_cast<std::size_t>(axis)] += side ? 1 : -1;
                        if (inside(n[0], n[1], n[2])) continue;
                        // The face's corners, counter-clockwise seen from outside.
                        const int p = (axis + 1) % 3, q = (axis + 2) % 3;
                        std::array<uint32_t, 4> quad{};
                        const int order[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
                        for (int m = 0; m < 4; ++m) {
                            std::array<int, 3> corner{a, b, c};
                            corner[static_cast<std::size_t>(axis)] += side;
                            corner[static_cast<std::size_t>(p)] += order[side ? m : 3 - m][0];
                            corner[static_cast<std::size_t>(q)] += order[side ? m : 3 - m][1];
                            quad[static_cast<std::size_t>(m)] = vertex(corner[0], corner[1], corner[2]);
                        }
                        mesh.triangles.push_back({quad[0], quad[1], quad[2]});
                        mesh.triangles.push_back({quad[0], quad[2], quad[3]});
                    }
            }
    const auto topo = geom::analyseTopology(mesh);
    if (!topo.watertight() || !topo.manifold()) return std::nullopt;
    return componentEulerCharacteristics(mesh);
}

/// How close the level comes to a critical value of the interpolant: a sample, a face saddle or a
/// body saddle (Morse theory on the cube: the topology of {F >= level} only changes there). Used to
/// leave out inputs that no finite sampling could resolve (a neck thinner than the fine voxels).
double criticalMargin(const Grid& g, double level) {
    double margin = std::numeric_limits<double>::infinity();
    for (double v : g.values) margin = std::min(margin, std::abs(v - level));
    for (int k = 0; k + 1 < g.nz; ++k)
        for (int j = 0; j + 1 < g.ny; ++j)
            for (int i = 0; i + 1 < g.nx; ++i) {
                auto c = [&](int dx, int dy, int dz) { return g.at(i + dx, j + dy, k + dz); };
                // Faces: bilinear a(0,0) b(1,0) c(1,1) d(0,1); saddle at s = (a−d)/D, t = (a−b)/D, value (ac−bd)/D.
                for (int axis = 0; axis < 3; ++axis)
                    for (int side = 0; side < 2; ++side) {
                        auto at = [&](int p, int q) {
                            std::array<int, 3> o{};
                            o[static_cast<std::size_t>(axis)] = side;
                            o[static_cast<std::size_t>((axis + 1) % 3)] = p;
                            o[static_cast<std::size_t>((axis + 2) % 3)] = q;
                            return c(o[0], o[1], o[2]);
                        };
                        const double a = at(0, 0), b = at(1, 0), cc = at(1, 1), d = at(0, 1), den = a - b + cc - d;
                        if (den == 0) continue;
                        const double sp = (a - d) / den, tp = (a - b) / den;
                        if (sp > 0 && sp < 1 && tp > 0 && tp < 1) margin = std::min(margin, std::abs((a * cc - b * d) / den - level));
                    }
                // Body: F = a + bx + cy + dz + e·xy + f·yz + h·xz + k·xyz; shifted to X = x + f/k, Y = y + h/k,
                // Z = z + e/k it is k·XYZ + αX + βY + γZ + const, critical where XYZ = ±sqrt(−αβγ/k³).
                const double a0 = c(0, 0, 0), bx = c(1, 0, 0) - a0, cy = c(0, 1, 0) - a0, dz = c(0, 0, 1) - a0;
                const double exy = c(1, 1, 0) - c(1, 0, 0) - c(0, 1, 0) + a0, fyz = c(0, 1, 1) - c(0, 1, 0) - c(0, 0, 1) + a0;
                const double hxz = c(1, 0, 1) - c(1, 0, 0) - c(0, 0, 1) + a0;
                const double kk = c(1, 1, 1) - c(1, 1, 0) - c(1, 0, 1) - c(0, 1, 1) + c(1, 0, 0) + c(0, 1, 0) + c(0, 0, 1) - a0;
                if (std::abs(kk) < 1e-12) continue;
                const double alpha = bx - hxz * exy / kk, beta = cy - fyz * exy / kk, gamma = dz - fyz * hxz / kk;
                const double r = -alpha * beta * gamma / (kk * kk * kk);
                if (r <= 0 || alpha == 0 || beta == 0 || gamma == 0) continue;
                for (double xyz : {std::sqrt(r), -std::sqrt(r)}) {
                    const double x = -kk * xyz / alpha - fyz / kk, y = -kk * xyz / beta - hxz / kk, z = -kk * xyz / gamma - exy / kk;
                    if (x <= 0 || x >= 1 || y <= 0 || y >= 1 || z <= 0 || z >= 1) continue;
                    const double value = a0 + bx * x + cy * y + dz * z + exy * x * y + fyz * y * z + hxz * x * z + kk * x * y * z;
                    margin = std::min(margin, std::abs(value - level));
                }
            }
    return margin;
}

/// The reference, only where no critical value lies within `margin` of the level.
std::optional<std::vector<long long>> stableReference(const Grid& g, double level, double margin, int s) {
    if (criticalMargin(g, level) < margin) return std::nullopt;
    return referenceTopology(g, level, s);
}

volume::Volume volumeFromGrid(const Grid& g) {
    auto v = makeFloatVolume({g.nx, g.ny, g.nz});
    for (std::size_t n = 0; n < g.values.size(); ++n) v.dataAs<float>()[n] = static_cast<float>(g.values[n]);
    return v;
}

Result<geom::TriangleMesh> extract33(const volume::Volume& v, double level, int threads = 1, volume::IsoStatistics* stats = nullptr) {
    volume::IsoOptions options;
    options.level = level;
    options.threads = threads;
    options.statistics = stats;
    return volume::extractIsosurface(v, options);
}

/// Face decisions of the asymptotic decider computed here, independently: per ambiguous face of the
/// cube (in the engine's face order), whether the inside corners are joined.
unsigned faceDecisions(const std::array<double, 8>& f) {
    unsigned bits = 0, b = 0;
    for (int axis = 0; axis < 3; ++axis)
        for (int side = 0; side < 2; ++side) {
            const int p = (axis + 1) % 3, q = (axis + 2) % 3;
            auto corner = [&](int vp, int vq) { return (side << axis) | (vp << p) | (vq << q); };
            const double a = f[static_cast<std::size_t>(corner(0, 0))], bb = f[static_cast<std::size_t>(corner(1, 0))];
            const double c = f[static_cast<std::size_t>(corner(1, 1))], d = f[static_cast<std::size_t>(corner(0, 1))];
            if ((a >= 0) != (c >= 0) || (bb >= 0) != (d >= 0) || (a >= 0) == (bb >= 0)) continue;
            const bool joined = a >= 0 ? a * c >= bb * d : bb * d >= a * c;
            if (joined) bits |= 1u << b;
            ++b;
        }
    return bits;
}

void checkClosed(const geom::TriangleMesh& mesh) {
    const auto topo = geom::analyseTopology(mesh);
    REQUIRE(topo.watertight());
    REQUIRE(topo.manifold());
    REQUIRE(topo.degenerateTriangles == 0);
    REQUIRE(topo.isolatedVertices == 0);
    REQUIRE(geom::enclosedVolumeMm3(mesh) > 0);
}

struct Coverage {
    std::set<std::tuple<int, unsigned, bool>> configurations;  // mask, face decisions, tunnel
    int compared = 0, unstable = 0;
};

/// One cube (corners f) inside an outside border: 4×4×4 samples.
void checkCube(const std::array<double, 8>& f, int mask, Coverage& coverage, bool always) {
    Grid g{4, 4, 4, std::vector<double>(64, -1.0)};
    for (int c = 0; c < 8; ++c) g.values[static_cast<std::size_t>((1 + (c & 1)) + 4 * ((1 + ((c >> 1) & 1)) + 4 * (1 + ((c >> 2) & 1))))] = f[static_cast<std::size_t>(c)];
    const auto v = volumeFromGrid(g);
    volume::IsoStatistics stats;
    auto mesh = extract33(v, 0.0, 1, &stats);
    REQUIRE(mesh);
    const auto key = std::make_tuple(mask, faceDecisions(f), stats.tunnels > 0);
    const bool fresh = coverage.configurations.insert(key).second;
    if (!fresh && !always) return;
    CAPTURE(mask, std::get<1>(key), std::get<2>(key), f[0], f[1], f[2], f[3], f[4], f[5], f[6], f[7]);
    checkClosed(*mesh);
    // Tunnels hang on a saddle close above the level: confirm those with a finer sampling.
    const double margin = criticalMargin(g, 0.0);
    const bool fine = margin < 0.04 && std::get<2>(key) && margin >= 0.015;
    const auto reference = margin >= 0.04 || fine ? referenceTopology(g, 0.0, fine ? 32 : 16) : std::nullopt;
    if (!reference) {
        ++coverage.unstable;
        if (fresh) coverage.configurations.erase(key);  // not confirmed: let a later draw confirm it
        return;
    }
    ++coverage.compared;
    CHECK(componentEulerCharacteristics(*mesh) == *reference);
}

}  // namespace

TEST_CASE("mc33: every cube configuration has the trilinear interpolant's topology", "[libvolume][iso][mc33]") {
    std::mt19937 rng(33);
    std::uniform_real_distribution<double> magnitude(0.05, 1.0);
    Coverage coverage;
    for (int mask = 1; mask < 255; ++mask) {
        const int insideCount = __builtin_popcount(static_cast<unsigned>(mask));
        // Tunnels need the interior saddle above the level and the face saddles below: rare in uniform
        // draws (about 1 %), and often too close to critical to confirm; the named masks get many draws.
        const bool named = mask == 0x81 || mask == 0x83 || mask == 0x16 || mask == 0x99 || mask == 0x59 || mask == 0x69;
        const int draws = insideCount == 1 || insideCount == 7 ? 3 : mask == 0x69 ? 60000 : named ? 20000 : 300;
        for (int d = 0; d < draws; ++d) {
            std::array<double, 8> f{};
            for (int c = 0; c < 8; ++c) f[static_cast<std::size_t>(c)] = ((mask >> c) & 1) ? magnitude(rng) : -magnitude(rng);
            checkCube(f, mask, coverage, false);
        }
    }
    INFO("configurations confirmed: " << coverage.configurations.size() << ", compared " << coverage.compared << ", unstable "
                                      << coverage.unstable);
    CHECK(coverage.compared > 500);
    auto seen = [&](int mask, unsigned bits, bool tunnel) { return coverage.configurations.count({mask, bits, tunnel}) > 0; };
    auto bitsSeen = [&](int mask, bool tunnel) {
        std::set<unsigned> s;
        for (const auto& [m, b, t] : coverage.configurations)
            if (m == mask && t == tunnel) s.insert(b);
        return s.size();
    };
    // Chernyaev's subcases, by a representative mask (corners inside):
    // 3.1 / 3.2 (corners 0, 3: one ambiguous face)
    CHECK(seen(0x09, 0, false));
    CHECK(seen(0x09, 1, false));
    // 4.1.1 / 4.1.2 (corners 0, 7: interior ambiguity only)
    CHECK(seen(0x81, 0, false));
    CHECK(seen(0x81, 0, true));
    // 6.1.1 / 6.1.2 / 6.2 (corners 0, 1, 7)
    CHECK(seen(0x83, 0, false));
    CHECK(seen(0x83, 0, true));
    CHECK(seen(0x83, 1, false));
    // 7.1 ... 7.4.1, 7.4.2 (corners 1, 2, 4: three ambiguous faces)
    CHECK(bitsSeen(0x16, false) == 8);
    CHECK(bitsSeen(0x16, true) >= 1);
    // 10.1.1 / 10.1.2 / 10.2 (corners 0, 3, 4, 7: two ambiguous faces)
    CHECK(bitsSeen(0x99, false) == 4);
    CHECK(bitsSeen(0x99, true) >= 1);
    // 12.1.1 / 12.1.2 / 12.2 (corners 0, 4, 6 in an L, and 3, face-diagonal to 0 and to 6)
    CHECK(bitsSeen(0x59, false) == 4);
    CHECK(bitsSeen(0x59, true) >= 1);
    // 13.1 ... 13.5.2 (corners 0, 3, 5, 6: all six faces ambiguous)
    CHECK(bitsSeen(0x69, false) >= 40);
    CHECK(bitsSeen(0x69, true) >= 1);
}

TEST_CASE("mc33: random grids match the interpolant's topology component by component", "[libvolume][iso][mc33]") {
    std::mt19937 rng(2024);
    std::uniform_real_distribution<double> value(0.1, 1.0);
    int compared = 0, tunnels = 0;
    for (int trial = 0; trial < 1500; ++trial) {
        CAPTURE(trial);
        Grid g{5, 5, 5, std::vector<double>(125, -1.0)};
        for (int k = 1; k < 4; ++k)
            for (int j = 1; j < 4; ++j)
                for (int i = 1; i < 4; ++i) g.values[static_cast<std::size_t>(i + 5 * (j + 5 * k))] = (rng() & 1 ? 1 : -1) * value(rng);
        const auto v = volumeFromGrid(g);
        volume::IsoStatistics stats;
        auto mesh = extract33(v, 0.0, 1 + trial % 3, &stats);
        if (!mesh || mesh->triangles.empty()) continue;
        checkClosed(*mesh);
        tunnels += static_cast<int>(stats.tunnels);
        const auto reference = stableReference(g, 0.0, 0.02, 16);
        if (!reference) continue;
        ++compared;
        REQUIRE(componentEulerCharacteristics(*mesh) == *reference);
    }
    CHECK(compared > 600);
    CHECK(tunnels > 0);
}

TEST_CASE("mc33: bigger random grids, finer reference", "[libvolume][iso][mc33][.slow]") {
    std::mt19937 rng(77);
    std::uniform_real_distribution<double> value(0.1, 1.0);
    int compared = 0;
    for (int trial = 0; trial < 2000; ++trial) {
        CAPTURE(trial);
        Grid g{7, 6, 6, std::vector<double>(252, -1.0)};
        for (int k = 1; k < 5; ++k)
            for (int j = 1; j < 5; ++j)
                for (int i = 1; i < 6; ++i) g.values[static_cast<std::size_t>(i + 7 * (j + 6 * k))] = (rng() & 1 ? 1 : -1) * value(rng);
        auto mesh = extract33(volumeFromGrid(g), 0.0, 1 + trial % 2);
        if (!mesh || mesh->triangles.empty()) continue;
        checkClosed(*mesh);
        const auto reference = stableReference(g, 0.0, 0.01, 24);
        if (!reference) continue;
        ++compared;
        REQUIRE(componentEulerCharacteristics(*mesh) == *reference);
    }
    CHECK(compared > 300);
}

TEST_CASE("mc33: the surface does not depend on the thread count", "[libvolume][iso][mc33]") {
    auto v = makeFloatVolume({41, 37, 30});
    v.geometry.spacingMm = {0.8, 0.8, 1.5};
    std::mt19937 rng(5);
    std::normal_distribution<double> noise(0, 0.3);
    test::fillFromPatient<float>(v, [&](const Vec3d& p) { return std::sin(p.x * 0.3) * std::cos(p.y * 0.25) + std::sin(p.z * 0.2) + noise(rng); });
    auto reference = extract33(v, 0.1, 1);
    REQUIRE(reference);
    for (int threads : {2, 3, 7}) {
        CAPTURE(threads);
        auto mesh = extract33(v, 0.1, threads);
        REQUIRE(mesh);
        // Ids are prefix sums: the very same buffers, not only the same counts.
        CHECK(mesh->positions == reference->positions);
        CHECK(mesh->normals == reference->normals);
        CHECK(mesh->triangles == reference->triangles);
    }
    const auto topo = geom::analyseTopology(*reference);
    CHECK(topo.manifold());
    CHECK(topo.misorientedEdges == 0);
    CHECK(topo.degenerateTriangles == 0);
}

TEST_CASE("mc33: without ambiguous cells it is the reference marching cubes", "[libvolume][iso][mc33]") {
    auto v = makeFloatVolume({30, 32, 28});
    v.geometry.spacingMm = {0.7, 0.9, 1.3};
    test::fillFromPatient<float>(v, [](const Vec3d& p) { return test::smoothSphere(p, {10, 14, 18}, 8, 2.0); });
    volume::IsoOptions options;
    options.level = 500;
    options.threads = 2;
    auto reference = volume::marchingCubes(v, options);
    volume::IsoStatistics stats;
    options.statistics = &stats;
    auto mesh = volume::extractIsosurface(v, options);
    REQUIRE(reference);
    REQUIRE(mesh);
    CHECK(stats.ambiguousCells == 0);
    CHECK(mesh->triangleCount() == reference->triangleCount());
    CHECK(mesh->vertexCount() == reference->vertexCount());
    CHECK(geom::surfaceAreaMm2(*mesh) == Approx(geom::surfaceAreaMm2(*reference)).epsilon(1e-6));
    CHECK(geom::enclosedVolumeMm3(*mesh) == Approx(geom::enclosedVolumeMm3(*reference)).epsilon(1e-6));
    options.method = volume::IsoMethod::MarchingCubes;
    auto viaMethod = volume::extractIsosurface(v, options);
    REQUIRE(viaMethod);
    CHECK(viaMethod->triangles == reference->triangles);
}

TEST_CASE("mc33: anisotropic, tilted and gapped spheres keep volume, centroid and surface", "[libvolume][iso][mc33]") {
    const test::SphereGrid grid = GENERATE(from_range(test::kSphereGrids));
    CAPTURE(grid.spacing[0], grid.spacing[1], grid.spacing[2], grid.tiltDegrees, grid.gaps);
    const volume::Volume v = test::sphereOnGrid(grid);
    auto result = extract33(v, 500, 2);
    REQUIRE(result);
    test::checkSphereSurface(*result);
}

TEST_CASE("mc33: samples equal to the level give no degenerate triangles", "[libvolume][iso][mc33]") {
    auto made = volume::Volume::allocate({12, 12, 12}, volume::ScalarType::Int16);
    REQUIRE(made);
    auto v = std::move(*made);
    v.geometry.spacingMm = {0.5, 0.5, 2.0};
    std::mt19937 rng(7);
    for (int trial = 0; trial < 20; ++trial) {
        CAPTURE(trial);
        for (int64_t k = 0; k < 12; ++k)
            for (int64_t j = 0; j < 12; ++j)
                for (int64_t i = 0; i < 12; ++i) {
                    const bool border = i == 0 || j == 0 || k == 0 || i == 11 || j == 11 || k == 11;
                    // Many exact ties: values 0, 50, 100 at level 50 (and ties of the face products).
                    v.dataAs<int16_t>()[v.index(i, j, k)] = border ? int16_t(0) : static_cast<int16_t>(50 * (rng() % 3));
                }
        auto mesh = extract33(v, 50, 1 + trial % 2);
        REQUIRE(mesh);
        checkClosed(*mesh);
        for (const auto& tri : mesh->triangles) {
            const auto& a = mesh->positions[tri[0]];
            const auto& b = mesh->positions[tri[1]];
            const auto& c = mesh->positions[tri[2]];
            const Vec3d ab{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, ac{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
            REQUIRE(geom::norm(geom::cross(ab, ac)) > 0);
        }
    }
}

TEST_CASE("mc33: open surfaces end at the volume's faces, bad requests fail with a message", "[libvolume][iso][mc33]") {
    auto v = makeFloatVolume({9, 8, 7});
    test::fillFromPatient<float>(v, [](const Vec3d& p) { return p.x + 0.5 * p.y - 0.3 * p.z; });
    auto plane = extract33(v, 3.3, 2);
    REQUIRE(plane);
    const auto topo = geom::analyseTopology(*plane);
    CHECK(topo.manifold());
    CHECK(topo.components == 1);
    CHECK(topo.eulerCharacteristic == 1);  // a disc
    CHECK(topo.boundaryEdges > 0);

    auto w = makeFloatVolume({5, 5, 5});
    std::fill_n(w.dataAs<float>(), 125, 3.0f);
    w.dataAs<float>()[w.index(2, 2, 2)] = 10.0f;
    auto outside = extract33(w, 11);
    REQUIRE_FALSE(outside);
    CHECK_THAT(outside.errorText(), Catch::Contains("outside the data range"));
    std::fill_n(w.dataAs<float>(), 125, std::nanf(""));
    auto nan = extract33(w, 1);
    REQUIRE_FALSE(nan);
    CHECK_THAT(nan.errorText(), Catch::Contains("NaN"));

    auto sphere = makeFloatVolume({30, 30, 30});
    test::fillFromPatient<float>(sphere, [](const Vec3d& p) { return test::smoothSphere(p, {15, 15, 15}, 8, 1.5); });
    volume::IsoOptions options;
    options.level = 500;
    options.progress = [](double) { return false; };
    auto cancelled = volume::extractIsosurface(sphere, options);
    REQUIRE_FALSE(cancelled);
    CHECK_THAT(cancelled.errorText(), Catch::Contains("cancelled"));
}
