// Node types: the core set every scene understands, and the per-scene table of types.
#include "isolab/plugin/NodeType.h"

namespace isolab::plugin {

const std::vector<ParameterSpec>& commonNodeProperties() {
    static const std::vector<ParameterSpec> kCommon = {
        param::boolean("visible", true).withHelp("shown in the views"),
        param::doubleList("transform", std::vector<double>{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1})
            .withListShape(1, 16)
            .withUnits("mm")
            .withHelp("parent-from-local 4x4 matrix, row-major (translation in mm in the last column)"),
        // How a node was made, so a panel can re-edit it (docs/plugin-guide.md, "Re-editing scene nodes").
        param::text("algorithm").makeOptional().withHelp("the algorithm id of the run that made the node"),
        param::text("parameters").makeOptional().withHelp("that run's parameter values, a JSON object"),
        // Any node with a mesh payload: the radiosity plugin bakes into primitives, CSG results, surfaces...
        // Optional and without a default (absent reads as false): nodes that never had it keep no
        // such property, so scene files without radiosity stay as they were.
        [] {
            auto spec = param::boolean("baked_lighting", false).makeOptional().withHelp("its mesh's vertex colours are final radiance (radiosity): drawn unlit");
            spec.defaultValue.reset();
            return spec;
        }(),
    };
    return kCommon;
}

std::vector<ParameterSpec> allProperties(const NodeTypeSpec& spec) {
    std::vector<ParameterSpec> all = commonNodeProperties();
    all.insert(all.end(), spec.properties.begin(), spec.properties.end());
    return all;
}

std::vector<NodeTypeSpec> coreNodeTypes() {
    using namespace param;
    const auto colour = [](std::string name, Vec3 value) {
        return vec3(std::move(name), value).withRange(0, 1).withHelp("linear RGB in [0, 1]");
    };
    std::vector<NodeTypeSpec> types;
    // Renderers take a node's material from its own "material" reference, else its nearest ancestor's.
    const auto material = [] { return nodeRef("material", "material").makeOptional().withHelp("its material (else the nearest ancestor's)"); };
    // A figure's joints are groups; inverse kinematics (animation.ik, the Pose dock) keeps their
    // turns within "joint_limits".
    types.push_back({"group", "Group", "Groups nodes under one transform",
                     {material(), doubleList("joint_limits").makeOptional().withHelp(
                                      "a joint's limits for inverse kinematics: zmin zmax xmin xmax ymin ymax, degrees (Euler angles in Z X Y order)")},
                     NodePayload::None, true});
    types.push_back({"volume", "Volume", "A voxel volume with its patient geometry, read from a file or DICOM folder",
                     {path("path", PathRole::Input).withHelp("the volume file or DICOM folder"),
                      text("series", "").withHelp("DICOM SeriesInstanceUID (empty: the largest series)"),
                      integer("volume_index", 0).withRange(0, 1000000).withHelp("which 3-D volume of a 4-D file (0: the first)")},
                     NodePayload::Volume, true});
    // A second volume shown over its parent volume's slices in colour (the app's RT dose wash).
    types.push_back({"overlay", "Volume overlay", "A volume washed over its parent volume's slices in colour (an RT dose on its CT); not drawn in 3-D",
                     {path("path", PathRole::Input).withHelp("the DICOM folder or file it was read from"),
                      text("series", "").withHelp("DICOM SeriesInstanceUID of the dose"),
                      integer("volume_index", 0).withRange(0, 1000000).withHelp("which 3-D volume of a 4-D file (0: the first)")},
                     NodePayload::Volume, false});
    // A volume's segmentation: a uint16 label map of its parent volume's geometry (Segmentation.h).
    types.push_back({"labelmap", "Label map", "The segments of its parent volume: a label per voxel, drawn over the slices in the segments' colours; not drawn in 3-D",
                     {text("segments", "[]").withHelp("the segments, a JSON array of {label, name, colour [r, g, b] display sRGB in [0, 1], visible}"),
                      real("opacity", 0.5).withRange(0, 1).withHelp("the segments' fill over the slices"),
                      path("path", PathRole::Input).makeOptional().withHelp("the file the voxels were read from or saved to (a session's sidecar)")},
                     NodePayload::Volume, false});
    types.push_back({"mesh", "Mesh", "A triangle mesh in LPS mm (from a file, an isosurface or an algorithm)",
                     {text("source", "").withHelp("where it came from: a file path or the algorithm id"),
                      nodeRef("material", "material").makeOptional().withHelp("the material of faces with material 0")},
                     NodePayload::Mesh, true});
    types.push_back({"primitive", "Primitive", "A ray-tracing primitive, tessellated on demand (course notes 3.5)",
                     {choice("shape", {"box", "sphere", "cylinder", "cone", "disc", "torus", "superquadric"}, "sphere"),
                      real("radius", 1.0).withMinimum(0, true).withUnits("mm"),
                      real("height", 1.0).withMinimum(0, true).withUnits("mm").withHelp("cylinder and cone"),
                      real("minor_radius", 0.25).withMinimum(0, true).withUnits("mm").withHelp("torus tube radius"),
                      vec3("size", Vec3{1, 1, 1}).withMinimum(0, true).withUnits("mm").withHelp("box edge lengths"),
                      vec3("exponents", Vec3{1, 1, 1}).withMinimum(0, true).withHelp("superquadric exponents"),
                      choice("caps", {"open", "closed", "pointed"}, "closed"),
                      integer("resolution", 32).withRange(3, 4096).withHelp("segments around"), material()},
                     NodePayload::None, true});
    types.push_back({"csg", "CSG", "A constructive solid geometry operation on its children, in order (course notes 8.2)",
                     {choice("operation", {"union", "merge", "intersection", "difference"}, "union"),
                      real("voxel_size", 0.5).withMinimum(0, true).withUnits("mm").withHelp("level-set resolution for polygon CSG"), material()},
                     NodePayload::None, true});
    types.push_back({"sweep", "Sweep", "A swept surface: the first child is the cross-section curve, the second the path (course notes 8.1)",
                     {choice("kind", {"extrusion", "revolution", "general"}, "extrusion"),
                      real("twist", 0.0).withUnits("deg").withHelp("rotation of the section from start to end of the path"),
                      real("end_scale", 1.0).withMinimum(0, true).withHelp("section scale at the end of the path"),
                      real("angle", 360.0).withRange(0, 360, true).withUnits("deg").withHelp("revolution angle"),
                      integer("steps", 32).withRange(1, 100000).withHelp("samples along the path"),
                      boolean("caps", true).withHelp("close the ends"), material()},
                     NodePayload::None, true});
    types.push_back({"curve", "Curve", "A polyline or spline curve (course notes 4)",
                     {choice("kind", {"polyline", "bezier", "bspline", "nurbs"}, "polyline"),
                      doubleList("points", std::vector<double>{}).withListShape(3).withUnits("mm").withHelp("control points x,y,z,..."),
                      doubleList("weights", std::vector<double>{}).withMinimum(0, true).withHelp("NURBS weights, one per point"),
                      doubleList("knots", std::vector<double>{}).withHelp("knot vector (empty: uniform clamped)"),
                      integer("degree", 3).withRange(1, 32).withHelp("bezier, bspline and nurbs (a polyline is degree 1)"),
                      boolean("closed", false).withHelp("a loop: a closed B-spline or NURBS is periodic (its first degree points wrap)")},
                     NodePayload::None, false});
    // A tensor-product spline surface; its mesh payload, when present, is a tessellation for views
    // that do not evaluate the surface itself.
    types.push_back({"surface", "Surface", "A Bezier, B-spline or NURBS surface (course notes 5.3, 6.2, 6.5)",
                     {choice("kind", {"bezier", "bspline", "nurbs"}, "bspline"),
                      integer("count_u", 4).withRange(2, 100000).withHelp("control points along u"),
                      integer("count_v", 4).withRange(2, 100000).withHelp("control points along v"),
                      doubleList("points", std::vector<double>{}).withListShape(3).withUnits("mm")
                          .withHelp("control points x,y,z,..., point (i, j) at index i * count_v + j"),
                      doubleList("weights", std::vector<double>{}).withMinimum(0, true).withHelp("NURBS weights, one per point"),
                      doubleList("knots_u", std::vector<double>{}).withHelp("knot vector along u (empty: uniform clamped)"),
                      doubleList("knots_v", std::vector<double>{}).withHelp("knot vector along v (empty: uniform clamped)"),
                      integer("degree_u", 3).withRange(1, 32), integer("degree_v", 3).withRange(1, 32), material()},
                     NodePayload::Mesh, false});
    types.push_back({"light", "Light", "A light source",
                     {choice("kind", {"point", "directional", "spot", "area"}, "point"),
                      vec3("position", Vec3{0, 0, 0}).withUnits("mm"),
                      vec3("direction", Vec3{0, 0, -1}).withHelp("for directional and spot lights"),
                      colour("color", Vec3{1, 1, 1}),
                      real("intensity", 1.0).withMinimum(0),
                      real("cone_angle", 30.0).withRange(0, 180).withUnits("deg").withHelp("spot lights")},
                     NodePayload::None, false});
    types.push_back({"camera", "Camera", "A pinhole camera",
                     {vec3("position", Vec3{0, 0, 500}).withUnits("mm"), vec3("target", Vec3{0, 0, 0}).withUnits("mm"),
                      vec3("up", Vec3{0, 1, 0}), real("fov", 30.0).withRange(0, 180, true, true).withUnits("deg").withHelp("vertical field of view"),
                      real("near", 1.0).withMinimum(0, true).withUnits("mm"), real("far", 10000.0).withMinimum(0, true).withUnits("mm")},
                     NodePayload::None, false});
    // Animation tracks are nodes too: one animates one numeric property of its parent (SceneTime.h).
    types.push_back({"animation", "Animation", "Keys of one numeric property of its parent, evaluated at a time t",
                     {text("property", "transform").withHelp("the parent's property it animates: a number, a 3-vector or transform"),
                      doubleList("times", std::vector<double>{0.0}).withUnits("s").withHelp("key times, strictly increasing"),
                      doubleList("values", std::vector<double>{}).withHelp("the keys' values one after another (1, 3 or 16 numbers per key)"),
                      choice("interpolation", {"step", "linear", "catmull-rom", "kochanek-bartels", "bezier"}, "linear")
                          .withHelp("between keys; transforms blend by translation, rotation (slerp; squad for the cubic kinds) and stretch"),
                      doubleList("tcb", std::vector<double>{})
                          .withHelp("kochanek-bartels: tension, continuity and bias, 3 numbers for every key or 3 per key (default 0, 0, 0: Catmull-Rom)"),
                      doubleList("tangents", std::vector<double>{})
                          .withHelp("bezier: the keys' handles as slopes per second, per key the in slopes then the out slopes (empty: Catmull-Rom's)")},
                     NodePayload::None, false});
    types.push_back({"material", "Material", "Surface reflectance (Phong terms and radiosity emission)",
                     {colour("diffuse", Vec3{0.8, 0.8, 0.8}), colour("specular", Vec3{0, 0, 0}),
                      real("shininess", 32.0).withRange(0, 10000), colour("emission", Vec3{0, 0, 0}),
                      real("reflectivity", 0.0).withRange(0, 1), real("transparency", 0.0).withRange(0, 1),
                      real("refractive_index", 1.0).withRange(1, 4)},
                     NodePayload::None, false});
    return types;
}

Status NodeTypes::add(NodeTypeSpec spec) {
    if (spec.type.empty()) return Status::failure("a node type needs a name");
    if (m_types.count(spec.type)) return Status::failure("node type '" + spec.type + "' is already registered");
    if (auto ok = checkParameterTable(allProperties(spec), "node type '" + spec.type + "'"); !ok) return ok;
    const std::string name = spec.type;
    m_types.emplace(name, std::move(spec));
    return Ok{};
}

const NodeTypeSpec* NodeTypes::find(const std::string& type) const {
    auto it = m_types.find(type);
    return it == m_types.end() ? nullptr : &it->second;
}

std::vector<std::string> NodeTypes::names() const {
    std::vector<std::string> out;
    for (const auto& [name, spec] : m_types) out.push_back(name);
    return out;
}

}  // namespace isolab::plugin
