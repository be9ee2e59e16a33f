// The scene at a time t (SceneTime.h).
#include "isolab/plugin/SceneTime.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <tuple>

#include "isolab/geom/Bezier.h"
#include "isolab/plugin/NodeType.h"
#include "isolab/plugin/Parameter.h"
#include "isolab/plugin/SceneQuery.h"

namespace isolab::plugin {

namespace {

using Mat3 = std::array<double, 9>;  // row-major
using Quat = std::array<double, 4>;  // w, x, y, z

template <class T>
Result<T> bad(const Node& node, std::string message) {
    return Result<T>::failure(std::move(message), describeNode(node));
}

double det(const Mat3& m) {
    return m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) + m[2] * (m[3] * m[7] - m[4] * m[6]);
}

Mat3 inverseTranspose(const Mat3& m) {
    const double d = det(m);
    // The cofactor matrix over the determinant is the inverse transpose.
    return {(m[4] * m[8] - m[5] * m[7]) / d, -(m[3] * m[8] - m[5] * m[6]) / d, (m[3] * m[7] - m[4] * m[6]) / d,
            -(m[1] * m[8] - m[2] * m[7]) / d, (m[0] * m[8] - m[2] * m[6]) / d, -(m[0] * m[7] - m[1] * m[6]) / d,
            (m[1] * m[5] - m[2] * m[4]) / d, -(m[0] * m[5] - m[2] * m[3]) / d, (m[0] * m[4] - m[1] * m[3]) / d};
}

Mat3 multiply(const Mat3& a, const Mat3& b) {
    Mat3 c{};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            for (int k = 0; k < 3; ++k) c[i * 3 + j] += a[i * 3 + k] * b[k * 3 + j];
    return c;
}

Mat3 transpose(const Mat3& m) { return {m[0], m[3], m[6], m[1], m[4], m[7], m[2], m[5], m[8]}; }

/// M = Q S with Q orthogonal and S symmetric positive definite (Higham's iteration Q ← (Q + Q^-T)/2,
/// which converges quadratically for an invertible M).
std::pair<Mat3, Mat3> polarDecomposition(const Mat3& m) {
    Mat3 q = m;
    for (int iteration = 0; iteration < 100; ++iteration) {
        const Mat3 it = inverseTranspose(q);
        double change = 0;
        for (int i = 0; i < 9; ++i) {
            const double next = 0.5 * (q[i] + it[i]);
            change = std::max(change, std::abs(next - q[i]));
            q[i] = next;
        }
        if (change < 1e-15) break;
    }
    return {q, multiply(transpose(q), m)};
}

Quat quaternionOf(const Mat3& r) {  // r a rotation (det +1)
    Quat q;
    const double trace = r[0] + r[4] + r[8];
    if (trace > 0) {
        const double s = 2 * std::sqrt(1 + trace);
        q = {0.25 * s, (r[7] - r[5]) / s, (r[2] - r[6]) / s, (r[3] - r[1]) / s};
    } else if (r[0] > r[4] && r[0] > r[8]) {
        const double s = 2 * std::sqrt(1 + r[0] - r[4] - r[8]);
        q = {(r[7] - r[5]) / s, 0.25 * s, (r[1] + r[3]) / s, (r[2] + r[6]) / s};
    } else if (r[4] > r[8]) {
        const double s = 2 * std::sqrt(1 + r[4] - r[0] - r[8]);
        q = {(r[2] - r[6]) / s, (r[1] + r[3]) / s, 0.25 * s, (r[5] + r[7]) / s};
    } else {
        const double s = 2 * std::sqrt(1 + r[8] - r[0] - r[4]);
        q = {(r[3] - r[1]) / s, (r[2] + r[6]) / s, (r[5] + r[7]) / s, 0.25 * s};
    }
    return q;
}

Mat3 rotationOf(const Quat& q) {
    const auto [w, x, y, z] = q;
    return {1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
            2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
            2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
}

double dot4(const Quat& a, const Quat& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]; }

/// Slerp, along the shorter arc unless @p shorterArc is false (squad's outer and inner blends must
/// follow the quaternions as given, or the curve jumps where a blend flips).
Quat slerp(Quat a, Quat b, double u, bool shorterArc = true) {
    double dot = dot4(a, b);
    if (shorterArc && dot < 0) {  // the shorter arc
        for (double& c : b) c = -c;
        dot = -dot;
    }
    Quat out;
    if (std::abs(dot) > 1 - 1e-12) {
        for (int i = 0; i < 4; ++i) out[i] = a[i] + u * (b[i] - a[i]);
    } else {
        const double theta = std::acos(dot), s = std::sin(theta);
        const double wa = std::sin((1 - u) * theta) / s, wb = std::sin(u * theta) / s;
        for (int i = 0; i < 4; ++i) out[i] = wa * a[i] + wb * b[i];
    }
    const double n = std::sqrt(out[0] * out[0] + out[1] * out[1] + out[2] * out[2] + out[3] * out[3]);
    for (double& c : out) c /= n;
    return out;
}

Quat conjugate(const Quat& q) { return {q[0], -q[1], -q[2], -q[3]}; }

Quat multiply(const Quat& a, const Quat& b) {
    return {a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3], a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
            a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1], a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]};
}

/// log of a unit quaternion (cos θ, n sin θ): the pure quaternion (0, n θ).
Quat logUnit(const Quat& q) {
    const double s = std::sqrt(q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (s < 1e-15) return {0, 0, 0, 0};
    const double k = std::atan2(s, q[0]) / s;
    return {0, q[1] * k, q[2] * k, q[3] * k};
}

/// exp of a pure quaternion (0, v): (cos |v|, v / |v| sin |v|).
Quat expPure(const Quat& v) {
    const double a = std::sqrt(v[1] * v[1] + v[2] * v[2] + v[3] * v[3]);
    if (a < 1e-15) return {1, v[1], v[2], v[3]};
    const double k = std::sin(a) / a;
    return {std::cos(a), v[1] * k, v[2] * k, v[3] * k};
}

/// Shoemake's squad through unit quaternions @p q (consecutive ones made to share a hemisphere
/// first): between keys k and k+1 at u.
Quat squad(std::vector<Quat> q, std::size_t k, double u) {
    for (std::size_t i = 1; i < q.size(); ++i)
        if (dot4(q[i - 1], q[i]) < 0)
            for (double& c : q[i]) c = -c;
    const auto inner = [&q](std::size_t i) -> Quat {
        if (i == 0 || i + 1 == q.size()) return q[i];
        const Quat inv = conjugate(q[i]);
        const Quat a = logUnit(multiply(inv, q[i + 1])), b = logUnit(multiply(inv, q[i - 1]));
        return multiply(q[i], expPure({0, -(a[1] + b[1]) / 4, -(a[2] + b[2]) / 4, -(a[3] + b[3]) / 4}));
    };
    return slerp(slerp(q[k], q[k + 1], u, false), slerp(inner(k), inner(k + 1), u, false), 2 * u * (1 - u), false);
}

/// Keys of width numbers each, at strictly increasing times: the in and out slopes (value per
/// second) of every key, by Kochanek-Bartels (tcb: 3 per key; empty is Catmull-Rom).
std::pair<std::vector<double>, std::vector<double>> keySlopes(const std::vector<double>& times, const std::vector<double>& values,
                                                              std::size_t w, const std::vector<double>& tcb) {
    const std::size_t n = times.size();
    std::vector<double> in(n * w, 0.0), out(n * w, 0.0);
    if (n < 2) return {in, out};
    for (std::size_t k = 0; k < n; ++k) {
        // The intervals before and after key k; at the ends the key is mirrored.
        const double dtIn = k > 0 ? times[k] - times[k - 1] : times[1] - times[0];
        const double dtOut = k + 1 < n ? times[k + 1] - times[k] : times[n - 1] - times[n - 2];
        const double tension = tcb.empty() ? 0 : tcb[3 * k], continuity = tcb.empty() ? 0 : tcb[3 * k + 1], bias = tcb.empty() ? 0 : tcb[3 * k + 2];
        const double scale = 2 / (dtIn + dtOut);
        const double outIn = (1 - tension) * (1 - continuity) * (1 + bias) / 2, outOut = (1 - tension) * (1 + continuity) * (1 - bias) / 2;
        const double inIn = (1 - tension) * (1 + continuity) * (1 + bias) / 2, inOut = (1 - tension) * (1 - continuity) * (1 - bias) / 2;
        for (std::size_t i = 0; i < w; ++i) {
            const double v = values[k * w + i];
            const double dIn = k > 0 ? v - values[(k - 1) * w + i] : values[w + i] - values[i];
            const double dOut = k + 1 < n ? values[(k + 1) * w + i] - v : v - values[(n - 2) * w + i];
            out[k * w + i] = (outIn * dIn + outOut * dOut) * scale;
            in[k * w + i] = (inIn * dIn + inOut * dOut) * scale;
        }
    }
    return {in, out};
}

/// The cubic segment from key k to k+1 at u: Bezier control points from the values and slopes.
void cubicSegment(const double* a, const double* b, const double* outA, const double* inB, double dt, double u, std::size_t w, double* result) {
    const double b0 = geom::bernstein(0, 3, u), b1 = geom::bernstein(1, 3, u), b2 = geom::bernstein(2, 3, u), b3 = geom::bernstein(3, 3, u);
    for (std::size_t i = 0; i < w; ++i)
        result[i] = b0 * a[i] + b1 * (a[i] + outA[i] * dt / 3) + b2 * (b[i] - inB[i] * dt / 3) + b3 * b[i];
}

/// One key's transform split into translation, handedness, rotation and stretch.
struct TransformParts {
    std::array<double, 3> translation;
    double handedness;  // +1, or -1 for a mirroring key (M = T·(-R)·S)
    Quat rotation;
    Mat3 stretch;
};

TransformParts split(const double* m) {
    const Mat3 linear{m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10]};
    auto [q, s] = polarDecomposition(linear);
    const double hand = det(q) < 0 ? -1.0 : 1.0;
    for (double& c : q) c *= hand;
    return {{m[3], m[7], m[11]}, hand, quaternionOf(q), s};
}

std::vector<double> blendTransforms(const double* a, const double* b, double u) {
    const TransformParts pa = split(a), pb = split(b);
    const Mat3 r = rotationOf(slerp(pa.rotation, pb.rotation, u));
    Mat3 s;
    for (int i = 0; i < 9; ++i) s[i] = pa.stretch[i] + u * (pb.stretch[i] - pa.stretch[i]);
    const Mat3 linear = multiply(r, s);
    std::vector<double> out(16, 0.0);
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) out[i * 4 + j] = pa.handedness * linear[i * 3 + j];
        out[i * 4 + 3] = pa.translation[i] + u * (pb.translation[i] - pa.translation[i]);
    }
    out[15] = 1;
    return out;
}

/// A cubic kind on transform keys: translation and stretch along the kind's curve, rotation by squad.
/// The segment from key k to k+1 depends on keys k-1 to k+2 only (their slopes and squad's inner
/// quaternions), so only those are decomposed.
std::vector<double> cubicTransforms(const AnimationTrack& track, std::size_t key, double u) {
    const std::size_t n = track.times.size(), first = key > 0 ? key - 1 : 0, last = std::min(n - 1, key + 2), window = last - first + 1;
    const std::size_t k = key - first;
    std::vector<double> parts(window * 12);  // translation, then the stretch's nine entries
    std::vector<Quat> rotations(window);
    const std::vector<double> times(track.times.begin() + static_cast<std::ptrdiff_t>(first), track.times.begin() + static_cast<std::ptrdiff_t>(last + 1));
    double handedness = 1;
    for (std::size_t i = 0; i < window; ++i) {
        const TransformParts p = split(track.values.data() + (first + i) * 16);
        std::copy(p.translation.begin(), p.translation.end(), parts.begin() + static_cast<std::ptrdiff_t>(i * 12));
        std::copy(p.stretch.begin(), p.stretch.end(), parts.begin() + static_cast<std::ptrdiff_t>(i * 12 + 3));
        rotations[i] = p.rotation;
        if (i == k) handedness = p.handedness;
    }
    std::vector<double> tcb;
    if (track.interpolation == TrackInterpolation::KochanekBartels && !track.tcb.empty())
        tcb.assign(track.tcb.begin() + static_cast<std::ptrdiff_t>(3 * first), track.tcb.begin() + static_cast<std::ptrdiff_t>(3 * (last + 1)));
    // At a window end that is not the track's, keySlopes would mirror the key; the slopes used
    // (at k and k+1) never come from a window end unless it is the track's own.
    const auto [in, out] = keySlopes(times, parts, 12, tcb);
    std::array<double, 12> blended;
    cubicSegment(parts.data() + k * 12, parts.data() + (k + 1) * 12, out.data() + k * 12, in.data() + (k + 1) * 12, times[k + 1] - times[k], u, 12,
                 blended.data());
    Mat3 s;
    std::copy(blended.begin() + 3, blended.end(), s.begin());
    const Mat3 linear = multiply(rotationOf(squad(rotations, k, u)), s);
    std::vector<double> result(16, 0.0);
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) result[i * 4 + j] = handedness * linear[i * 3 + j];
        result[i * 4 + 3] = blended[i];
    }
    result[15] = 1;
    return result;
}

/// The spec of @p property of the core node type @p type (nullptr: not a core type's, or no such property).
const ParameterSpec* corePropertySpec(const std::string& type, const std::string& property) {
    static const std::vector<NodeTypeSpec> types = coreNodeTypes();
    for (const NodeTypeSpec& t : types) {
        if (t.type != type) continue;
        for (const ParameterSpec& p : t.properties)
            if (p.name == property) return &p;
    }
    return nullptr;
}

bool isCubic(TrackInterpolation i) {
    return i == TrackInterpolation::CatmullRom || i == TrackInterpolation::KochanekBartels || i == TrackInterpolation::Bezier;
}

}  // namespace

const char* interpolationName(TrackInterpolation interpolation) {
    switch (interpolation) {
        case TrackInterpolation::Step: return "step";
        case TrackInterpolation::Linear: return "linear";
        case TrackInterpolation::CatmullRom: return "catmull-rom";
        case TrackInterpolation::KochanekBartels: return "kochanek-bartels";
        case TrackInterpolation::Bezier: return "bezier";
    }
    return "linear";
}

Result<AnimationTrack> trackFromNode(const Scene& scene, const Node& node) {
    using R = Result<AnimationTrack>;
    if (node.type != "animation") return bad<AnimationTrack>(node, "is not an animation node");
    if (node.parent == kNoNode || !scene.contains(node.parent)) return bad<AnimationTrack>(node, "an animation node animates its parent and needs one");
    AnimationTrack track;
    track.node = node.id;
    track.target = node.parent;
    const Node& target = scene.node(node.parent);
    auto property = textProperty(node, "property", "");
    auto times = listProperty(node, "times");
    auto values = listProperty(node, "values");
    auto interpolation = textProperty(node, "interpolation", "linear");
    if (!property) return R::failureFrom(property);
    if (!times) return R::failureFrom(times);
    if (!values) return R::failureFrom(values);
    if (!interpolation) return R::failureFrom(interpolation);
    if (property->empty()) return bad<AnimationTrack>(node, "property 'property' must name the property of its parent it animates");
    track.property = *property;
    bool known = false;
    for (auto kind : {TrackInterpolation::Step, TrackInterpolation::Linear, TrackInterpolation::CatmullRom, TrackInterpolation::KochanekBartels,
                      TrackInterpolation::Bezier})
        if (*interpolation == interpolationName(kind)) track.interpolation = kind, known = true;
    if (!known)
        return bad<AnimationTrack>(node, "unknown interpolation '" + *interpolation + "' (step, linear, catmull-rom, kochanek-bartels or bezier)");
    if (times->empty()) return bad<AnimationTrack>(node, "property 'times' needs at least one key");
    for (std::size_t i = 0; i < times->size(); ++i) {
        if (!std::isfinite((*times)[i])) return bad<AnimationTrack>(node, "property 'times' must be finite");
        if (i > 0 && !((*times)[i] > (*times)[i - 1])) return bad<AnimationTrack>(node, "property 'times' must be strictly increasing");
    }
    for (double v : *values)
        if (!std::isfinite(v)) return bad<AnimationTrack>(node, "property 'values' must be finite");
    // The width from the property's kind: what the target holds now, else what the keys imply.
    const Value* current = target.property(track.property);
    // True/false properties ("visible" even where the node leaves it at its default) switch at
    // their keys: values 0 or 1, always as step interpolation.
    track.boolean = (current && std::holds_alternative<bool>(*current)) || (!current && track.property == "visible");
    if (track.boolean) {
        for (double v : *values)
            if (v != 0 && v != 1) return bad<AnimationTrack>(node, "property '" + track.property + "' is true or false: its keys are 0 or 1");
        if (values->size() != times->size())
            return bad<AnimationTrack>(node, "property 'values' must hold 1 number(s) per key (" + std::to_string(times->size()) + " keys), not " +
                                                 std::to_string(values->size()));
        track.width = 1;
        track.interpolation = TrackInterpolation::Step;
        track.times = std::move(*times);
        track.values = std::move(*values);
        return track;
    }
    if (current && (std::holds_alternative<std::string>(*current) || std::holds_alternative<NodeRef>(*current)))
        return bad<AnimationTrack>(node, "property '" + track.property + "' of " + describeNode(target) + " is " + valueKindName(*current) +
                                             ", which cannot be animated");
    if (track.property == "transform") track.width = 16;
    else if (current && std::holds_alternative<Vec3>(*current)) track.width = 3;
    else if (current && std::holds_alternative<std::vector<double>>(*current)) track.width = std::get<std::vector<double>>(*current).size();
    else if (current) track.width = 1;
    else track.width = values->size() / times->size();
    if (track.width == 0 || values->size() != times->size() * track.width)
        return bad<AnimationTrack>(node, "property 'values' must hold " + std::to_string(track.width == 0 ? 1 : track.width) + " number(s) per key (" +
                                             std::to_string(times->size()) + " keys), not " + std::to_string(values->size()));
    // A key mirrors when its linear part's determinant is negative (the sign polar decomposition's
    // rotation would carry): no decomposition is needed to tell.
    const auto mirrors = [](const double* m) { return det({m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10]}) < 0; };
    if (track.width == 16)
        for (std::size_t k = 0; k < times->size(); ++k) {
            const Value key = std::vector<double>(values->begin() + k * 16, values->begin() + (k + 1) * 16);
            if (std::string problem = transformProblem(key); !problem.empty())
                return bad<AnimationTrack>(node, "key " + std::to_string(k) + ": " + problem);
            if (k > 0 && track.interpolation != TrackInterpolation::Step &&
                mirrors(values->data() + (k - 1) * 16) != mirrors(values->data() + k * 16))
                return bad<AnimationTrack>(node, "keys " + std::to_string(k - 1) + " and " + std::to_string(k) +
                                                     " differ in handedness (one mirrors) and cannot be blended: use step interpolation");
        }
    // Kochanek-Bartels' tension, continuity and bias; Bezier's handles.
    auto tcb = listProperty(node, "tcb");
    auto tangents = listProperty(node, "tangents");
    if (!tcb) return R::failureFrom(tcb);
    if (!tangents) return R::failureFrom(tangents);
    const std::size_t keys = times->size();
    for (double v : *tcb)
        if (!std::isfinite(v)) return bad<AnimationTrack>(node, "property 'tcb' must be finite");
    for (double v : *tangents)
        if (!std::isfinite(v)) return bad<AnimationTrack>(node, "property 'tangents' must be finite");
    if (!tcb->empty()) {
        if (track.interpolation != TrackInterpolation::KochanekBartels)
            return bad<AnimationTrack>(node, "property 'tcb' (tension, continuity, bias) applies to kochanek-bartels interpolation only");
        if (tcb->size() == 3) {
            for (std::size_t k = 0; k < keys; ++k) track.tcb.insert(track.tcb.end(), tcb->begin(), tcb->end());
        } else if (tcb->size() == 3 * keys) {
            track.tcb = *tcb;
        } else {
            return bad<AnimationTrack>(node, "property 'tcb' must hold 3 numbers (tension, continuity, bias) for every key, or 3 per key (" +
                                                 std::to_string(keys) + " keys), not " + std::to_string(tcb->size()));
        }
    }
    if (!tangents->empty()) {
        if (track.interpolation != TrackInterpolation::Bezier)
            return bad<AnimationTrack>(node, "property 'tangents' (the keys' handles) applies to bezier interpolation only");
        if (track.width == 16)
            return bad<AnimationTrack>(node, "property 'tangents' cannot hold a transform's handles: a transform's bezier keys take Catmull-Rom slopes and squad");
        if (tangents->size() != 2 * track.width * keys)
            return bad<AnimationTrack>(node, "property 'tangents' must hold " + std::to_string(2 * track.width) + " numbers per key (in slopes, then out slopes; " +
                                                 std::to_string(keys) + " keys), not " + std::to_string(tangents->size()));
        track.tangents = *tangents;
    }
    track.times = std::move(*times);
    track.values = std::move(*values);
    return track;
}

Result<Value> trackValueAt(const Scene& scene, const AnimationTrack& track, double time) {
    const std::size_t keys = track.times.size(), w = track.width;
    // The key interval [k, k+1] holding t, and how far along it t lies.
    std::size_t k = 0;
    double u = 0;
    if (time >= track.times.back()) {
        k = keys - 1;
    } else if (time > track.times.front()) {
        k = static_cast<std::size_t>(std::upper_bound(track.times.begin(), track.times.end(), time) - track.times.begin()) - 1;
        if (track.interpolation != TrackInterpolation::Step) u = (time - track.times[k]) / (track.times[k + 1] - track.times[k]);
    }
    const double* a = track.values.data() + k * w;
    std::vector<double> out(a, a + w);
    if (u > 0) {
        const double* b = a + w;
        if (isCubic(track.interpolation) && w == 16) {
            out = cubicTransforms(track, k, u);
        } else if (isCubic(track.interpolation)) {
            std::vector<double> in, outSlopes;
            if (track.interpolation == TrackInterpolation::Bezier && !track.tangents.empty()) {
                in.resize(keys * w), outSlopes.resize(keys * w);
                for (std::size_t key = 0; key < keys; ++key)
                    for (std::size_t i = 0; i < w; ++i) {
                        in[key * w + i] = track.tangents[key * 2 * w + i];
                        outSlopes[key * w + i] = track.tangents[key * 2 * w + w + i];
                    }
            } else {
                std::tie(in, outSlopes) = keySlopes(track.times, track.values, w, track.tcb);
            }
            cubicSegment(a, b, outSlopes.data() + k * w, in.data() + (k + 1) * w, track.times[k + 1] - track.times[k], u, w, out.data());
        } else if (w == 16) {
            out = blendTransforms(a, b, u);
        } else {
            for (std::size_t i = 0; i < w; ++i) out[i] = a[i] + u * (b[i] - a[i]);
        }
    }
    if (track.boolean) return Value(out[0] >= 0.5);
    const Node* target = scene.find(track.target);
    const Value* current = target ? target->property(track.property) : nullptr;
    if (w == 16 || (current && std::holds_alternative<std::vector<double>>(*current))) return Value(out);
    if (w == 3 && (!current || std::holds_alternative<Vec3>(*current))) return Value(Vec3{out[0], out[1], out[2]});
    if (w == 1 && current && std::holds_alternative<std::int64_t>(*current)) return Value(static_cast<std::int64_t>(std::llround(out[0])));
    if (w == 1) return Value(out[0]);
    return Value(out);
}

std::optional<std::pair<double, double>> animationRange(const Scene& scene) {
    std::optional<std::pair<double, double>> range;
    for (NodeId id : scene.findByType("animation")) {
        auto times = listProperty(scene.node(id), "times");
        if (!times || times->empty()) continue;
        const auto [lo, hi] = std::minmax_element(times->begin(), times->end());
        if (!range) range = std::pair{*lo, *hi};
        else range = std::pair{std::min(range->first, *lo), std::max(range->second, *hi)};
    }
    return range;
}

Result<Scene> sceneAtTime(const Scene& scene, double time) {
    if (!std::isfinite(time)) return Result<Scene>::failure("the time must be a finite number of seconds", "scene");
    Scene out = scene.detachedCopy();
    const std::vector<NodeId> animations = scene.findByType("animation");
    if (animations.empty()) return out;
    for (NodeId id : animations) {
        auto track = trackFromNode(scene, scene.node(id));
        if (!track) return Result<Scene>::failureFrom(track);
        auto value = trackValueAt(scene, *track, time);
        if (!value) return Result<Scene>::failureFrom(value);
        // A core type's property keeps its range at every time (a cubic curve may overshoot).
        if (const ParameterSpec* spec = corePropertySpec(scene.node(track->target).type, track->property))
            if (auto checked = checkParameterValue(*spec, *value); !checked) {
                std::string message = checked.diagnostics().front().message;
                if (message.rfind("parameter ", 0) == 0) message.replace(0, 10, "property ");
                char at[64];
                std::snprintf(at, sizeof at, " at %g s", time);
                return Result<Scene>::failure(message + at + " (animated by " + describeNode(scene.node(id)) + ")", describeNode(scene.node(track->target)));
            }
        if (auto set = out.setProperty(track->target, track->property, std::move(*value)); !set) return Result<Scene>::failureFrom(set);
    }
    if (auto ok = checkScene(out); !ok) return Result<Scene>::failureFrom(ok);
    return out;
}

}  // namespace isolab::plugin
