// The scene at a time t (SceneTime.h).
#include "isolab/plugin/SceneTime.h"

#include <algorithm>
#include <array>
#include <cmath>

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

Quat slerp(Quat a, Quat b, double u) {
    double dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
    if (dot < 0) {  // the shorter arc
        for (double& c : b) c = -c;
        dot = -dot;
    }
    Quat out;
    if (dot > 1 - 1e-12) {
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

}  // namespace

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
    if (*interpolation == "step") track.interpolation = TrackInterpolation::Step;
    else if (*interpolation != "linear")
        return bad<AnimationTrack>(node, "unknown interpolation '" + *interpolation + "' (step or linear)");
    if (times->empty()) return bad<AnimationTrack>(node, "property 'times' needs at least one key");
    for (std::size_t i = 0; i < times->size(); ++i) {
        if (!std::isfinite((*times)[i])) return bad<AnimationTrack>(node, "property 'times' must be finite");
        if (i > 0 && !((*times)[i] > (*times)[i - 1])) return bad<AnimationTrack>(node, "property 'times' must be strictly increasing");
    }
    for (double v : *values)
        if (!std::isfinite(v)) return bad<AnimationTrack>(node, "property 'values' must be finite");
    // The width from the property's kind: what the target holds now, else what the keys imply.
    const Value* current = target.property(track.property);
    if (current && (std::holds_alternative<bool>(*current) || std::holds_alternative<std::string>(*current) ||
                    std::holds_alternative<NodeRef>(*current)))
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
    if (track.width == 16)
        for (std::size_t k = 0; k < times->size(); ++k) {
            const Value key = std::vector<double>(values->begin() + k * 16, values->begin() + (k + 1) * 16);
            if (std::string problem = transformProblem(key); !problem.empty())
                return bad<AnimationTrack>(node, "key " + std::to_string(k) + ": " + problem);
            if (k > 0 && track.interpolation == TrackInterpolation::Linear &&
                split(values->data() + (k - 1) * 16).handedness != split(values->data() + k * 16).handedness)
                return bad<AnimationTrack>(node, "keys " + std::to_string(k - 1) + " and " + std::to_string(k) +
                                                     " differ in handedness (one mirrors) and cannot be blended: use step interpolation");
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
        if (track.interpolation == TrackInterpolation::Linear) u = (time - track.times[k]) / (track.times[k + 1] - track.times[k]);
    }
    const double* a = track.values.data() + k * w;
    std::vector<double> out(a, a + w);
    if (u > 0) {
        const double* b = a + w;
        if (w == 16) out = blendTransforms(a, b, u);
        else
            for (std::size_t i = 0; i < w; ++i) out[i] = a[i] + u * (b[i] - a[i]);
    }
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
        if (auto set = out.setProperty(track->target, track->property, std::move(*value)); !set) return Result<Scene>::failureFrom(set);
    }
    if (auto ok = checkScene(out); !ok) return Result<Scene>::failureFrom(ok);
    return out;
}

}  // namespace isolab::plugin
