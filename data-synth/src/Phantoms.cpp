// The phantoms: each builds a list of analytic layers and its truth, then samples them.
#include "isolab/synth/Phantom.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "Sampler.h"
#include "isolab/synth/Shapes.h"

namespace isolab::synth {

namespace {

using detail::Grid;
using detail::Layer;
using geom::kPi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// What a phantom function hands to finish().
struct Build {
    std::string kind;
    double background = 0;
    std::vector<Layer> layers;
    std::vector<StructureTruth> structures;
    double suggestedLevel = 0;
    std::string objectDescription;
    /// The object = Σ sign·structure (structures by index): +1 the outer solid, −1 enclosed holes.
    std::vector<std::pair<std::size_t, int>> objectParts;
    std::vector<std::string> notes;
    /// Structures (by index) that must lie inside the grid for their isosurface to be closed.
    std::vector<std::size_t> mustFit;
};

std::vector<double> v3(const Vec3d& v) { return {v.x, v.y, v.z}; }

StructureTruth truthOf(const std::string& name, const Shape& s, double value, double level) {
    StructureTruth t;
    t.name = name;
    t.shape = shapeKindName(s.kind);
    t.value = value;
    t.level = level;
    t.volumeMm3 = s.volumeMm3();
    t.areaMm2 = s.areaMm2();
    t.centroidLpsMm = s.centroidMm();
    t.parameters.push_back({"centre_lps_mm", v3(s.centreMm)});
    switch (s.kind) {
    case ShapeKind::Sphere: t.parameters.push_back({"radius_mm", {s.radiiMm.x}}); break;
    case ShapeKind::Ellipsoid: t.parameters.push_back({"radii_mm", v3(s.radiiMm)}); break;
    case ShapeKind::Torus:
        t.parameters.push_back({"major_radius_mm", {s.majorRadiusMm}});
        t.parameters.push_back({"minor_radius_mm", {s.minorRadiusMm}});
        break;
    case ShapeKind::CappedTorus:
        t.parameters.push_back({"major_radius_mm", {s.majorRadiusMm}});
        t.parameters.push_back({"minor_radius_mm", {s.minorRadiusMm}});
        t.parameters.push_back({"arc_half_angle_rad", {s.capHalfAngleRad}});
        break;
    case ShapeKind::EllipticCylinder:
        t.parameters.push_back({"semi_axes_mm", {s.radiiMm.x, s.radiiMm.y}});
        t.parameters.push_back({"half_length_mm", {s.radiiMm.z}});
        break;
    }
    if (s.kind != ShapeKind::Sphere) {
        t.parameters.push_back({"axis_x_lps", v3(s.rotation.column(0))});
        t.parameters.push_back({"axis_y_lps", v3(s.rotation.column(1))});
        t.parameters.push_back({"axis_z_lps", v3(s.rotation.column(2))});
    }
    return t;
}

void addLayer(Build& b, const std::string& name, const Shape& shape, double value, double level) {
    b.layers.push_back({shape, value});
    b.structures.push_back(truthOf(name, shape, value, level));
}

double typeLowest(volume::ScalarType t) {
    switch (t) {
    case volume::ScalarType::UInt8: return 0;
    case volume::ScalarType::Int16: return -32768;
    case volume::ScalarType::UInt16: return 0;
    case volume::ScalarType::Int32: return -2147483648.0;
    case volume::ScalarType::Float32: return -std::numeric_limits<float>::max();
    case volume::ScalarType::Float64: return -std::numeric_limits<double>::max();
    }
    return 0;
}
double typeMax(volume::ScalarType t) {
    switch (t) {
    case volume::ScalarType::UInt8: return 255;
    case volume::ScalarType::Int16: return 32767;
    case volume::ScalarType::UInt16: return 65535;
    case volume::ScalarType::Int32: return 2147483647.0;
    case volume::ScalarType::Float32: return std::numeric_limits<float>::max();
    case volume::ScalarType::Float64: return std::numeric_limits<double>::max();
    }
    return 0;
}

Result<Phantom> finish(const PhantomOptions& options, const Grid& grid, Build&& b) {
    // Values must fit the stored type (noise may clip, the phantom itself must not).
    double lo = b.background, hi = b.background;
    for (const Layer& l : b.layers) {
        lo = std::min(lo, l.value);
        hi = std::max(hi, l.value);
    }
    if (lo < typeLowest(options.type) || hi > typeMax(options.type))
        return Result<Phantom>::failure(b.kind + ": values " + std::to_string(lo) + ".." + std::to_string(hi) +
                                        " do not fit " + volume::scalarTypeName(options.type) +
                                        " (choose another type or inside/outside values)");

    auto allocated = volume::Volume::allocate(grid.storedDims(), options.type, options.budget);
    if (!allocated) return Result<Phantom>::failureFrom(allocated);
    Phantom phantom;
    phantom.volume = std::move(*allocated);
    phantom.volume.geometry = detail::geometryOf(grid);
    phantom.volume.report = detail::reportOf(grid);
    phantom.volume.metadata["Modality"] = b.kind == "ct-torso" ? "CT" : "OT";
    phantom.volume.metadata["SeriesDescription"] = "isolab-synth " + b.kind;
    phantom.volume.metadata["PatientName"] = "Isolab^Phantom";
    detail::rasterise(phantom.volume, grid, b.background, b.layers, options.noiseSigma, options.seed, options.threads);

    Truth& t = phantom.truth;
    t.kind = b.kind;
    t.suggestedLevel = b.suggestedLevel;
    t.objectDescription = b.objectDescription;
    t.backgroundValue = b.background;
    t.edgeHalfWidthMm = grid.edgeHalfWidthMm;
    t.noiseSigma = options.noiseSigma;
    t.seed = options.seed;
    t.scalarType = volume::scalarTypeName(options.type);
    t.geometry = detail::geometryTruthOf(grid);
    double volumeSum = 0;
    Vec3d moment;
    for (const auto& [index, sign] : b.objectParts) {
        const StructureTruth& s = b.structures[index];
        volumeSum += sign * s.volumeMm3;
        moment += s.centroidLpsMm * (sign * s.volumeMm3);
        t.areaMm2 += s.areaMm2;
    }
    t.volumeMm3 = volumeSum;
    t.centroidLpsMm = volumeSum > 0 ? moment / volumeSum : Vec3d{};
    for (std::size_t index : b.mustFit) {
        if (!detail::containsShape(grid, b.layers[index].shape, grid.edgeHalfWidthMm))
            b.notes.push_back(b.structures[index].name +
                              " (with its edge of half-width w) is not entirely inside the grid: its isosurface is "
                              "open there; the truth is for the whole solid");
    }
    if (options.noiseSigma > 0)
        b.notes.push_back("Gaussian noise sigma " + std::to_string(options.noiseSigma) + " added");
    t.structures = std::move(b.structures);
    t.notes = std::move(b.notes);
    phantom.suggestedLevel = t.suggestedLevel;

    Result<Phantom> result(std::move(phantom));
    for (const auto& note : result->truth.notes)
        if (note.find("not entirely inside") != std::string::npos) result.addWarning(note);
    return result;
}

Status checkPositive(const std::optional<double>& v, const char* what) {
    if (v && !(std::isfinite(*v) && *v > 0))
        return Status::failure(std::string(what) + " must be positive (got " + std::to_string(*v) + " mm)");
    return Ok{};
}

struct Values {
    double inside, outside;
};
Result<Values> primitiveValues(const PhantomOptions& o) {
    const double inside = o.insideValue.value_or(o.type == volume::ScalarType::UInt8 ? 200.0 : 1000.0);
    const double outside = o.outsideValue.value_or(0.0);
    if (!std::isfinite(inside) || !std::isfinite(outside) || inside == outside)
        return Result<Values>::failure("inside and outside values must be finite and different");
    return Values{inside, outside};
}

double smallest(const std::array<double, 3>& e) { return std::min({e[0], e[1], e[2]}); }

Result<Phantom> primitive(const std::string& kind, const PhantomOptions& o, const Grid& grid, const Shape& shape) {
    auto values = primitiveValues(o);
    if (!values) return Result<Phantom>::failureFrom(values);
    Build b;
    b.kind = kind;
    b.background = values->outside;
    b.suggestedLevel = 0.5 * (values->inside + values->outside);
    b.objectDescription = "the " + kind;
    addLayer(b, kind, shape, values->inside, b.suggestedLevel);
    b.objectParts = {{0, +1}};
    b.mustFit = {0};
    return finish(o, grid, std::move(b));
}

}  // namespace

Result<Phantom> sphere(const PhantomOptions& o) {
    auto grid = detail::makeGrid(o);
    if (!grid) return Result<Phantom>::failureFrom(grid);
    if (auto s = checkPositive(o.radiusMm, "radius"); !s) return Result<Phantom>::failureFrom(s);
    const double r = o.radiusMm.value_or(0.35 * smallest(grid->inscribedExtentsMm()));
    if (!(r > 0)) return Result<Phantom>::failure("the grid is too small for a default sphere: give --radius");
    return primitive("sphere", o, *grid, Shape::sphere(o.shapeCentreMm.value_or(o.centreMm), r));
}

Result<Phantom> ellipsoid(const PhantomOptions& o) {
    auto grid = detail::makeGrid(o);
    if (!grid) return Result<Phantom>::failureFrom(grid);
    const auto e = grid->inscribedExtentsMm();
    std::array<double, 3> r = o.radiiMm.value_or(std::array<double, 3>{0.4 * e[0], 0.3 * e[1], 0.25 * e[2]});
    for (double v : r)
        if (!(std::isfinite(v) && v > 0))
            return Result<Phantom>::failure("ellipsoid radii must be positive (got " + std::to_string(r[0]) + "," +
                                            std::to_string(r[1]) + "," + std::to_string(r[2]) + " mm)");
    return primitive("ellipsoid", o, *grid, Shape::ellipsoid(o.shapeCentreMm.value_or(o.centreMm), {r[0], r[1], r[2]}));
}

Result<Phantom> torus(const PhantomOptions& o) {
    auto grid = detail::makeGrid(o);
    if (!grid) return Result<Phantom>::failureFrom(grid);
    if (auto s = checkPositive(o.majorRadiusMm, "major radius"); !s) return Result<Phantom>::failureFrom(s);
    if (auto s = checkPositive(o.minorRadiusMm, "minor radius"); !s) return Result<Phantom>::failureFrom(s);
    const auto e = grid->inscribedExtentsMm();
    const double major = o.majorRadiusMm.value_or(0.28 * std::min(e[0], e[1]));
    const double minor = o.minorRadiusMm.value_or(std::min(0.4 * major, 0.35 * e[2]));
    if (!(major > 0 && minor > 0)) return Result<Phantom>::failure("the grid is too small for a default torus: give --major and --minor");
    if (minor >= major)
        return Result<Phantom>::failure("torus minor radius (" + std::to_string(minor) + " mm) must be below the major radius (" +
                                        std::to_string(major) + " mm)");
    return primitive("torus", o, *grid, Shape::torus(o.shapeCentreMm.value_or(o.centreMm), major, minor));
}

Result<Phantom> sheppLogan3d(const PhantomOptions& o) {
    auto grid = detail::makeGrid(o);
    if (!grid) return Result<Phantom>::failureFrom(grid);
    // Kak & Slaney (1988, p. 102) 3D ellipsoids: semi-axes a, b, c; centre; rotation φ about z
    // (degrees); value = the modified (Yu, Ye & Wang 2004) contrasts summed over the enclosing
    // ellipsoids, ×1000, since the layers here replace rather than add.
    struct Row {
        const char* name;
        double a, b, c, x, y, z, phiDeg, value, around;
    };
    static const Row rows[] = {
        {"skull", 0.6900, 0.920, 0.900, 0.00, 0.000, 0.000, 0, 1000, 0},
        {"brain", 0.6624, 0.874, 0.880, 0.00, 0.000, 0.000, 0, 200, 1000},
        {"ventricle_right", 0.4100, 0.160, 0.210, -0.22, 0.000, -0.250, 108, 0, 200},
        {"ventricle_left", 0.3100, 0.110, 0.220, 0.22, 0.000, -0.250, 72, 0, 200},
        {"ellipsoid_4", 0.2100, 0.250, 0.500, 0.00, 0.350, -0.250, 0, 400, 200},
        {"ellipsoid_5", 0.0460, 0.046, 0.046, 0.00, 0.100, -0.250, 0, 400, 200},
        {"ellipsoid_6", 0.0460, 0.023, 0.020, -0.08, -0.650, -0.250, 0, 300, 200},
        {"ellipsoid_7", 0.0460, 0.023, 0.020, 0.06, -0.650, -0.250, 90, 300, 200},
        {"ellipsoid_8", 0.0560, 0.040, 0.100, 0.06, -0.105, 0.625, 90, 400, 200},
        {"ellipsoid_9", 0.0560, 0.056, 0.100, 0.00, 0.100, 0.625, 0, 0, 200},
    };
    const auto e = grid->inscribedExtentsMm();
    const double sxy = 0.5 * std::min(e[0], e[1]), sz = 0.5 * e[2];
    if (!(sxy > 0 && sz > 0)) return Result<Phantom>::failure("shepp-logan needs at least 2 voxels along every axis");
    Build b;
    b.kind = "shepp-logan";
    b.background = 0;
    b.suggestedLevel = 100;
    b.objectDescription = "head (skull ellipsoid) minus the ventricles and ellipsoid 9 (value 0)";
    for (const Row& r : rows) {
        // Phantom +y is the top of the image: anterior, −y in LPS; so y and the angle change sign.
        const Vec3d centre = o.centreMm + Vec3d{r.x * sxy, -r.y * sxy, r.z * sz};
        const Shape s = Shape::ellipsoid(centre, {r.a * sxy, r.b * sxy, r.c * sz}, rotationAboutZ(-geom::radiansFromDegrees(r.phiDeg)));
        addLayer(b, r.name, s, r.value, 0.5 * (r.value + r.around));
    }
    b.objectParts = {{0, +1}, {2, -1}, {3, -1}, {9, -1}};
    b.mustFit = {0};
    const double w = grid->edgeHalfWidthMm;
    const double thickness = std::min({(0.69 - 0.6624) * sxy, (0.92 - 0.874) * sxy, (0.90 - 0.88) * sz});
    if (thickness < 2 * w)
        b.notes.push_back("the skull (" + std::to_string(thickness) + " mm at its thinnest) is thinner than the edge ramp 2w = " +
                          std::to_string(2 * w) + " mm: its peak value and the level-500/600 surfaces are displaced there" +
                          (thickness < w ? ", and so is the level-100 head surface" : ""));
    return finish(o, *grid, std::move(b));
}

Result<Phantom> ctTorso(const PhantomOptions& o) {
    auto grid = detail::makeGrid(o);
    if (!grid) return Result<Phantom>::failureFrom(grid);
    const auto e = grid->inscribedExtentsMm();
    const double s = std::min(e[0], e[1]) / 400.0;  // anatomy below in mm for a 400 mm field of view
    const double w = grid->edgeHalfWidthMm;
    const Vec3d c = o.centreMm;
    const double bodyA = 170 * s, bodyB = 125 * s, fat = 12 * s;
    // Body ends: the body's support along the slice normal must stay w inside the first/last slice.
    const double sinT = std::abs(std::sin(grid->tiltRad)), cosT = std::cos(grid->tiltRad);
    const double hz = (0.5 * e[2] - bodyB * sinT - 1.5 * w) / cosT;
    const double innerHz = hz - fat;
    if (!(s > 0) || innerHz < 40 * s)
        return Result<Phantom>::failure("ct-torso needs a longer z extent for this field of view (at least " +
                                        std::to_string(2 * (40 * s + fat) + 3 * w) + " mm along the normal)");
    const double H = innerHz;
    const double air = -1000, fatHu = -100, soft = 40, lungHu = -850, bone = 700, sternumHu = 800;
    const double heartHu = o.contrast ? 300 : 40;

    Build b;
    b.kind = "ct-torso";
    b.background = air;
    b.suggestedLevel = -550;
    b.objectDescription = "body minus lungs (everything above -550 HU)";
    addLayer(b, "body", Shape::ellipticCylinder(c, bodyA, bodyB, hz), fatHu, 0.5 * (air + fatHu));
    addLayer(b, "soft_tissue", Shape::ellipticCylinder(c, bodyA - fat, bodyB - fat, H), soft, 0.5 * (fatHu + soft));
    const double lungC = 0.55 * H, lungZ = 0.22 * H;
    addLayer(b, "lung_right", Shape::ellipsoid(c + Vec3d{-56 * s, 6 * s, lungZ}, {26 * s, 49 * s, lungC}), lungHu,
             0.5 * (soft + lungHu));
    addLayer(b, "lung_left", Shape::ellipsoid(c + Vec3d{56 * s, 6 * s, lungZ}, {26 * s, 49 * s, lungC}), lungHu,
             0.5 * (soft + lungHu));
    addLayer(b, "heart",
             Shape::ellipsoid(c + Vec3d{6 * s, -50 * s, -0.1 * H}, {28 * s, 22 * s, std::min(0.3 * H, 50 * s)},
                              rotationAboutZ(geom::radiansFromDegrees(-25))),
             heartHu, o.contrast ? 0.5 * (soft + heartHu) : kNaN);
    // Vertebral bodies 22 mm high with 8 mm discs, centred on the body's middle.
    const double vertebraHalf = 11 * s, pitch = 30 * s;
    const int vertebrae = std::max(1, static_cast<int>(std::floor((2 * H - 16 * s + 8 * s) / pitch)));
    for (int n = 0; n < vertebrae; ++n) {
        const double z = (n - 0.5 * (vertebrae - 1)) * pitch;
        addLayer(b, "vertebra_" + std::to_string(n + 1), Shape::ellipticCylinder(c + Vec3d{0, 68 * s, z}, 22 * s, 17 * s, vertebraHalf),
                 bone, 0.5 * (soft + bone));
    }
    addLayer(b, "sternum", Shape::ellipticCylinder(c + Vec3d{0, -95 * s, 0.2 * H}, 16 * s, 7 * s, 0.3 * H), sternumHu,
             0.5 * (soft + sternumHu));
    // Rib arcs in axial planes over the lungs, one per side: tubes of radius 4 around a 100 mm circle,
    // 66° either side of the lateral direction (clear of the spine and the sternum).
    const double ribR = 100 * s, ribr = 4 * s, ribPitch = std::max(24 * s, 2 * ribr + 2 * w + s);
    const double ribLow = lungZ - 0.8 * lungC, ribHigh = lungZ + 0.8 * lungC;
    const int ribs = std::clamp(static_cast<int>(std::floor((ribHigh - ribLow) / ribPitch)) + 1, 1, 12);
    const Mat3d leftFrame = Mat3d::fromColumns({0, -1, 0}, {1, 0, 0}, {0, 0, 1});
    const Mat3d rightFrame = Mat3d::fromColumns({0, 1, 0}, {-1, 0, 0}, {0, 0, 1});
    for (int n = 0; n < ribs; ++n) {
        const double z = ribHigh - n * ribPitch;
        const double half = geom::radiansFromDegrees(66);
        addLayer(b, "rib_right_" + std::to_string(n + 1), Shape::cappedTorus(c + Vec3d{0, 0, z}, ribR, ribr, half, rightFrame),
                 bone, 0.5 * (soft + bone));
        addLayer(b, "rib_left_" + std::to_string(n + 1), Shape::cappedTorus(c + Vec3d{0, 0, z}, ribR, ribr, half, leftFrame),
                 bone, 0.5 * (soft + bone));
    }
    b.objectParts = {{0, +1}, {2, -1}, {3, -1}};
    b.mustFit = {0};
    const double minimumGap = 8 * s;  // the closest structures in this layout: vertebrae across a disc
    if (minimumGap < 2 * w)
        b.notes.push_back("structures are as close as " + std::to_string(minimumGap) + " mm, less than the edge ramp 2w = " +
                          std::to_string(2 * w) + " mm: some boundaries are displaced (use finer voxels)");
    return finish(o, *grid, std::move(b));
}

const std::vector<std::string>& phantomKinds() {
    static const std::vector<std::string> kinds{"sphere", "ellipsoid", "torus", "shepp-logan", "ct-torso"};
    return kinds;
}

Result<Phantom> makePhantom(const std::string& kind, const PhantomOptions& options) {
    if (kind == "sphere") return sphere(options);
    if (kind == "ellipsoid") return ellipsoid(options);
    if (kind == "torus") return torus(options);
    if (kind == "shepp-logan") return sheppLogan3d(options);
    if (kind == "ct-torso") return ctTorso(options);
    return Result<Phantom>::failure("unknown phantom '" + kind + "' (sphere, ellipsoid, torus, shepp-logan, ct-torso)");
}

PhantomOptions defaultOptions(const std::string& kind) {
    PhantomOptions o;
    if (kind == "ct-torso") {
        o.dims = {256, 256, 160};
        o.spacingMm = {1.5, 1.5, 2.0};
    }
    return o;
}

}  // namespace isolab::synth
