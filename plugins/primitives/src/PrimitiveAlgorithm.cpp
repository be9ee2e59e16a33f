// primitives.primitive: every primitive of course notes 3.5 and the superquadric of 3.6.3 behind
// one parameter table (the kind picks which parameters apply), so the verb, the panel and the
// scene node all come from the same specs.
#include "PrimitiveAlgorithm.h"

#include <cmath>
#include <numbers>

#include "isolab/geom/MeshTransform.h"
#include "isolab/geom/Primitives.h"
#include "isolab/spec/MeshOutput.h"

namespace isolab::primitives {

using namespace plugin;

namespace {

constexpr double kPi = std::numbers::pi;

std::vector<ParameterSpec> primitiveParameters() {
    const auto length = [](std::string name, double value, std::string help) {
        return param::real(std::move(name), value).withMinimum(0, true).withUnits("mm").withHelp(std::move(help));
    };
    return {
        param::choice("kind", {"disc", "cylinder", "cone", "sphere", "icosphere", "torus", "box", "superquadric"}, "sphere")
            .withHelp("which primitive"),
        param::path("output", PathRole::Output)
            .withExtensions({".ply", ".stl", ".obj", ".off"})
            .withShortName('o')
            .makeOptional()
            .withHelp("where to write the mesh (PLY, STL, OBJ or OFF; written atomically)"),
        length("radius", 10.0, "disc, cylinder, sphere and icosphere radius; cone bottom radius"),
        param::real("top-radius", 0.0).withMinimum(0).withUnits("mm").withHelp("cone top radius (0: pointed)"),
        length("height", 20.0, "cylinder and cone height along +z from z = 0"),
        length("major", 20.0, "torus major radius (centre of the tube)"),
        length("minor", 5.0, "torus minor radius (the tube), < major"),
        param::vec3("size", Vec3{20, 20, 20}).withMinimum(0, true).withUnits("mm").withHelp("box edge lengths, centred on the origin"),
        param::vec3("radii", Vec3{10, 10, 10}).withMinimum(0, true).withUnits("mm").withHelp("superquadric semi-axes a, b, c"),
        param::real("ns-exponent", 1.0).withRange(0, 2, true).withHelp("superquadric north-south exponent n (1: ellipsoid, -> 0: box)"),
        param::real("ew-exponent", 1.0).withRange(0, 2, true).withHelp("superquadric east-west exponent e"),
        param::integer("segments", 48).withRange(3, 4096).withHelp("segments around (disc, cylinder, cone, UV sphere, torus major, superquadric)"),
        param::integer("rings", 24).withRange(2, 4096).withHelp("UV sphere and superquadric latitude bands; torus tube segments"),
        param::integer("stacks", 1).withRange(1, 4096).withHelp("cylinder and cone bands along the axis"),
        param::integer("level", 3).withRange(0, 7).withHelp("icosphere subdivision level (20 * 4^level faces)"),
        param::integer("subdivisions", 1).withRange(1, 1024).withHelp("box quads along every edge"),
        param::boolean("caps", true).withHelp("close the cylinder and cone ends (off: the open surface)"),
        param::vec3("centre", Vec3{0, 0, 0}).withUnits("mm").withHelp("where the primitive's origin is placed"),
        param::boolean("add-to-scene", false).withHelp("also add a primitive node (with this tessellation as preview) to the document"),
    };
}

AlgorithmInfo primitiveInfo() {
    return {.id = "primitives.primitive", .label = "Primitive",
            .summary = "Makes a disc, cylinder, cone, sphere, icosphere, torus, box or superquadric mesh (course notes 3.5).",
            .category = "Primitives", .verb = "primitive", .positionals = {},
            .details = "Example: isolab-cli primitive --kind torus --major 20 --minor 5 -o t.ply\n"
                       "JSON keys: kind, output, vertices, triangles, volume_mm3, exact_volume_mm3 (the analytic solid's;\n"
                       "0 for open surfaces), area_mm2, watertight, boundary_edges, scene_changed."};
}

/// The exact volume of a superellipsoid (Jaklič, Leonardis, Solina, "Segmentation and Recovery of
/// Superquadrics", 2000, eq. 2.60): V = 2abc · e · n · B(e/2 + 1, e) · B(n/2, n/2), with
/// B(x, y) = Γ(x)Γ(y)/Γ(x + y).
double superquadricVolume(double a, double b, double c, double n, double e) {
    const auto beta = [](double x, double y) { return std::exp(std::lgamma(x) + std::lgamma(y) - std::lgamma(x + y)); };
    return 2 * a * b * c * e * n * beta(e / 2 + 1, e) * beta(n / 2, n / 2);
}

int asInt(const ParameterValues& v, const char* name) { return static_cast<int>(v.getInt(name)); }

Result<RunOutput> runPrimitive(const ParameterValues& values, Context& context) {
    const std::string id = primitiveInfo().id;
    const std::string kind = values.getString("kind");
    if (!values.has("output") && !values.getBool("add-to-scene"))
        return Result<RunOutput>::failure("nothing to do: give an output file (-o OUT.ply) or --add-to-scene", id);
    if (kind == "torus" && !(values.getDouble("minor") < values.getDouble("major")))
        return Result<RunOutput>::failure("the minor radius must be smaller than the major radius (a ring torus)", id + ": minor");

    double exactVolume = 0;
    geom::TriangleMesh mesh = primitiveMesh(values, &exactVolume);
    if (!context.progress(0.7, "writing")) return Result<RunOutput>::failure({cancelledDiagnostic(id)});
    RunOutput out;
    const std::filesystem::path output = values.has("output") ? values.getString("output") : std::string();
    if (auto ok = spec::writeAndReport(mesh, output, context, out); !ok) return Result<RunOutput>::failureFrom(ok);
    out.report["kind"] = kind;
    out.report["exact_volume_mm3"] = exactVolume;

    if (values.getBool("add-to-scene")) {
        // The core "primitive" node (NodeType.cpp) records the analytic shape for the ray tracer;
        // its mesh payload is the tessellation the views draw.
        const Vec3 c = values.getVec3("centre");
        std::map<std::string, Value> properties;
        std::string shape = kind == "icosphere" ? "sphere" : kind;
        properties["shape"] = shape;
        properties["resolution"] = values.getInt("segments");
        properties["transform"] = std::vector<double>{1, 0, 0, c[0], 0, 1, 0, c[1], 0, 0, 1, c[2], 0, 0, 0, 1};
        if (kind == "torus") {
            properties["radius"] = values.getDouble("major");
            properties["minor_radius"] = values.getDouble("minor");
        } else if (kind == "box") {
            properties["size"] = values.getVec3("size");
        } else if (kind == "superquadric") {
            properties["size"] = values.getVec3("radii");
            properties["exponents"] = Vec3{values.getDouble("ns-exponent"), values.getDouble("ew-exponent"), 1};
        } else {
            properties["radius"] = values.getDouble("radius");
            properties["height"] = values.getDouble("height");
            if (kind == "cylinder" || kind == "cone")
                properties["caps"] = std::string(!values.getBool("caps") ? "open" : kind == "cone" && values.getDouble("top-radius") == 0 ? "pointed" : "closed");
            if (kind == "cone" && values.getDouble("top-radius") > 0)
                context.warn("the primitive node records a pointed cone; the frustum's top radius is kept only in its mesh", id);
        }
        // The payload is in the node's own coordinates: its transform already places it at the centre.
        if (c != Vec3{0, 0, 0}) geom::transformMesh(mesh, geom::Transform::translate({-c[0], -c[1], -c[2]}));
        auto shared = std::make_shared<const geom::TriangleMesh>(std::move(mesh));
        out.command = std::make_unique<AddNodeCommand>(singleNode("primitive", kind, std::move(properties), std::move(shared)));
    }
    context.progress(1.0, "done");
    return out;
}

}  // namespace

geom::TriangleMesh primitiveMesh(const ParameterValues& values, double* exactVolumeMm3) {
    const std::string kind = values.getString("kind");
    const double r = values.getDouble("radius");
    const double h = values.getDouble("height");
    const bool caps = values.getBool("caps");
    double volume = 0;
    geom::TriangleMesh mesh;
    if (kind == "disc") {
        mesh = geom::disc({.radius = r, .segments = asInt(values, "segments")});
    } else if (kind == "cylinder") {
        mesh = geom::cylinder({.radius = r, .height = h, .segments = asInt(values, "segments"), .stacks = asInt(values, "stacks"), .capped = caps});
        volume = caps ? kPi * r * r * h : 0;
    } else if (kind == "cone") {
        const double top = values.getDouble("top-radius");
        mesh = geom::cone({.bottomRadius = r, .topRadius = top, .height = h, .segments = asInt(values, "segments"),
                           .stacks = asInt(values, "stacks"), .capped = caps});
        volume = caps ? kPi * h * (r * r + r * top + top * top) / 3 : 0;  // open: the base is a hole
    } else if (kind == "sphere") {
        mesh = geom::uvSphere({.radius = r, .rings = asInt(values, "rings"), .segments = asInt(values, "segments")});
        volume = 4 * kPi * r * r * r / 3;
    } else if (kind == "icosphere") {
        mesh = geom::icosphere({.radius = r, .level = asInt(values, "level")});
        volume = 4 * kPi * r * r * r / 3;
    } else if (kind == "torus") {
        const double major = values.getDouble("major"), minor = values.getDouble("minor");
        mesh = geom::torus({.majorRadius = major, .minorRadius = minor, .majorSegments = asInt(values, "segments"),
                            .minorSegments = asInt(values, "rings")});
        volume = 2 * kPi * kPi * major * minor * minor;
    } else if (kind == "box") {
        const Vec3 s = values.getVec3("size");
        mesh = geom::box({.halfX = s[0] / 2, .halfY = s[1] / 2, .halfZ = s[2] / 2, .subdivisions = asInt(values, "subdivisions")});
        volume = s[0] * s[1] * s[2];
    } else {
        const Vec3 a = values.getVec3("radii");
        const double n = values.getDouble("ns-exponent"), e = values.getDouble("ew-exponent");
        mesh = geom::superquadric({.radiusX = a[0], .radiusY = a[1], .radiusZ = a[2], .northSouthExponent = n, .eastWestExponent = e,
                                   .rings = asInt(values, "rings"), .segments = asInt(values, "segments")});
        volume = superquadricVolume(a[0], a[1], a[2], n, e);
    }
    const Vec3 c = values.getVec3("centre");
    if (c != Vec3{0, 0, 0}) geom::transformMesh(mesh, geom::Transform::translate({c[0], c[1], c[2]}));
    if (exactVolumeMm3) *exactVolumeMm3 = volume;
    return mesh;
}

std::unique_ptr<Algorithm> makePrimitiveAlgorithm() { return makeAlgorithm(primitiveInfo(), primitiveParameters(), runPrimitive); }

}  // namespace isolab::primitives
