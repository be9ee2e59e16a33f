// A NURBS surface intersected exactly: Bezier patches, a BVH of nearly bilinear sub-patches and
// Newton's method on the ray's two planes (see NurbsShape.h).
#include "NurbsShape.h"

#include <algorithm>
#include <cmath>

#include "isolab/geom/NurbsSurfaceOps.h"

namespace isolab::raytracer {

using geom::HomogeneousPoint;

namespace {

constexpr int kMaxNewtonIterations = 16;
/// Newton's iterates may leave their leaf by this many leaf sizes (then the start failed), and
/// the patch square by kPatchSlack (the polynomials extrapolate; the weight stays positive there
/// for any sensible net, and is checked).
constexpr double kLeafReach = 1.5;
constexpr double kPatchSlack = 0.05;
/// A root belongs to its patch when it lies in [0, 1]² within this (the neighbour finds it else).
constexpr double kDomainSlack = 1e-9;
/// Roots of intersectAll closer than this many tolerances along the ray are one crossing (a root
/// on a seam or patch boundary is found from both sides).
constexpr double kSameRoot = 1e4;

/// A point of a net projected onto the ray's two planes (a polynomial Bezier patch in 2-D).
struct PlanePoint {
    double a, b;  // no initialisers: the refinement's stack buffers are not zeroed per ray
    PlanePoint operator+(const PlanePoint& o) const { return {a + o.a, b + o.b}; }
    PlanePoint operator*(double s) const { return {a * s, b * s}; }
};

/// A net of (p + 1) x (q + 1) points, (i, j) at i * (q + 1) + j, split at the middle of u (across
/// the rows i) or of v into @p low and @p high (de Casteljau at 1/2: the left edge of the
/// triangle is the low half, the right edge the high one).
template <class T>
void splitNet(const T* net, int p, int q, bool alongU, T* low, T* high) {
    const int n = alongU ? p : q, lines = alongU ? q + 1 : p + 1;
    auto at = [&](int line, int k) { return static_cast<std::size_t>(alongU ? k * (q + 1) + line : line * (q + 1) + k); };
    T work[kMaxPatchDegree + 1]{};  // (zeroed: 33 points, and GCC cannot see that work[0..n] is set first)
    for (int line = 0; line < lines; ++line) {
        for (int k = 0; k <= n; ++k) work[k] = net[at(line, k)];
        low[at(line, 0)] = work[0];
        high[at(line, n)] = work[n];
        for (int r = 1; r <= n; ++r) {
            for (int k = 0; k <= n - r; ++k) work[k] = (work[k] + work[k + 1]) * 0.5;
            low[at(line, r)] = work[0];
            high[at(line, n - r)] = work[n - r];
        }
    }
}

/// The four quarters of a net: (low u, low v), (low u, high v), (high u, low v), (high u, high v);
/// @p half holds two nets of scratch.
template <class T>
void quarterNet(const T* net, int p, int q, T* half, T* const quarters[4]) {
    const std::size_t n = static_cast<std::size_t>((p + 1) * (q + 1));
    splitNet(net, p, q, true, half, half + n);
    splitNet(half, p, q, false, quarters[0], quarters[1]);
    splitNet(half + n, p, q, false, quarters[2], quarters[3]);
}

/// The box of the projected net and how far its points stray from the bilinear interpolation of
/// its corners, as a fraction of the box's diagonal.
double boxAndFlatness(const std::vector<HomogeneousPoint>& net, int p, int q, Aabb& box) {
    box = {};
    for (const HomogeneousPoint& h : net) box.extend(h.projected());
    const double diagonal = length(box.max - box.min);
    if (!(diagonal > 0)) return 0;
    auto point = [&](int i, int j) { return net[static_cast<std::size_t>(i * (q + 1) + j)].projected(); };
    const Point3 c00 = point(0, 0), c01 = point(0, q), c10 = point(p, 0), c11 = point(p, q);
    double worst = 0;
    for (int i = 0; i <= p; ++i)
        for (int j = 0; j <= q; ++j) {
            const double s = static_cast<double>(i) / p, r = static_cast<double>(j) / q;
            const Point3 bilinear = lerp(lerp(c00, c01, r), lerp(c10, c11, r), s);
            worst = std::max(worst, length(point(i, j) - bilinear));
        }
    return worst / diagonal;
}

}  // namespace

/// The ray as two planes through it: unit normals perpendicular to D and to each other.
struct NurbsShape::RayPlanes {
    Point3 origin;
    Vector3 direction, n1, n2;
    double inverseLengthSquared = 0;

    explicit RayPlanes(const Ray& ray) : origin(ray.origin), direction(ray.direction) {
        const double l2 = lengthSquared(direction);
        inverseLengthSquared = l2 > 0 ? 1 / l2 : 0;
        n1 = geom::normalized(geom::anyPerpendicular(direction));
        n2 = geom::normalized(cross(direction, n1));
    }
    double parameterOf(const Point3& p) const { return dot(p - origin, direction) * inverseLengthSquared; }
};

Result<std::shared_ptr<const NurbsShape>> NurbsShape::create(const geom::NurbsSurface& surface, const std::string& location,
                                                                 const NurbsShapeOptions& options) {
    using R = Result<std::shared_ptr<const NurbsShape>>;
    auto evaluator = geom::SurfaceEvaluator::create(surface, location);
    if (!evaluator) return R::failureFrom(evaluator);
    if (surface.degreeU > kMaxPatchDegree || surface.degreeV > kMaxPatchDegree)
        return R::failure("the ray tracer intersects surfaces of degree up to " + std::to_string(kMaxPatchDegree) + " in each direction", location);
    auto bezier = geom::decomposeBezierPatches(surface);
    if (!bezier) return R::failureFrom(bezier);
    std::shared_ptr<NurbsShape> shape(new NurbsShape(std::move(*evaluator)));
    std::vector<Aabb> boxes;
    std::vector<Leaf> leaves;
    for (int a = 0; a < bezier->spansU; ++a)
        for (int b = 0; b < bezier->spansV; ++b)
            shape->addPatch(bezier->patch(a, b), bezier->breaksU[static_cast<std::size_t>(a)], bezier->breaksU[static_cast<std::size_t>(a) + 1],
                            bezier->breaksV[static_cast<std::size_t>(b)], bezier->breaksV[static_cast<std::size_t>(b) + 1], options, boxes, leaves);
    for (const Aabb& b : boxes) shape->m_bounds.extend(b);
    shape->m_bvh.build(boxes, 2);
    shape->m_leaves.reserve(leaves.size());
    for (std::uint32_t i : shape->m_bvh.primitives()) shape->m_leaves.push_back(leaves[i]);
    const Aabb& b = shape->m_bounds;
    double largest = 0;
    for (int k = 0; k < 3; ++k) largest = std::max({largest, std::abs(b.min[k]), std::abs(b.max[k])});
    shape->m_scale = std::max({length(b.max - b.min), largest, std::numeric_limits<double>::min()});
    shape->m_tolerance = kNewtonTolerance * shape->m_scale;
    return std::shared_ptr<const NurbsShape>(std::move(shape));
}

void NurbsShape::addPatch(const geom::NurbsSurface& bezier, double u0, double u1, double v0, double v1, const NurbsShapeOptions& options,
                          std::vector<Aabb>& boxes, std::vector<Leaf>& leaves) {
    Patch patch;
    patch.firstPoint = static_cast<std::uint32_t>(m_net.size());
    patch.degreeU = bezier.degreeU;
    patch.degreeV = bezier.degreeV;
    patch.evaluate = patchEvaluator(patch.degreeU, patch.degreeV);
    patch.u0 = u0;
    patch.u1 = u1;
    patch.v0 = v0;
    patch.v1 = v1;
    const int p = patch.degreeU, q = patch.degreeV;
    std::vector<HomogeneousPoint> net;
    for (int i = 0; i <= p; ++i)
        for (int j = 0; j <= q; ++j) net.push_back(HomogeneousPoint::weighted(bezier.point(i, j), bezier.weight(i, j)));
    m_net.insert(m_net.end(), net.begin(), net.end());
    const auto index = static_cast<std::uint32_t>(m_patches.size());
    m_patches.push_back(patch);

    // Subdivide in both directions until nearly bilinear: Newton from the centre then converges
    // for every ray that crosses the sub-patch away from its silhouette.
    struct Pending {
        std::vector<HomogeneousPoint> net;
        Rect rect;
        int depth;
    };
    const std::size_t n = net.size();
    std::vector<Pending> stack;
    stack.push_back({std::move(net), Rect{}, 0});
    std::vector<HomogeneousPoint> half(2 * n);
    while (!stack.empty()) {
        Pending cur = std::move(stack.back());
        stack.pop_back();
        Aabb box;
        const double flatness = boxAndFlatness(cur.net, p, q, box);
        if (cur.depth >= options.maxDepth || (cur.depth >= options.minDepth && flatness <= options.flatness)) {
            boxes.push_back(box);
            leaves.push_back({index, static_cast<std::uint32_t>(m_leafNets.size()), cur.rect});
            m_leafNets.insert(m_leafNets.end(), cur.net.begin(), cur.net.end());
            continue;
        }
        const Rect& r = cur.rect;
        const double um = 0.5 * (r.u0 + r.u1), vm = 0.5 * (r.v0 + r.v1);
        const Rect rects[4] = {{r.u0, um, r.v0, vm}, {r.u0, um, vm, r.v1}, {um, r.u1, r.v0, vm}, {um, r.u1, vm, r.v1}};
        std::vector<HomogeneousPoint> quarters[4];
        HomogeneousPoint* out[4];
        for (int k = 0; k < 4; ++k) {
            quarters[k].resize(n);
            out[k] = quarters[k].data();
        }
        quarterNet(cur.net.data(), p, q, half.data(), out);
        for (int k = 0; k < 4; ++k) stack.push_back({std::move(quarters[k]), rects[k], cur.depth + 1});
    }
}

namespace {

/// One Newton step on the ray's planes from @p s; false where the Jacobian is singular. Sets the
/// larger plane residual at @p s.
template <class Planes>
bool newtonStep(const Planes& planes, const PatchSample& s, double& u, double& v, double& residual) {
    const Vector3 offset = s.point - planes.origin;
    const double f1 = dot(planes.n1, offset), f2 = dot(planes.n2, offset);
    residual = std::max(std::abs(f1), std::abs(f2));
    const double j11 = dot(planes.n1, s.du), j12 = dot(planes.n1, s.dv);
    const double j21 = dot(planes.n2, s.du), j22 = dot(planes.n2, s.dv);
    const double det = j11 * j22 - j12 * j21;
    if (!(std::abs(det) > 0)) return false;
    u += (j12 * f2 - j22 * f1) / det;
    v += (j21 * f1 - j11 * f2) / det;
    return true;
}

}  // namespace

bool NurbsShape::newton(std::uint32_t patchIndex, const Rect& rect, const RayPlanes& planes, Root& root) const {
    const Patch& patch = m_patches[patchIndex];
    const double reachU = kLeafReach * (rect.u1 - rect.u0), reachV = kLeafReach * (rect.v1 - rect.v0);
    const double uLo = std::max(-kPatchSlack, rect.u0 - reachU), uHi = std::min(1 + kPatchSlack, rect.u1 + reachU);
    const double vLo = std::max(-kPatchSlack, rect.v0 - reachV), vHi = std::min(1 + kPatchSlack, rect.v1 + reachV);
    double u = 0.5 * (rect.u0 + rect.u1), v = 0.5 * (rect.v0 + rect.v1);
    for (int iteration = 0; iteration < kMaxNewtonIterations; ++iteration) {
        const PatchSample s = evaluate(patch, u, v);
        if (!(s.w > 0)) return false;
        const double uAt = u, vAt = v;
        double residual = 0;
        const bool stepped = newtonStep(planes, s, u, v, residual);
        if (residual <= m_tolerance) {
            root.u = uAt;
            root.v = vAt;
            root.sample = s;
            root.patch = patchIndex;
            root.t = planes.parameterOf(s.point);
            return true;
        }
        if (!stepped || !(u >= uLo && u <= uHi && v >= vLo && v <= vHi)) return false;  // also NaN
    }
    return false;
}

void NurbsShape::polish(Root& root, const RayPlanes& planes) const {
    // Newton converges quadratically: a step from a residual below the tolerance lands at the
    // rounding level; keep the better of the two.
    const Patch& patch = m_patches[root.patch];
    double u = root.u, v = root.v, before = 0, after = 0;
    if (!newtonStep(planes, root.sample, u, v, before)) return;
    const PatchSample s = evaluate(patch, u, v);
    double uu = u, vv = v;
    if (!(s.w > 0)) return;
    newtonStep(planes, s, uu, vv, after);
    if (!(after < before)) return;
    root.u = u;
    root.v = v;
    root.sample = s;
    root.t = planes.parameterOf(s.point);
}

namespace {

thread_local std::uint64_t t_refinements = 0;

/// Whether the box of a projected net contains the origin (the patch may then have a zero).
bool mayVanish(const PlanePoint* net, std::size_t n) {
    bool aNeg = false, aPos = false, bNeg = false, bPos = false;
    for (std::size_t k = 0; k < n; ++k) {
        aNeg |= net[k].a <= 0;
        aPos |= net[k].a >= 0;
        bNeg |= net[k].b <= 0;
        bPos |= net[k].b >= 0;
    }
    return aNeg && aPos && bNeg && bPos;
}

}  // namespace

std::uint64_t NurbsShape::refinements() { return t_refinements; }

template <class Accept>
void NurbsShape::solveLeaf(const Leaf& leaf, const RayPlanes& planes, Root& root, Accept&& accept) const {
    // Newton converges to the root nearest its start: a nearly flat leaf holds at most that one
    // (or it lies beside the leaf, whose neighbour holds it), wanted or not (behind tMin, beyond
    // the nearest hit so far), and there is nothing more to find here.
    if (newton(leaf.patch, leaf.rect, planes, root)) {
        accept(root);
        return;
    }
    refineLeaf(leaf, planes, root, accept);
}

template <class Accept>
void NurbsShape::refineLeaf(const Leaf& leaf, const RayPlanes& planes, Root& root, Accept& accept) const {
    const Patch& patch = m_patches[leaf.patch];
    const int p = patch.degreeU, q = patch.degreeV;
    const auto n = static_cast<std::size_t>((p + 1) * (q + 1));
    // A depth-first stack of nets: each expansion replaces one entry by four, so it never holds
    // more than 3 per level plus one; two more nets of scratch.
    constexpr std::size_t kSmallNet = 16, kEntries = 3 * kMaxRefineDepth + 4, kNets = kEntries + 2;
    PlanePoint small[kSmallNet * kNets];
    thread_local std::vector<PlanePoint> large;
    PlanePoint* buffer = small;
    if (n > kSmallNet) {
        if (large.size() < n * kNets) large.resize(n * kNets);
        buffer = large.data();
    }
    struct Entry {  // trivially constructible, as PlanePoint
        double u0, u1, v0, v1;
        int depth;
        Rect rect() const { return {u0, u1, v0, v1}; }
    };
    Entry entries[kEntries];
    const auto net = [&](std::size_t slot) { return buffer + slot * n; };
    // The leaf's net projected: w (N·(P − O)) = N·(P_w) − w N·O in homogeneous coordinates.
    const HomogeneousPoint* source = m_leafNets.data() + leaf.firstPoint;
    const double o1 = dot(planes.n1, planes.origin.fromOrigin()), o2 = dot(planes.n2, planes.origin.fromOrigin());
    for (std::size_t k = 0; k < n; ++k) {
        const HomogeneousPoint& h = source[k];
        net(0)[k] = {planes.n1.x * h.x + planes.n1.y * h.y + planes.n1.z * h.z - h.w * o1, planes.n2.x * h.x + planes.n2.y * h.y + planes.n2.z * h.z - h.w * o2};
    }
    if (!mayVanish(net(0), n)) return;
    ++t_refinements;
    entries[0] = {leaf.rect.u0, leaf.rect.u1, leaf.rect.v0, leaf.rect.v1, 0};
    std::size_t top = 1;
    while (top > 0) {
        const Entry e = entries[--top];
        const Rect r = e.rect();
        // The leaf itself was tried from its centre already.
        if (e.depth > 0 && newton(leaf.patch, r, planes, root)) {
            accept(root);
            continue;
        }
        if (e.depth >= kMaxRefineDepth) continue;
        const double um = 0.5 * (r.u0 + r.u1), vm = 0.5 * (r.v0 + r.v1);
        const Rect rects[4] = {{r.u0, um, r.v0, vm}, {r.u0, um, vm, r.v1}, {um, r.u1, r.v0, vm}, {um, r.u1, vm, r.v1}};
        // The quarters go to the slots top .. top + 3 (quarterNet reads this entry's net, in slot
        // top, before it writes them); those whose box holds the origin are kept, packed down.
        PlanePoint* quarters[4] = {net(top), net(top + 1), net(top + 2), net(top + 3)};
        quarterNet(net(top), p, q, net(kEntries), quarters);
        for (int k = 0; k < 4; ++k) {
            if (!mayVanish(quarters[k], n)) continue;
            if (quarters[k] != net(top)) std::copy(quarters[k], quarters[k] + n, net(top));
            entries[top++] = {rects[k].u0, rects[k].u1, rects[k].v0, rects[k].v1, e.depth + 1};
        }
    }
}

Normal3 NurbsShape::normalAt(const Root& root) const {
    const Vector3 c = cross(root.sample.du, root.sample.dv);
    const double scale = lengthSquared(root.sample.du) + lengthSquared(root.sample.dv);
    const double len = length(c);
    // Away from a collapsed row Su × Sv is accurate; at a pole (|Su| or |Sv| -> 0) take the
    // evaluator's limit from inside the domain.
    if (len > 1e-6 * scale && std::isfinite(len)) return Normal3{c.x / len, c.y / len, c.z / len};
    const Patch& patch = m_patches[root.patch];
    const double u = std::clamp(root.u, 0.0, 1.0), v = std::clamp(root.v, 0.0, 1.0);
    const Vector3 n = m_evaluator.normal(patch.u0 + (patch.u1 - patch.u0) * u, patch.v0 + (patch.v1 - patch.v0) * v);
    return Normal3{n.x, n.y, n.z};
}

Crossing NurbsShape::crossing(const Root& root, const Ray& ray) const {
    const Normal3 n = normalAt(root);
    return {root.t, n, dot(n.toVector(), ray.direction) < 0, nullptr};
}

namespace {

bool inPatch(double u, double v) {
    return u >= -kDomainSlack && u <= 1 + kDomainSlack && v >= -kDomainSlack && v <= 1 + kDomainSlack;
}

}  // namespace

std::optional<SurfaceHit> NurbsShape::hit(const Ray& ray, double tMin) const {
    const RayPlanes planes(ray);
    if (planes.inverseLengthSquared == 0) return std::nullopt;
    double tMax = ray.tMax;
    Root best, scratch;
    bool found = false;
    m_bvh.traverseLeafOrder(ray, tMin, tMax, [&](std::uint32_t i, double& tFar) {
        solveLeaf(m_leaves[i], planes, scratch, [&](const Root& r) {
            if (!inPatch(r.u, r.v) || !(r.t > tMin && r.t < tFar)) return false;
            tFar = r.t;
            best = r;
            found = true;
            return true;
        });
        return true;
    });
    if (!found) return std::nullopt;
    polish(best, planes);
    const Patch& patch = m_patches[best.patch];
    const double u = std::clamp(best.u, 0.0, 1.0), v = std::clamp(best.v, 0.0, 1.0);
    return SurfaceHit{best.t, patch.u0 + (patch.u1 - patch.u0) * u, patch.v0 + (patch.v1 - patch.v0) * v, best.sample.point, normalAt(best)};
}

std::optional<Crossing> NurbsShape::intersectFirst(const Ray& ray, double tMin) const {
    const auto h = hit(ray, tMin);
    if (!h) return std::nullopt;
    return Crossing{h->t, h->normal, dot(h->normal.toVector(), ray.direction) < 0, nullptr};
}

void NurbsShape::intersectAll(const Ray& ray, double tMin, std::vector<Crossing>& out) const {
    const RayPlanes planes(ray);
    if (planes.inverseLengthSquared == 0) return;
    const std::size_t first = out.size();
    double tMax = ray.tMax;
    Root scratch;
    m_bvh.traverseLeafOrder(ray, tMin, tMax, [&](std::uint32_t i, double&) {
        solveLeaf(m_leaves[i], planes, scratch, [&](const Root& r) {
            if (!inPatch(r.u, r.v) || !(r.t > tMin && r.t < ray.tMax)) return false;
            Root polished = r;
            polish(polished, planes);
            out.push_back(crossing(polished, ray));
            return true;
        });
        return true;
    });
    const auto begin = out.begin() + static_cast<std::ptrdiff_t>(first);
    std::sort(begin, out.end(), [](const Crossing& a, const Crossing& b) { return a.t < b.t; });
    const double same = kSameRoot * m_tolerance * std::sqrt(planes.inverseLengthSquared);
    out.erase(std::unique(begin, out.end(), [&](const Crossing& a, const Crossing& b) { return b.t - a.t <= same; }), out.end());
}

}  // namespace isolab::raytracer
