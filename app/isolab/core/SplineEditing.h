#pragma once
/// @file SplineEditing.h
/// @brief What the "Spline" dock (docks/SplineEditor.h) does to a curve or surface node, Qt-free:
/// its control net as the editor shows it, the overlay drawn over it in the 3-D view (control
/// polygon or net, knot points, curvature comb), moving control points with the continuity kept at
/// joins (course notes 5.2), and the edit as one undoable command checked before it is applied.
///
/// A join is where two polynomial pieces meet with only C0 by construction: an interior knot of
/// multiplicity equal to the degree (every segment end of a piecewise Bezier curve, and the wrap
/// point of a closed one). At the knot t_k (its run starting at index k, degree p) the curve passes
/// through P_j, j = k − 1, and its one-sided derivatives are, in Cartesian points with weights w,
///   C'(t−) = p (w_{j−1} / w_j) (P_j − P_{j−1}) / (t_{j+p} − t_j),
///   C'(t+) = p (w_{j+1} / w_j) (P_{j+1} − P_j) / (t_{j+p+1} − t_{j+1})
/// (the Bezier end derivative n (w_{n−1}/w_n)(P_n − P_{n−1}) over the knot span). C1 makes them
/// equal, G1 parallel and the same way. Surfaces: the same along every row (u) and column (v).

#include <array>
#include <cstddef>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "isolab/geom/Point3.h"
#include "isolab/geom/Result.h"
#include "isolab/geom/Transform.h"
#include "isolab/plugin/Command.h"
#include "isolab/plugin/Scene.h"
#include "isolab/plugin/SceneQuery.h"

namespace isolab::app::splines {

/// What a moved control point does to its neighbours across a join.
enum class JoinRule {
    Free,  ///< only the join point drags its two handles along (C0 always holds)
    G1,    ///< the handle opposite the moved one turns to keep the tangent direction (its length kept)
    C1,    ///< the opposite handle moves so that the one-sided derivatives are equal
};
const char* joinRuleName(JoinRule rule);

/// One join: the join point and the handles either side, as indices into the node's "points"
/// (control point list), and the knot spans of the formula above.
struct Join {
    std::size_t before = 0, at = 0, after = 0;
    double spanBefore = 1, spanAfter = 1;  ///< t_{j+p} − t_j and t_{j+p+1} − t_{j+1}
    double knot = 0;                       ///< the parameter of the join
    int degree = 1;
};

/// A curve or surface node's control net.
struct ControlNet {
    plugin::NodeId node = plugin::kNoNode;
    std::string type;  ///< "curve" or "surface"
    std::string kind;  ///< polyline, bezier, bspline, nurbs
    bool closed = false;
    int countU = 0, countV = 1;  ///< a curve: countU points
    std::vector<geom::Point3> points;  ///< the node's "points", node coordinates
    std::vector<double> weights;       ///< one per point (1 where the kind has no weights)
    geom::Transform worldFromNode;
    plugin::CurveDesc curve;      ///< type "curve", node coordinates
    plugin::SurfaceDesc surface;  ///< type "surface", node coordinates
    std::vector<Join> joins;      ///< curves: along the curve; surfaces: along every row and column

    bool isCurve() const { return type == "curve"; }
    bool rational() const { return kind == "nurbs"; }
    geom::Point3 worldPoint(std::size_t i) const { return worldFromNode(points[i]); }
};

/// The control net of curve or surface node @p id; fails for another node type or, naming the
/// field, for a node curveFromNode / surfaceFromNode refuses.
Result<ControlNet> controlNet(const plugin::Scene& scene, plugin::NodeId id);
/// The same for a node placed by @p worldFromNode (a copy being edited).
Result<ControlNet> controlNet(const plugin::Node& node, const geom::Transform& worldFromNode);

/// What the 3-D view draws over a curve or surface being edited, in scene (world) coordinates.
struct EditOverlay {
    std::vector<std::vector<geom::Point3>> polygon;  ///< the control polygon, or the net's rows and columns
    std::vector<geom::Point3> controlPoints;         ///< the node's points, in order
    int selected = -1;                               ///< index into controlPoints, -1: none
    std::vector<geom::Point3> knotPoints;            ///< C(t) at the distinct knots; S(u_i, v_j) on surfaces
    std::vector<geom::Point3> joinPoints;            ///< the join points (subset of controlPoints)
    std::vector<std::array<geom::Point3, 2>> comb;   ///< curvature comb teeth: C(t) to C(t) − s κ(t) N(t)
    std::vector<geom::Point3> combOutline;           ///< the teeth's tips joined
    /// Lines drawn in the highlight colour (a subdivision cage's creases).
    std::vector<std::vector<geom::Point3>> highlighted;
    /// Whether a press on a control point drags it (a spline's) or only picks it (a cage's corners).
    bool dragPoints = true;
    /// Whether a press near a line of @c polygon picks it (a cage's edges, for creases).
    bool pickLines = false;
    bool empty() const { return controlPoints.empty(); }
};
struct OverlayOptions {
    bool polygon = true;
    bool knots = true;
    bool comb = false;
    int combSamplesPerSpan = 12;
    /// The longest tooth as a fraction of the net's bounding-box diagonal.
    double combScale = 0.25;
};
EditOverlay editOverlay(const ControlNet& net, const OverlayOptions& options, int selected = -1);

/// The node's control points after point @p index moves to @p local (node coordinates; a drag in
/// the view maps scene to node coordinates by worldFromNode's inverse): the handles of a join
/// point move with it; a moved handle makes the opposite handle follow @p rule.
std::vector<geom::Point3> movedPoints(const ControlNet& net, std::size_t index, const geom::Point3& local, JoinRule rule);

/// The control points with every join made @p rule (G1 or C1) by moving the handle after each
/// join (for the wrap join of a closed curve, point 1). Free: the points as they are.
std::vector<geom::Point3> enforcedJoins(const ControlNet& net, JoinRule rule);

/// How the curve meets itself at each join: C1, G1 or C0, from the one-sided derivatives above
/// (relative tolerance @p tolerance).
std::vector<JoinRule> joinContinuity(const ControlNet& net, double tolerance = 1e-9);

/// One edit of the node's properties ("points", "weights", "knots", "degree"...) as one undoable
/// command named @p text: checked first on a copy of the node (curveFromNode / surfaceFromNode),
/// failing with their message (which names the field) so that nothing changes.
Result<std::unique_ptr<plugin::Command>> editCommand(const plugin::Scene& scene, plugin::NodeId id,
                                                     const std::map<std::string, plugin::Value>& changes, const std::string& text);

/// A copy of the node with @p changes applied (for previews), or the check's failure.
Result<plugin::Node> editedNode(const plugin::Scene& scene, plugin::NodeId id, const std::map<std::string, plugin::Value>& changes);

/// The properties that make the node hold @p net's curve or surface as NURBS (kind nurbs, its
/// knots and weights in full, a curve's "closed" false): the shape unchanged, weights editable.
std::map<std::string, plugin::Value> rationalProperties(const ControlNet& net);
/// The properties after inserting knot @p t once (along v for surfaces when @p alongV), or
/// raising the degree by one: the shape unchanged (geom::insertKnot, elevateDegree).
Result<std::map<std::string, plugin::Value>> insertedKnotProperties(const ControlNet& net, bool alongV, double t);
Result<std::map<std::string, plugin::Value>> elevatedDegreeProperties(const ControlNet& net, bool alongV);

/// The flat "points" value of @p points.
std::vector<double> pointsValue(const std::vector<geom::Point3>& points);

}  // namespace isolab::app::splines
