#pragma once
/// @file CsgTree.h
/// @brief The CSG tree of course notes 8.2: leaves are primitives placed by a transform, inner
/// nodes combine two children by union, intersection or difference. The ray tracer renders it
/// exactly (ray intervals per leaf, combined by the operations); meshFromCsgTree converts it to
/// polygons through level sets (MeshCsg.h). Nodes are immutable and shared (std::shared_ptr to
/// const), so a scene can keep old trees for undo at no copying cost.

#include <memory>
#include <variant>

#include "isolab/geom/MeshCsg.h"
#include "isolab/geom/Result.h"
#include "isolab/geom/Transform.h"
#include "isolab/geom/TriangleMesh.h"

namespace isolab::geom {

/// Analytic primitives in object coordinates (mm), as in Primitives.h and the ray tracer.
struct CsgSphere { double radius = 1; };                                   ///< about the origin
struct CsgBox { double halfX = 0.5, halfY = 0.5, halfZ = 0.5; };           ///< centred on the origin
struct CsgCylinder { double radius = 1, height = 1; };                     ///< about +z, z in [0, height], capped
struct CsgCone { double bottomRadius = 1, topRadius = 0, height = 1; };    ///< about +z, capped
struct CsgTorus { double majorRadius = 1, minorRadius = 0.25; };           ///< about +z
struct CsgSuperquadric {
    double radiusX = 1, radiusY = 1, radiusZ = 1, northSouthExponent = 1, eastWestExponent = 1;
};
/// A closed mesh leaf (no exact ray intersection: the ray tracer intersects its triangles).
struct CsgMeshShape { std::shared_ptr<const TriangleMesh> mesh; };

using CsgShape = std::variant<CsgSphere, CsgBox, CsgCylinder, CsgCone, CsgTorus, CsgSuperquadric, CsgMeshShape>;

class CsgNode;
using CsgNodePtr = std::shared_ptr<const CsgNode>;

/// A leaf: a shape and where it sits (worldFromObject; normals follow by the inverse transpose).
struct CsgLeaf {
    CsgShape shape;
    Transform worldFromObject;
};

/// An inner node: left ∘ right.
struct CsgOperationNode {
    CsgOperation operation = CsgOperation::Union;
    CsgNodePtr left, right;
};

class CsgNode {
public:
    static CsgNodePtr leaf(CsgShape shape, const Transform& worldFromObject = {}) {
        return std::make_shared<const CsgNode>(CsgLeaf{std::move(shape), worldFromObject});
    }
    /// left ∘ right; both must be non-null (contract).
    static CsgNodePtr combine(CsgOperation operation, CsgNodePtr left, CsgNodePtr right) {
        ISOLAB_CHECK(left && right);
        return std::make_shared<const CsgNode>(CsgOperationNode{operation, std::move(left), std::move(right)});
    }

    explicit CsgNode(CsgLeaf leafNode) : m_node(std::move(leafNode)) {}
    explicit CsgNode(CsgOperationNode operationNode) : m_node(std::move(operationNode)) {}

    bool isLeaf() const { return std::holds_alternative<CsgLeaf>(m_node); }
    const CsgLeaf* asLeaf() const { return std::get_if<CsgLeaf>(&m_node); }
    const CsgOperationNode* asOperation() const { return std::get_if<CsgOperationNode>(&m_node); }
    /// Leaves in the subtree.
    std::size_t leafCount() const {
        if (const auto* op = asOperation()) return op->left->leafCount() + op->right->leafCount();
        return 1;
    }

private:
    std::variant<CsgLeaf, CsgOperationNode> m_node;
};

/// How leaves are tessellated before they become level sets: segments around curved primitives are
/// chosen so the chord error (sagitta) stays below @c chordErrorFraction of a voxel.
struct CsgTreeOptions {
    CsgOptions csg;
    double chordErrorFraction = 0.1;
};

/// The tree as one mesh: every leaf tessellated (Primitives.h) and converted to a level set, the
/// grids combined bottom-up, one volumeToMesh at the root. Mesh leaves are checked with checkSolid;
/// failures name the leaf ("leaf 2 (mesh) face 7: ...").
Result<CsgMesh> meshFromCsgTree(const CsgNode& root, const CsgTreeOptions& options = {});

/// The tessellation of one leaf (in world coordinates) used by meshFromCsgTree; @p chordErrorMm
/// bounds the distance between the polygons and the exact surface.
TriangleMesh tessellateLeaf(const CsgLeaf& leaf, double chordErrorMm);

}  // namespace isolab::geom
