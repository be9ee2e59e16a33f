// Implicit field functions and their combination tree (course notes 8.3.1; exercise 8.3.3.8).
#include "isolab/geom/ImplicitField.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace isolab::geom {
namespace {

bool finite(const Vec3d& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

/// Distance from p to the segment [a, b], mm.
double segmentDistance(const Vec3d& p, const Vec3d& a, const Vec3d& b) {
    const Vec3d ab = b - a;
    const double len2 = dot(ab, ab);
    const double t = len2 > 0 ? std::clamp(dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
    return norm(p - (a + ab * t));
}

/// Signed distance to an ellipsoid, positive inside, first-order approximation
/// d ≈ k0 (k0 - 1) / k1 with k0 = |p/a|, k1 = |p/a²| (exact on the surface, with the true
/// gradient direction there; I. Quilez, "Ellipsoid SDF", 2008).
double ellipsoidInsideDistance(const Vec3d& p, const Vec3d& axes) {
    const Vec3d s{p.x / axes.x, p.y / axes.y, p.z / axes.z};
    const Vec3d s2{s.x / axes.x, s.y / axes.y, s.z / axes.z};
    const double k0 = norm(s), k1 = norm(s2);
    if (k1 < 1e-300) return std::min({axes.x, axes.y, axes.z});
    return -k0 * (k0 - 1.0) / k1;
}

/// Bounds as a box around the source's skeleton, grown by `grow` (radii scaled for ellipsoids).
Bounds skeletonBox(const ImplicitSource& s, double growFactor, double growMm) {
    Bounds b;
    b.empty = false;
    switch (s.shape) {
    case SourceShape::Point:
        b.min = s.centreMm - Vec3d{1, 1, 1} * (s.radiusMm * growFactor + growMm);
        b.max = s.centreMm + Vec3d{1, 1, 1} * (s.radiusMm * growFactor + growMm);
        break;
    case SourceShape::Ellipsoid: {
        const Vec3d r = s.axesMm * growFactor + Vec3d{1, 1, 1} * growMm;
        b.min = s.centreMm - r;
        b.max = s.centreMm + r;
        break;
    }
    case SourceShape::Segment: {
        const double r = s.radiusMm * growFactor + growMm;
        for (int a = 0; a < 3; ++a) {
            b.min[a] = std::min(s.startMm[a], s.endMm[a]) - r;
            b.max[a] = std::max(s.startMm[a], s.endMm[a]) + r;
        }
        break;
    }
    }
    return b;
}

Bounds unite(const Bounds& a, const Bounds& b) {
    if (a.empty) return b;
    if (b.empty) return a;
    Bounds u;
    u.empty = false;
    for (int i = 0; i < 3; ++i) {
        u.min[i] = std::min(a.min[i], b.min[i]);
        u.max[i] = std::max(a.max[i], b.max[i]);
    }
    return u;
}

Bounds intersect(const Bounds& a, const Bounds& b) {
    if (a.empty || b.empty) return Bounds{};
    Bounds r;
    r.empty = false;
    for (int i = 0; i < 3; ++i) {
        r.min[i] = std::max(a.min[i], b.min[i]);
        r.max[i] = std::min(a.max[i], b.max[i]);
        if (r.min[i] > r.max[i]) return Bounds{};
    }
    return r;
}

/// What is wrong with a node or its subtree, or nullopt.
std::optional<std::string> validateNode(const ImplicitNode& node) {
    switch (node.op) {
    case ImplicitOp::Source:
        if (auto bad = validateSource(node.source)) return std::string(sourceShapeName(node.source.shape)) + " source: " + *bad;
        return std::nullopt;
    case ImplicitOp::External:
        if (!node.distance) return std::string("a volume leaf has no distance field");
        if (!(node.gain > 0) || !std::isfinite(node.gain)) return std::string("volume gain: must be positive");
        return std::nullopt;
    default: break;
    }
    const std::size_t needed = node.op == ImplicitOp::Difference || node.op == ImplicitOp::SmoothUnion ? 2 : 1;
    if (node.children.size() < needed)
        return std::string(implicitOpName(node.op)) + " needs " + (needed == 2 ? "two or more operands" : "an operand");
    if (node.op == ImplicitOp::SmoothUnion && (!(node.blendRadius > 0) || !std::isfinite(node.blendRadius)))
        return std::string("smooth-union blend: must be positive");
    for (const auto& c : node.children)
        if (auto bad = validateNode(c)) return bad;
    return std::nullopt;
}

/// A box outside which the node's value is < t; nullopt when no such box exists (unbounded).
/// Sets `why` for the first unbounded node. The tree is valid (validateNode).
std::optional<Bounds> nodeBounds(const ImplicitNode& node, double t, double level, std::string& why) {
    switch (node.op) {
    case ImplicitOp::Source: {
        const ImplicitSource& s = node.source;
        if (s.kernel == ImplicitKernel::Distance) {
            // value = strength (R - r) >= t  <=>  r <= R - t / strength.
            const double offsetMm = t / s.strength;
            if (s.shape == SourceShape::Ellipsoid) {
                // Conservative for the first-order distance: grow by the margin scaled by the eccentricity.
                const double minAxis = std::min({s.axesMm.x, s.axesMm.y, s.axesMm.z});
                const double maxAxis = std::max({s.axesMm.x, s.axesMm.y, s.axesMm.z});
                if (offsetMm >= minAxis) return Bounds{};
                return skeletonBox(s, 1.0, offsetMm < 0 ? -offsetMm * 2.0 * maxAxis / minAxis : 0.0);
            }
            if (offsetMm > s.radiusMm) return Bounds{};
            return skeletonBox(s, 0.0, s.radiusMm - offsetMm);
        }
        if (s.strength <= 0) {
            if (t > 0) return Bounds{};  // value <= 0 < t everywhere
            why = "a source with negative strength is >= the level everywhere when the level is <= 0";
            return std::nullopt;
        }
        if (t <= 0) {
            why = std::string(implicitKernelName(s.kernel)) + " kernels fall to 0 far away, so a level <= 0 is reached everywhere";
            return std::nullopt;
        }
        if (s.strength < t) return Bounds{};  // the profile peaks at 1
        if (s.kernel == ImplicitKernel::Blinn) {
            // strength exp(-a q^2) >= t  <=>  q <= sqrt(ln(strength / t) / a).
            const double q = std::sqrt(std::log(s.strength / t) / s.blobbiness);
            return skeletonBox(s, q, 0.0);
        }
        return skeletonBox(s, 1.0, 0.0);  // compact support q <= 1
    }
    case ImplicitOp::External: {
        // level + gain d >= t  <=>  d >= (t - level) / gain.
        const double marginMm = std::max(0.0, (level - t) / node.gain);
        return node.distance->boundsWithin(marginMm);
    }
    default: break;
    }

    const auto n = static_cast<double>(node.children.size());
    switch (node.op) {
    case ImplicitOp::Sum: {
        // sum < t wherever every term is < t / n.
        Bounds all;
        for (const auto& c : node.children) {
            auto b = nodeBounds(c, t / n, level, why);
            if (!b) return std::nullopt;
            all = unite(all, *b);
        }
        return all;
    }
    case ImplicitOp::Union: {
        Bounds all;
        for (const auto& c : node.children) {
            auto b = nodeBounds(c, t, level, why);
            if (!b) return std::nullopt;
            all = unite(all, *b);
        }
        return all;
    }
    case ImplicitOp::Intersection: {
        std::optional<Bounds> all;
        std::string childWhy;
        for (const auto& c : node.children) {
            auto b = nodeBounds(c, t, level, childWhy);
            if (!b) continue;  // an unbounded operand does not bound the intersection, the others do
            all = all ? intersect(*all, *b) : *b;
        }
        if (!all) why = childWhy;
        return all;
    }
    case ImplicitOp::Difference: {
        // min(a, 2T - b, ...) < t wherever a < t.
        return nodeBounds(node.children.front(), t, level, why);
    }
    case ImplicitOp::SmoothUnion: {
        // Each fold adds at most k/4 to the maximum of its operands.
        const double lowered = t - (n - 1) * node.blendRadius / 4;
        Bounds all;
        for (const auto& c : node.children) {
            auto b = nodeBounds(c, lowered, level, why);
            if (!b) {
                if (why.find("level <= 0") != std::string::npos)
                    why = "the smooth-union blend is too wide for the level (keep blend < 4 x level with bounded kernels)";
                return std::nullopt;
            }
            all = unite(all, *b);
        }
        return all;
    }
    default: break;
    }
    ISOLAB_CHECK(false);
    return std::nullopt;
}

double nodeValue(const ImplicitNode& node, const Vec3d& p, double level) {
    switch (node.op) {
    case ImplicitOp::Source: return node.source.value(p);
    case ImplicitOp::External: return level + node.gain * node.distance->insideDistanceMm(p);
    case ImplicitOp::Sum: {
        double s = 0;
        for (const auto& c : node.children) s += nodeValue(c, p, level);
        return s;
    }
    case ImplicitOp::Union: {
        double m = -std::numeric_limits<double>::infinity();
        for (const auto& c : node.children) m = std::max(m, nodeValue(c, p, level));
        return m;
    }
    case ImplicitOp::Intersection: {
        double m = std::numeric_limits<double>::infinity();
        for (const auto& c : node.children) m = std::min(m, nodeValue(c, p, level));
        return m;
    }
    case ImplicitOp::Difference: {
        double m = nodeValue(node.children.front(), p, level);
        for (std::size_t i = 1; i < node.children.size(); ++i) m = std::min(m, 2 * level - nodeValue(node.children[i], p, level));
        return m;
    }
    case ImplicitOp::SmoothUnion: {
        double m = nodeValue(node.children.front(), p, level);
        for (std::size_t i = 1; i < node.children.size(); ++i) m = smoothMax(m, nodeValue(node.children[i], p, level), node.blendRadius);
        return m;
    }
    }
    ISOLAB_CHECK(false);
    return 0;
}

}  // namespace

const char* implicitKernelName(ImplicitKernel kernel) {
    switch (kernel) {
    case ImplicitKernel::Blinn: return "blinn";
    case ImplicitKernel::Wyvill: return "wyvill";
    case ImplicitKernel::Metaball: return "metaball";
    case ImplicitKernel::Distance: return "distance";
    }
    return "?";
}

std::optional<ImplicitKernel> implicitKernelFromName(std::string_view name) {
    for (auto k : {ImplicitKernel::Blinn, ImplicitKernel::Wyvill, ImplicitKernel::Metaball, ImplicitKernel::Distance})
        if (name == implicitKernelName(k)) return k;
    return std::nullopt;
}

const char* sourceShapeName(SourceShape shape) {
    switch (shape) {
    case SourceShape::Point: return "point";
    case SourceShape::Ellipsoid: return "ellipsoid";
    case SourceShape::Segment: return "segment";
    }
    return "?";
}

const char* implicitOpName(ImplicitOp op) {
    switch (op) {
    case ImplicitOp::Source: return "source";
    case ImplicitOp::External: return "volume";
    case ImplicitOp::Sum: return "sum";
    case ImplicitOp::Union: return "union";
    case ImplicitOp::Intersection: return "intersection";
    case ImplicitOp::Difference: return "difference";
    case ImplicitOp::SmoothUnion: return "smooth-union";
    }
    return "?";
}

double kernelProfile(ImplicitKernel kernel, double q, double blobbiness) {
    const double q2 = q * q;
    switch (kernel) {
    case ImplicitKernel::Blinn: return std::exp(-blobbiness * q2);
    case ImplicitKernel::Wyvill: {
        if (q >= 1) return 0;
        const double q4 = q2 * q2;
        return 1.0 - (4.0 / 9.0) * q4 * q2 + (17.0 / 9.0) * q4 - (22.0 / 9.0) * q2;
    }
    case ImplicitKernel::Metaball:
        if (q <= 1.0 / 3.0) return 1.0 - 3.0 * q2;
        if (q < 1) return 1.5 * (1.0 - q) * (1.0 - q);
        return 0;
    case ImplicitKernel::Distance: break;
    }
    ISOLAB_CHECK(kernel != ImplicitKernel::Distance);
    return 0;
}

double ImplicitSource::value(const Vec3d& p) const {
    if (kernel == ImplicitKernel::Distance) {
        switch (shape) {
        case SourceShape::Point: return strength * (radiusMm - norm(p - centreMm));
        case SourceShape::Segment: return strength * (radiusMm - segmentDistance(p, startMm, endMm));
        case SourceShape::Ellipsoid: return strength * ellipsoidInsideDistance(p - centreMm, axesMm);
        }
    }
    double q = 0;
    switch (shape) {
    case SourceShape::Point: q = norm(p - centreMm) / radiusMm; break;
    case SourceShape::Segment: q = segmentDistance(p, startMm, endMm) / radiusMm; break;
    case SourceShape::Ellipsoid: {
        const Vec3d d = p - centreMm;
        q = norm(Vec3d{d.x / axesMm.x, d.y / axesMm.y, d.z / axesMm.z});
        break;
    }
    }
    return strength * kernelProfile(kernel, q, blobbiness);
}

std::optional<std::string> validateSource(const ImplicitSource& s) {
    if (s.shape == SourceShape::Ellipsoid) {
        if (!finite(s.centreMm)) return "centre: must be finite";
        if (!finite(s.axesMm) || !(s.axesMm.x > 0 && s.axesMm.y > 0 && s.axesMm.z > 0)) return "axes: must be positive";
    } else {
        if (s.shape == SourceShape::Point && !finite(s.centreMm)) return "centre: must be finite";
        if (s.shape == SourceShape::Segment && (!finite(s.startMm) || !finite(s.endMm))) return "endpoints: must be finite";
        if (!std::isfinite(s.radiusMm) || !(s.radiusMm > 0)) return "radius: must be positive";
    }
    if (!std::isfinite(s.strength) || s.strength == 0) return "strength: must be a non-zero number";
    if (s.kernel == ImplicitKernel::Distance && s.strength < 0) return "strength: must be positive for the distance kernel";
    if (!std::isfinite(s.blobbiness) || !(s.blobbiness > 0)) return "blobbiness: must be positive";
    return std::nullopt;
}

ImplicitNode ImplicitNode::leaf(ImplicitSource source) {
    ImplicitNode n;
    n.op = ImplicitOp::Source;
    n.source = source;
    return n;
}

ImplicitNode ImplicitNode::external(std::shared_ptr<const DistanceFunction> distance, double gain) {
    ImplicitNode n;
    n.op = ImplicitOp::External;
    n.distance = std::move(distance);
    n.gain = gain;
    return n;
}

ImplicitNode ImplicitNode::combine(ImplicitOp op, std::vector<ImplicitNode> children, double blendRadius) {
    ISOLAB_CHECK(op != ImplicitOp::Source && op != ImplicitOp::External);
    ImplicitNode n;
    n.op = op;
    n.children = std::move(children);
    n.blendRadius = blendRadius;
    return n;
}

double smoothMax(double a, double b, double k) {
    const double h = std::max(k - std::abs(a - b), 0.0) / k;
    return std::max(a, b) + k * h * h * 0.25;
}

double ImplicitField::value(const Vec3d& p) const { return nodeValue(m_root, p, m_level); }

Result<Bounds> ImplicitField::bounds() const {
    if (!std::isfinite(m_level)) return Result<Bounds>::failure("the level is not a finite number");
    if (auto bad = validateNode(m_root)) return Result<Bounds>::failure("invalid field: " + *bad);
    std::string why;
    auto b = nodeBounds(m_root, m_level, m_level, why);
    if (!b) return Result<Bounds>::failure("the field has no bounded surface: " + (why.empty() ? std::string("unbounded") : why));
    if (b->empty) return Result<Bounds>::failure("the field never reaches the level: the surface is empty");
    return *b;
}

}  // namespace isolab::geom
