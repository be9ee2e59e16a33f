// The CSG spec reader: one recursive pass over the JSON tree, checking each key as it is read,
// composing transforms down to the leaves (CsgTree leaves carry worldFromObject; operation nodes
// have no placement of their own in geom, so a transform on an operation applies to its leaves).
#include "CsgSpec.h"

#include "isolab/plugin/Registry.h"
#include "isolab/spec/SpecReader.h"
#include "isolab/spec/SpecTransform.h"
#include "isolab/spec/SweepSpec.h"

namespace isolab::primitives {

using spec::ObjectReader;
using spec::Range;
using spec::SpecError;

namespace {

class Reader {
public:
    Reader(const std::filesystem::path& file, plugin::Context& context) : m_file(file), m_context(context) {}

    geom::CsgNodePtr node(const nlohmann::json& json, const std::string& path, const geom::Transform& parentFromNode) {
        ObjectReader r(json, path);
        r.has("name");  // a label for the reader
        geom::Transform placement = parentFromNode;
        if (const auto* t = r.optional("transform")) placement = parentFromNode * spec::readTransform(*t, r.pathOf("transform"));
        const int kinds = int(r.has("op")) + int(r.has("primitive")) + int(r.has("mesh")) + int(r.has("sweep"));
        if (kinds != 1) throw SpecError{path, "needs exactly one of op, primitive, mesh, sweep"};
        if (r.has("op")) return operation(r, placement);
        if (r.has("primitive")) return primitive(r, placement);
        if (r.has("mesh")) return meshLeaf(r, placement);
        return sweepLeaf(r, placement);
    }

    std::size_t leaves() const { return m_leaves; }

private:
    geom::CsgNodePtr operation(ObjectReader& r, const geom::Transform& placement) {
        const std::string op = r.choice("op", {"union", "intersection", "difference"});
        const nlohmann::json& children = r.required("children");
        const std::string path = r.pathOf("children");
        if (!children.is_array()) throw SpecError{path, std::string("must be an array of nodes, not ") + spec::jsonKind(children)};
        if (children.size() < 2) throw SpecError{path, "needs at least 2 nodes (got " + std::to_string(children.size()) + ")"};
        r.finish();
        const geom::CsgOperation operation = op == "union"          ? geom::CsgOperation::Union
                                             : op == "intersection" ? geom::CsgOperation::Intersection
                                                                    : geom::CsgOperation::Difference;
        // n-ary as a left fold: difference is the first child minus all the others.
        geom::CsgNodePtr result = node(children[0], spec::childPath(path, std::size_t{0}), placement);
        for (std::size_t i = 1; i < children.size(); ++i)
            result = geom::CsgNode::combine(operation, result, node(children[i], spec::childPath(path, i), placement));
        return result;
    }

    geom::CsgNodePtr primitive(ObjectReader& r, const geom::Transform& placement) {
        const std::string kind = r.choice("primitive", {"sphere", "box", "cylinder", "cone", "torus", "superquadric"});
        const Range positive = Range::positive();
        geom::CsgShape shape;
        if (kind == "sphere") {
            shape = geom::CsgSphere{r.number("radius", std::nullopt, positive)};
        } else if (kind == "box") {
            const auto s = r.numbers("size", 3, std::nullopt, positive);
            shape = geom::CsgBox{s[0] / 2, s[1] / 2, s[2] / 2};
        } else if (kind == "cylinder") {
            shape = geom::CsgCylinder{r.number("radius", std::nullopt, positive), r.number("height", std::nullopt, positive)};
        } else if (kind == "cone") {
            const double bottom = r.number("bottom_radius", std::nullopt, positive);
            const double top = r.number("top_radius", 0.0, Range::nonNegative());
            shape = geom::CsgCone{bottom, top, r.number("height", std::nullopt, positive)};
        } else if (kind == "torus") {
            const double major = r.number("major_radius", std::nullopt, positive);
            const double minor = r.number("minor_radius", std::nullopt, positive);
            if (!(minor < major)) throw SpecError{r.pathOf("minor_radius"), "must be smaller than major_radius (a ring torus)"};
            shape = geom::CsgTorus{major, minor};
        } else {
            const auto radii = r.numbers("radii", 3, std::nullopt, positive);
            const auto exponents = r.numbers("exponents", 2, std::vector<double>{1, 1}, Range{0, 2, true});
            shape = geom::CsgSuperquadric{radii[0], radii[1], radii[2], exponents[0], exponents[1]};
        }
        r.finish();
        ++m_leaves;
        return geom::CsgNode::leaf(shape, placement);
    }

    geom::CsgNodePtr meshLeaf(ObjectReader& r, const geom::Transform& placement) {
        const std::filesystem::path name = r.text("mesh");
        r.finish();
        if (name.empty()) throw SpecError{r.pathOf("mesh"), "must name a mesh file"};
        const std::filesystem::path file = name.is_absolute() ? name : m_file.parent_path() / name;
        if (!m_context.registry()) throw SpecError{r.pathOf("mesh"), "no registry to read meshes with"};
        auto mesh = m_context.registry()->readMesh(file, m_context);
        if (!mesh) throw SpecError{r.pathOf("mesh"), mesh.errorText()};
        ++m_leaves;
        return geom::CsgNode::leaf(geom::CsgMeshShape{std::make_shared<const geom::TriangleMesh>(std::move(*mesh))}, placement);
    }

    geom::CsgNodePtr sweepLeaf(ObjectReader& r, const geom::Transform& placement) {
        auto mesh = spec::sweepFromSpec(r.required("sweep"), r.pathOf("sweep"), m_file);
        r.finish();
        if (!mesh) throw Failed{mesh.diagnostics()};
        ++m_leaves;
        return geom::CsgNode::leaf(geom::CsgMeshShape{std::make_shared<const geom::TriangleMesh>(std::move(*mesh))}, placement);
    }

public:
    /// A sweep leaf that failed with diagnostics already located.
    struct Failed {
        std::vector<Diagnostic> diagnostics;
    };

private:
    const std::filesystem::path& m_file;
    plugin::Context& m_context;
    std::size_t m_leaves = 0;
};

}  // namespace

Result<CsgSpec> readCsgSpec(const nlohmann::json& json, const std::filesystem::path& file, plugin::Context& context) {
    try {
        ObjectReader r(json, "");
        if (r.has("version") && r.integer("version", 1, 1, 1000) != 1)
            throw SpecError{r.pathOf("version"), "this isolab reads CSG spec version 1"};
        CsgSpec spec;
        spec.voxelMm = r.number("voxel_mm", 0.5, Range::positive());
        spec.chordErrorFraction = r.number("chord_error_fraction", 0.1, Range{0, 1, true});
        r.has("description");
        Reader reader(file, context);
        spec.root = reader.node(r.required("root"), r.pathOf("root"), geom::Transform{});
        r.finish();
        spec.leaves = reader.leaves();
        return spec;
    } catch (const SpecError& e) {
        return Result<CsgSpec>::failure({spec::specDiagnostic(file, e)});
    } catch (const Reader::Failed& f) {
        return Result<CsgSpec>::failure(f.diagnostics);
    }
}

}  // namespace isolab::primitives
