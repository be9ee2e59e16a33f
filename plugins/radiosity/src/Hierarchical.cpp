// Hierarchical radiosity (Hanrahan, Salzman and Aupperle 1991; Cohen and Wallace 1993, ch. 7):
// patch hierarchies, links refined by the BF criterion, gather and push-pull (Hierarchical.h).
//
// A solve:
//   - roots: one node per patch (input triangle) with elements in the model;
//   - initial linking: every ordered pair of roots each in front of the other's plane;
//   - refinement (HSA's Refine with BF refinement): a link p <- q whose radiosity B_q F_pq exceeds
//     the BF threshold (bfEpsilon times the mean source radiosity, power over area) splits its
//     larger end into four (edge midpoints) and gives way to the children's links,
//     recursively, until the criterion holds or both ends are at minArea;
//   - Jacobi sweeps: a gather along every link (H_p = sum F_pq B_q) and a push-pull (irradiance
//     pushed to the leaves, B_leaf = E'_leaf + rho H, a parent the area average of its children);
//   - after each sweep the links are refined again with the new radiosities, while a round splits
//     any link (at most kMaxRefineRounds rounds): the first round sees only the emitters lit.
//
// Where HSA's plain rules were measured to fail (HierarchicalTest's scenes), the solver does more:
//   - form factors of near nodes are analytic (the disc estimate between centres loses light there);
//   - the visible fraction weights each sample pair by its kernel;
//   - a link is "partly visible" when any sample ray is blocked, when one end straddles the other's
//     plane, or when other geometry touches an end (an object standing on it): its oracle is the
//     unoccluded form factor, since four rays cannot tell a node in shadow from one half in shadow;
//   - a receiver whose partly visible links together exceed the threshold is split (the shadow
//     boundary lies on it; one link at a time, each below the threshold, it would push light into
//     its shadowed part: the classic light leak under the Cornell box's blocks);
//   - a partly visible link is split at its source while the source's radiosity varies beyond the
//     threshold (the hidden part of a source is often its dark part: shadows line up with the
//     occluders, and an average over the whole source loses several percent of the light);
//   - leaves that see nothing (under an object) do not count in the radiosity their ancestors show.
//
// Refinement runs in waves, parallel and deterministic: the form factors of a wave's links are
// estimated in parallel (the rays are nearly all the cost), then one serial pass decides each link
// (keep it, or split an end and queue the children's links for the next wave). Sample points are
// seeded by the nodes' places in their hierarchies, not by the order they were made in.
#include "Hierarchical.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "FormFactors.h"
#include "HierarchyNode.h"
#include "isolab/geom/Parallel.h"
#include "isolab/plugin/Algorithm.h"
#include "isolab/volume/MemoryBudget.h"

namespace isolab::radiosity {

namespace {

using namespace hierarchy;

constexpr const char* kAlgorithm = "radiosity.solve";
/// Refinement rounds after the first, one after each sweep while a round splits a link.
constexpr int kMaxRefineRounds = 8;
constexpr int kDefaultMaxIterations = 200;
/// An occluded link (no sample pair sees through) is kept for later rounds while its unoccluded
/// power is at least this fraction of the threshold (radiosities grow a few times over the
/// rounds; below it, it could never be refined).
constexpr double kDormantFraction = 1.0 / 64;
/// A leaf whose form factors sum below this sees (nearly) nothing: it is buried under an object.
constexpr double kBuriedFormFactor = 0.01;

using Clock = std::chrono::steady_clock;

class Hierarchy {
public:
    Hierarchy(const Model& model, const Visibility& visibility, const SolveOptions& options)
        : m_model(model), m_visibility(visibility), m_options(options), m_samples(std::max(1, options.visibilitySamples)),
          m_tolerance(1e-9 * std::max(1.0, visibility.sceneSize())) {}

    std::vector<Node> nodes;
    std::vector<std::vector<Link>> links;  ///< per receiver node
    std::vector<std::uint32_t> roots;
    std::vector<std::vector<std::uint32_t>> rootOfPatch;  ///< [surface][mesh triangle] -> root node
    std::size_t linkCount = 0;
    std::size_t formFactors = 0;
    double threshold = 0;  ///< the BF criterion's radiosity (luminance)
    double minArea = 0;
    double residual = 1;   ///< the latest, for progress reports
    double fraction = 0;   ///< the latest fraction done, for progress reports

    /// Bytes held by @p nodeCount nodes and @p linkTotal links (with the vectors' slack and a
    /// refinement wave's candidates).
    static double bytesFor(double nodeCount, double linkTotal) {
        return nodeCount * static_cast<double>(sizeof(Node) + sizeof(std::vector<Link>)) +
               linkTotal * static_cast<double>(2 * sizeof(Link) + sizeof(Candidate));
    }

    /// One root per patch that has elements, in (surface, triangle) order.
    void makeRoots() {
        std::vector<std::vector<std::uint32_t>> elementOf(m_model.surfaces.size());
        rootOfPatch.resize(m_model.surfaces.size());
        for (std::size_t s = 0; s < m_model.surfaces.size(); ++s) {
            elementOf[s].assign(m_model.surfaces[s].mesh.triangles.size(), kNone);
            rootOfPatch[s].assign(m_model.surfaces[s].mesh.triangles.size(), kNone);
        }
        for (std::size_t e = 0; e < m_model.size(); ++e) {
            auto& slot = elementOf[m_model.elements[e].surface][m_model.elements[e].patch];
            if (slot == kNone) slot = static_cast<std::uint32_t>(e);
        }
        for (std::size_t s = 0; s < elementOf.size(); ++s)
            for (std::size_t f = 0; f < elementOf[s].size(); ++f) {
                if (elementOf[s][f] == kNone) continue;
                Node n;
                n.tri = m_model.patchTriangle(elementOf[s][f]);
                n.normal = n.tri.normal();
                n.area = n.tri.area();
                n.radius = radiusOf(n.tri);
                n.surface = static_cast<std::uint32_t>(s);
                n.key = mix(nodes.size() + 1);
                rootOfPatch[s][f] = static_cast<std::uint32_t>(nodes.size());
                roots.push_back(static_cast<std::uint32_t>(nodes.size()));
                nodes.push_back(n);
            }
        links.resize(nodes.size());
    }

    /// The nodes made since the last call get their E' (point sources cast shadow rays) and their
    /// contact flag: six rays just above the node, along its (slightly inset) edges and medians,
    /// find geometry that crosses it.
    bool describeNewNodes() {
        const std::size_t from = m_described;
        m_described = nodes.size();
        return parallel(nodes.size() - from, 64, [&](std::size_t i) {
            Node& n = nodes[from + i];
            const Surface& s = m_model.surfaces[n.surface];
            n.source = s.emission;
            const Point3 c = n.tri.centroid();
            if (!m_model.sources.empty()) n.source += s.reflectance * directIrradiance(m_model, m_visibility, c, n.normal);
            const Vector3 lift = n.normal * (1e-3 * n.radius);
            const Point3 p[3] = {lerp(n.tri.a, c, 0.02) + lift, lerp(n.tri.b, c, 0.02) + lift, lerp(n.tri.c, c, 0.02) + lift};
            for (int k = 0; k < 3 && !n.touched; ++k) {
                const Point3& a = p[k];
                const Point3& b = p[(k + 1) % 3];
                n.touched = !m_visibility.visible(a, b) || !m_visibility.visible(p[(k + 2) % 3], lerp(a, b, 0.5));
            }
        });
    }

    /// The initial links between roots, estimated and refined.
    Result<Ok> linkRoots() {
        // HSA links every pair of patches: counted first, so that a scene of many patches fails
        // on the budget before it holds them.
        const std::size_t r = roots.size();
        std::vector<std::size_t> counts(r, 0), offsets(r + 1, 0);
        const auto partnersOf = [&](std::size_t i, const auto& take) {
            for (std::size_t j = 0; j < r; ++j)
                if (j != i && facing(nodes[roots[i]], nodes[roots[j]])) take(roots[j]);
        };
        if (!parallel(r, 4, [&](std::size_t i) { partnersOf(i, [&](std::uint32_t) { ++counts[i]; }); })) return cancelledStatus();
        for (std::size_t i = 0; i < r; ++i) offsets[i + 1] = offsets[i] + counts[i];
        if (auto budget = checkBudget(nodes.size(), offsets[r], "initial linking of the " + std::to_string(r) + " patches"); !budget)
            return budget;
        std::vector<Candidate> wave(offsets[r]);
        if (!parallel(r, 4, [&](std::size_t i) {
                std::size_t k = offsets[i];
                partnersOf(i, [&](std::uint32_t q) { wave[k++] = {roots[i], q}; });
            }))
            return cancelledStatus();
        if (!describeNewNodes() || !estimateAll(wave)) return cancelledStatus();
        return refine(std::move(wave));
    }

    /// Refinement with the current radiosities: every link decided again. @p splits gets the
    /// number of links split.
    Result<Ok> rerefine(std::size_t& splits) {
        std::vector<Candidate> wave;
        wave.reserve(linkCount);
        for (std::uint32_t p = 0; p < links.size(); ++p) {
            for (const Link& l : links[p]) wave.push_back({p, l.from, l.f, l.oracle, l.partial});
            links[p].clear();
        }
        linkCount = 0;
        const std::size_t before = m_splits;
        auto status = refine(std::move(wave));
        splits = m_splits - before;
        return status;
    }

    /// Drops the links that carry nothing (kept only for later refinement rounds).
    void purgeOccluded() {
        for (auto& l : links) {
            const std::size_t before = l.size();
            std::erase_if(l, [](const Link& k) { return !(k.f > 0); });
            linkCount -= before - l.size();
        }
    }

    /// One Jacobi sweep: a gather along the links with the current radiosities, then push-pull.
    /// Returns the power-weighted change of the leaves (largest channel), which is
    /// sum_leaves A |E' + rho H - B| of the radiosity before the sweep.
    Result<double> sweep() {
        if (!parallel(nodes.size(), 512, [&](std::size_t i) {
                Rgb h;
                double f = 0;
                for (const Link& l : links[i]) {
                    h += nodes[l.from].shown * static_cast<double>(l.f);
                    f += l.f;
                }
                nodes[i].gathered = h;
                nodes[i].gatheredF = f;
            }))
            return Result<double>::failure({plugin::cancelledDiagnostic(kAlgorithm)});
        std::vector<Rgb> change(roots.size());
        if (!parallel(roots.size(), 1, [&](std::size_t r) { pushPull(roots[r], {}, 0, change[r]); }))
            return Result<double>::failure({plugin::cancelledDiagnostic(kAlgorithm)});
        Rgb total;
        for (const Rgb& c : change) total += c;
        return total.maxComponent();
    }

    /// The leaf of root @p root's hierarchy that holds @p x (a point of the patch).
    std::uint32_t leafAt(std::uint32_t root, const Point3& x) const {
        std::uint32_t n = root;
        while (!nodes[n].leaf()) n = nodes[n].firstChild + childAt(nodes[n], x);
        return n;
    }

    /// The irradiance at point @p x (normal @p n) of root @p root's patch through the links of the
    /// nodes that hold it, from the leaf up: each link's source as seen from x itself (the
    /// point-to-disc estimate, analytic point-to-triangle near the source) times the link's
    /// visible fraction. Read at element centres it is smooth across the leaves' edges, where the
    /// leaves' own radiosities step (the blotches of a piecewise constant hierarchy).
    Rgb irradianceAt(std::uint32_t root, const Point3& x, const Vector3& n) const {
        Rgb h;
        std::uint32_t node = root;
        while (true) {
            for (const Link& l : links[node]) {
                if (!(l.f > 0) || !(l.oracle > 0)) continue;
                const Node& q = nodes[l.from];
                const double visible = l.partial ? std::min(1.0, static_cast<double>(l.f) / static_cast<double>(l.oracle)) : 1.0;
                h += q.shown * (pointToNode(x, n, q) * visible);
            }
            if (nodes[node].leaf()) break;
            node = nodes[node].firstChild + childAt(nodes[node], x);
        }
        return h;
    }

    Result<Ok> cancelledStatus() const { return Result<Ok>::failure({plugin::cancelledDiagnostic(kAlgorithm)}); }

private:
    const Model& m_model;
    const Visibility& m_visibility;
    const SolveOptions& m_options;
    int m_samples;
    double m_tolerance;          ///< for plane sides (mm)
    std::size_t m_splits = 0;
    std::size_t m_described = 0;  ///< nodes [0, this) have their E' and contact flag

    template <class Body>
    bool parallel(std::size_t count, std::int64_t grain, const Body& body) {
        if (count == 0) return true;
        geom::ParallelOptions po{.threads = m_options.threads, .grain = grain, .progress = {}};
        if (m_options.progress) po.progress = [&](double) { return m_options.progress(fraction, residual); };
        return geom::parallelFor(static_cast<std::int64_t>(count), [&](std::int64_t b, std::int64_t e) {
            for (auto i = static_cast<std::size_t>(b); i < static_cast<std::size_t>(e); ++i) body(i);
            return true;
        }, po);
    }

    Result<Ok> checkBudget(std::size_t nodeCount, std::size_t linkTotal, const std::string& what) const {
        if (m_options.memoryBudgetBytes == 0) return Ok{};
        const double bytes = bytesFor(static_cast<double>(nodeCount), static_cast<double>(linkTotal));
        if (bytes <= static_cast<double>(m_options.memoryBudgetBytes)) return Ok{};
        return Result<Ok>::failure("the hierarchy (" + what + ": " + std::to_string(nodeCount) + " nodes, " + std::to_string(linkTotal) +
                                   " links) needs an estimated " + volume::formatBytes(static_cast<std::uint64_t>(bytes)) + ", beyond the memory budget of " +
                                   volume::formatBytes(m_options.memoryBudgetBytes) + ": raise bfEpsilon or minArea, or give a larger budget");
    }

    /// Whether @p other has corners strictly on both sides of @p plane's plane.
    bool straddles(const Node& plane, const Node& other) const {
        bool front = false, back = false;
        for (const Point3& x : {other.tri.a, other.tri.b, other.tri.c}) {
            const double h = dot(plane.normal, x - plane.tri.a);
            front = front || h > m_tolerance;
            back = back || h < -m_tolerance;
        }
        return front && back;
    }

    /// Whether a link may carry light: each end has a corner strictly in front of the other's
    /// plane (back-to-back and coplanar pairs go without a ray).
    bool facing(const Node& p, const Node& q) const {
        const auto inFront = [&](const Node& plane, const Node& other) {
            for (const Point3& x : {other.tri.a, other.tri.b, other.tri.c})
                if (dot(plane.normal, x - plane.tri.a) > m_tolerance) return true;
            return false;
        };
        return inFront(p, q) && inFront(q, p);
    }

    /// F_pq (receiver p, source q), unoccluded. Apart (centres at least three times the sum of
    /// the radii apart), HSA's point-to-disc estimate A_q cos_p cos_q / (pi r^2 + A_q) between the
    /// centres (Wallace, Elmquist and Haines 1989). Nearer, the disc estimate goes wrong (a small
    /// receiver beside a large source gets a fraction of its light), so the analytic
    /// point-to-triangle form factor (FormFactors.h) averaged over 1, 4 or 16 points of p (16 where
    /// p straddles q's plane) stands in.
    double unoccluded(const Node& np, const Node& nq) const {
        const double reach = np.radius + nq.radius;
        const Point3 cp = np.tri.centroid(), cq = nq.tri.centroid();
        const Vector3 d = cq - cp;
        const double r2 = dot(d, d);
        if (r2 >= 9 * reach * reach) return pointToNode(cp, np.normal, nq);  // apart: its disc estimate
        const double r = std::sqrt(r2);
        const int level = straddles(nq, np) || r < reach ? 2 : r < 2 * reach ? 1 : 0;
        Point3 xs[16];
        const int count = pieceCentres(np.tri, level, xs);
        const Point3 corners[3] = {nq.tri.a, nq.tri.b, nq.tri.c};
        double sum = 0;
        for (int i = 0; i < count; ++i) sum += pointToPolygon(xs[i], np.normal, corners);
        return sum / count;
    }

    /// The link p <- q: F_pq is the unoccluded form factor times the visible fraction of
    /// visibilitySamples sample pairs (one jittered point on each triangle), each pair weighted by
    /// its kernel cos_p cos_q / (pi r^2 + A_q) so that the near, strong part of the
    /// interaction counts as it should; pairs facing away from each other do not count.
    Candidate estimate(std::uint32_t p, std::uint32_t q) const {
        const Node& np = nodes[p];
        const Node& nq = nodes[q];
        Candidate c{p, q};
        const double f = unoccluded(np, nq);
        if (!(f > 0)) return c;
        // Stratified in u, a golden-ratio lattice in v, each side rotated by the pair's hash
        // (Cranley-Patterson), folded into the triangles by the square-root warp.
        const std::uint64_t seed = mix(np.key * 0x9e3779b97f4a7c15ull ^ nq.key);
        const double rotation[4] = {unit(seed), unit(mix(seed + 1)), unit(mix(seed + 2)), unit(mix(seed + 3))};
        const auto at = [&](const Triangle& t, int s, double ru, double rv) {
            const double u0 = (s + 0.5) / m_samples + ru, v0 = s * 0.6180339887498949 + rv;
            const double u = u0 - std::floor(u0), v = v0 - std::floor(v0);  // not fmod: a tenth of the time
            const double su = std::sqrt(u);
            return t.at(su * (1 - v), su * v);
        };
        int seen = 0;
        double weightSeen = 0, weightAll = 0;
        for (int s = 0; s < m_samples; ++s) {
            const Point3 x = at(np.tri, s, rotation[0], rotation[1]), y = at(nq.tri, s, rotation[2], rotation[3]);
            const Vector3 d = y - x;
            const double r2 = dot(d, d), cosP = dot(np.normal, d), cosQ = -dot(nq.normal, d);
            if (!(cosP > 0) || !(cosQ > 0) || !(r2 > 0)) continue;
            const double w = cosP * cosQ / (r2 * (std::numbers::pi * r2 + nq.area));
            weightAll += w;
            if (m_visibility.visible(x, y)) {
                ++seen;
                weightSeen += w;
            }
        }
        const double visibleFraction = weightAll > 0 ? weightSeen / weightAll : 0;
        c.f = static_cast<float>(f * visibleFraction);
        c.partial = seen < m_samples || np.touched || nq.touched || straddles(np, nq) || straddles(nq, np);
        c.oracle = c.partial ? static_cast<float>(f) : c.f;
        return c;
    }

    /// Estimates every candidate (in parallel) and drops those that could never carry light.
    bool estimateAll(std::vector<Candidate>& wave) {
        const bool done = parallel(wave.size(), 64, [&](std::size_t i) { wave[i] = estimate(wave[i].to, wave[i].from); });
        formFactors += wave.size();
        std::erase_if(wave, [](const Candidate& c) { return !(c.oracle > 0); });
        return done;
    }

    /// Splits node @p n (if it has no children yet) and queues its children's links with
    /// @p other into @p next, the children as receivers (@p receiver) or as sources.
    void splitInto(std::uint32_t n, bool receiver, std::uint32_t other, std::vector<Candidate>& next) {
        split(n);
        for (std::uint32_t k = 0; k < 4; ++k) {
            const std::uint32_t child = nodes[n].firstChild + k;
            if (receiver ? facing(nodes[child], nodes[other]) : facing(nodes[other], nodes[child]))
                next.push_back(receiver ? Candidate{child, other} : Candidate{other, child});
        }
    }

    /// Gives @p n its four children unless it has them; they start from its radiosity.
    void split(std::uint32_t n) {
        if (!nodes[n].leaf()) return;
        const Node parent = nodes[n];
        const std::array<Triangle, 4> pieces = quarters(parent.tri);
        nodes[n].firstChild = static_cast<std::uint32_t>(nodes.size());
        for (std::uint64_t k = 0; k < 4; ++k) {
            Node child;
            child.tri = pieces[k];
            child.normal = parent.normal;
            child.area = pieces[k].area();
            child.radius = parent.radius / 2;
            child.surface = parent.surface;
            child.key = mix(parent.key ^ (0x51afd7ed558ccd1dull * (k + 1)));
            child.b = parent.b;
            child.shown = parent.shown;
            child.brightest = parent.brightest;
            nodes.push_back(child);
            links.emplace_back();
        }
    }

    /// HSA's Refine over a wave of estimated links, then wave after wave of the children's links;
    /// when a wave is done, the shadow pass may start another.
    Result<Ok> refine(std::vector<Candidate> wave) {
        std::vector<Candidate> next;
        while (!wave.empty()) {
            next.clear();
            for (const Candidate& c : wave) decide(c, next);
            if (next.empty()) shadowPass(next);
            if (auto budget = checkBudget(nodes.size(), linkCount + next.size(), "refining"); !budget) return budget;
            if (!describeNewNodes() || !estimateAll(next)) return cancelledStatus();
            std::swap(wave, next);
        }
        return Ok{};
    }

    /// Keeps link @p c or splits one of its ends, queueing the children's links into @p next.
    void decide(const Candidate& c, std::vector<Candidate>& next) {
        const Node& p = nodes[c.to];
        const Node& q = nodes[c.from];
        const double sourceB = luminance(q.shown);
        if (c.partial && !q.leaf() && q.area > minArea && (q.brightest - sourceB) * c.oracle > threshold) {
            ++m_splits;
            splitInto(c.from, false, c.to, next);  // the source's bright and dark parts apart
            return;
        }
        const bool splittable = std::max(p.area, q.area) > minArea;
        if (splittable && sourceB * c.oracle > threshold) {
            ++m_splits;
            if (p.area >= q.area) splitInto(c.to, true, c.from, next);  // the larger end; the receiver on a tie
            else splitInto(c.from, false, c.to, next);
            return;
        }
        // Kept. An occluded one only while later rounds, with brighter sources, might still
        // refine it into partly visible pieces (radiosity 0: not lit yet).
        const bool dormant = splittable && (sourceB == 0 || sourceB * c.oracle >= threshold * kDormantFraction);
        if (c.f > 0 || dormant) {
            links[c.to].push_back({c.from, c.f, c.oracle, c.partial});
            ++linkCount;
        }
    }

    /// Receivers whose partly visible links carry more than the threshold together are split, and
    /// those links moved to the children.
    void shadowPass(std::vector<Candidate>& next) {
        const std::size_t count = nodes.size();
        for (std::uint32_t n = 0; n < count; ++n) {
            if (nodes[n].area <= minArea || links[n].empty()) continue;
            double brought = 0;  // the radiosity the partly visible links bring, unoccluded
            for (const Link& l : links[n])
                if (l.partial) brought += luminance(nodes[l.from].shown) * l.oracle;
            if (brought <= threshold) continue;
            ++m_splits;
            split(n);  // before taking the links: splitting grows `links`
            std::vector<Link> own = std::move(links[n]);
            links[n].clear();
            for (const Link& l : own) {
                if (!l.partial) {
                    links[n].push_back(l);
                    continue;
                }
                --linkCount;
                splitInto(n, true, l.from, next);
            }
        }
    }

    /// Pushes irradiance @p down (and the form factors @p downF) from the ancestors' links to the
    /// leaves under @p n and pulls the radiosities back up; adds sum A |B_new - B_old| of the
    /// leaves to @p change. Returns the unburied leaves' sum of A B and their area.
    std::pair<Rgb, double> pushPull(std::uint32_t n, const Rgb& down, double downF, Rgb& change) {
        Node& node = nodes[n];
        const Rgb h = down + node.gathered;
        const double f = downF + node.gatheredF;
        if (node.leaf()) {
            const Rgb b = node.source + m_model.surfaces[node.surface].reflectance * h;
            change += absolute(b - node.b) * node.area;
            node.b = node.shown = b;
            node.brightest = luminance(b);
            const bool buried = f < kBuriedFormFactor && !(node.source.maxComponent() > 0);
            return buried ? std::pair<Rgb, double>{} : std::pair{b * node.area, node.area};
        }
        Rgb sum, shownSum;
        double area = 0, shownArea = 0, brightest = 0;
        for (std::uint32_t c = node.firstChild; c < node.firstChild + 4; ++c) {
            const auto [cs, ca] = pushPull(c, h, f, change);
            sum += nodes[c].b * nodes[c].area;
            area += nodes[c].area;
            shownSum += cs;
            shownArea += ca;
            brightest = std::max(brightest, nodes[c].brightest);
        }
        node.b = sum / area;
        node.shown = shownArea > 0 ? shownSum / shownArea : node.b;
        node.brightest = brightest;
        return {shownSum, shownArea};
    }
};

double fractionOf(double residual, double tolerance) {
    if (!(residual > tolerance)) return 1;
    if (!(residual < 1)) return 0;
    return std::clamp(std::log(residual) / std::log(tolerance), 0.0, 1.0);
}

}  // namespace

Result<Solution> solveHierarchical(const Model& model, const Visibility& visibility, const SolveOptions& options) {
    using R = Result<Solution>;
    const auto t0 = Clock::now();
    if (model.size() == 0) return R::failure("the model has no elements");
    if (!(options.tolerance > 0) || !std::isfinite(options.tolerance))
        return R::failure("the tolerance must be a positive residual (e.g. 0.01 for 1 %)");
    if (!(options.bfEpsilon >= 0) || !std::isfinite(options.bfEpsilon))
        return R::failure("bfEpsilon must be a finite fraction >= 0 of the mean source radiosity");
    if (!(options.minArea >= 0) || !std::isfinite(options.minArea)) return R::failure("minArea must be a finite area >= 0 mm^2");
    const auto cancelled = [] { return R::failure({plugin::cancelledDiagnostic(kAlgorithm)}); };

    // The source power over the model's elements, as every solver takes it (Solver.h).
    const std::vector<Rgb> source = sourceTerm(model, visibility, options.threads);
    Rgb power;
    double area = 0;
    for (std::size_t e = 0; e < model.size(); ++e) {
        power += source[e] * model.elements[e].area;
        area += model.elements[e].area;
    }
    if (!(power.maxComponent() > 0))
        return R::failure("nothing emits light: no surface's material has an emission and no light reaches a surface "
                          "(give a material an emission colour, or add a light)");
    if (!finite(power)) return R::failure("the light sources give non-finite radiosity");

    Hierarchy h(model, visibility, options);
    h.threshold = options.bfEpsilon * luminance(power) / area;
    h.minArea = options.minArea > 0 ? options.minArea : area / static_cast<double>(model.size()) / 4;
    h.makeRoots();
    if (!h.describeNewNodes()) return cancelled();
    for (std::uint32_t r : h.roots) {
        Node& n = h.nodes[r];
        n.b = n.shown = n.source;
        n.brightest = luminance(n.source);
    }
    if (auto status = h.linkRoots(); !status) return R::failureFrom(status);

    Solution out;
    out.method = solverMethodName(SolverMethod::Hierarchical);
    const int maxIterations = options.maxIterations > 0 ? options.maxIterations : kDefaultMaxIterations;
    const double total = power.maxComponent();
    int rounds = 0;
    bool refining = true;
    for (int it = 0; it < maxIterations; ++it) {
        auto change = h.sweep();
        if (!change) return R::failureFrom(change);
        ++out.iterations;
        out.residual = h.residual = *change / total;
        out.residuals.push_back(out.residual);
        h.fraction = fractionOf(out.residual, options.tolerance);
        if (options.progress && !options.progress(h.fraction, out.residual)) return cancelled();
        bool changed = false;
        if (refining) {
            std::size_t splits = 0;
            if (auto status = h.rerefine(splits); !status) return R::failureFrom(status);
            changed = splits > 0;
            refining = changed && ++rounds < kMaxRefineRounds;
            if (!refining) h.purgeOccluded();
        }
        // The residual stands for the links it was gathered over: only when no link changed since.
        if (!changed && out.residual <= options.tolerance) {
            out.converged = true;
            break;
        }
    }
    if (refining) h.purgeOccluded();

    // Each element gathers through the links of the nodes that hold its centre, with its own
    // geometry (Hierarchy::irradianceAt), from the converged radiosities.
    out.radiosity.resize(model.size());
    if (!geom::parallelFor(static_cast<std::int64_t>(model.size()), [&](std::int64_t b, std::int64_t e) {
            for (auto i = static_cast<std::size_t>(b); i < static_cast<std::size_t>(e); ++i) {
                const Element& el = model.elements[i];
                const std::uint32_t root = h.rootOfPatch[el.surface][el.patch];
                out.radiosity[i] = source[i] + model.reflectance(i) * h.irradianceAt(root, el.centre, el.normal);
            }
            return true;
        }, {.threads = options.threads, .grain = 256, .progress = {}}))
        return cancelled();
    for (std::uint32_t r : h.roots) {
        std::vector<std::uint32_t> stack{r};
        while (!stack.empty()) {
            const std::uint32_t n = stack.back();
            stack.pop_back();
            const Node& node = h.nodes[n];
            if (node.leaf()) {
                out.leafTriangles.push_back(node.tri);
                out.leafSurfaces.push_back(node.surface);
                out.leafRadiosity.push_back(node.b);
            } else {
                for (std::uint32_t k = 4; k-- > 0;) stack.push_back(node.firstChild + k);
            }
        }
    }
    out.leaves = out.leafTriangles.size();
    out.links = h.linkCount;
    out.formFactors = h.formFactors;
    out.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    return out;
}

}  // namespace isolab::radiosity
