// Editing animation keys as commands (SceneKeys.h).
#include "isolab/plugin/SceneKeys.h"

#include <algorithm>
#include <cmath>

#include "isolab/plugin/SceneQuery.h"
#include "isolab/plugin/SceneTime.h"

namespace isolab::plugin {

namespace {

template <class T>
Result<T> bad(const Node& node, std::string message) {
    return Result<T>::failure(std::move(message), describeNode(node));
}

/// The stored value of @p property as key numbers (nullopt: it cannot be keyed).
std::optional<std::vector<double>> keyNumbers(const Node& node, const std::string& property) {
    const Value* v = node.property(property);
    if (!v) {
        if (property == "transform") return transformValue(geom::Transform{});
        if (property == "visible") return std::vector<double>{1.0};
        return std::nullopt;
    }
    if (const auto* b = std::get_if<bool>(v)) return std::vector<double>{*b ? 1.0 : 0.0};
    if (const auto* d = std::get_if<double>(v)) return std::vector<double>{*d};
    if (const auto* i = std::get_if<std::int64_t>(v)) return std::vector<double>{static_cast<double>(*i)};
    if (const auto* p = std::get_if<Vec3>(v)) return std::vector<double>{(*p)[0], (*p)[1], (*p)[2]};
    if (const auto* l = std::get_if<std::vector<double>>(v)) return l->empty() ? std::nullopt : std::optional(*l);
    return std::nullopt;
}

std::vector<double> listOf(const Node& node, const char* key) {
    const Value* v = node.property(key);
    const auto* l = v ? std::get_if<std::vector<double>>(v) : nullptr;
    return l ? *l : std::vector<double>{};
}

}  // namespace

NodeId trackOf(const Scene& scene, NodeId node, const std::string& property) {
    if (!scene.contains(node)) return kNoNode;
    for (NodeId child : scene.node(node).children) {
        const Node& c = scene.node(child);
        if (c.type != "animation") continue;
        const Value* p = c.property("property");
        if (p && std::holds_alternative<std::string>(*p) && std::get<std::string>(*p) == property) return child;
    }
    return kNoNode;
}

std::vector<std::string> keyableProperties(const Scene& scene, NodeId id) {
    std::vector<std::string> out;
    if (!scene.contains(id)) return out;
    const Node& node = scene.node(id);
    if (node.type == "animation") return out;
    out.push_back("transform");
    out.push_back("visible");
    for (const auto& [key, value] : node.properties)
        if (key != "transform" && key != "visible" && keyNumbers(node, key)) out.push_back(key);
    return out;
}

std::vector<double> keyTimes(const Scene& scene, NodeId node, const std::string& property) {
    const NodeId track = trackOf(scene, node, property);
    return track == kNoNode ? std::vector<double>{} : listOf(scene.node(track), "times");
}

Result<std::unique_ptr<Command>> setKeyCommand(const Scene& scene, NodeId id, const std::string& property, double time) {
    using R = Result<std::unique_ptr<Command>>;
    if (!scene.contains(id)) return R::failure("there is no node " + std::to_string(id) + " to key", "scene");
    const auto numbers = keyNumbers(scene.node(id), property);
    if (!numbers)
        return bad<std::unique_ptr<Command>>(scene.node(id), "property '" + property + "' is not a number, 3-vector or list of numbers, so it cannot be keyed");
    return setKeyCommand(scene, id, property, time, *numbers);
}

Result<std::unique_ptr<Command>> setKeyCommand(const Scene& scene, NodeId id, const std::string& property, double time, const std::vector<double>& value) {
    using R = Result<std::unique_ptr<Command>>;
    if (!scene.contains(id)) return R::failure("there is no node " + std::to_string(id) + " to key", "scene");
    const Node& node = scene.node(id);
    if (!std::isfinite(time)) return bad<std::unique_ptr<Command>>(node, "a key's time must be a finite number of seconds");
    if (node.type == "animation") return bad<std::unique_ptr<Command>>(node, "an animation node's own properties are not keyed");
    const auto stored = keyNumbers(node, property);
    if (!stored) return bad<std::unique_ptr<Command>>(node, "property '" + property + "' is not a number, 3-vector or list of numbers, so it cannot be keyed");
    if (value.size() != stored->size())
        return bad<std::unique_ptr<Command>>(node, "a key of property '" + property + "' holds " + std::to_string(stored->size()) + " numbers, not " +
                                                       std::to_string(value.size()));
    for (double v : value)
        if (!std::isfinite(v)) return bad<std::unique_ptr<Command>>(node, "a key's value must be finite");
    const std::optional<std::vector<double>> numbers = value;
    const NodeId track = trackOf(scene, id, property);
    if (track == kNoNode) {
        NodeTree tree = singleNode("animation", property + " keys",
                                   {{"property", Value(property)}, {"times", Value(std::vector<double>{time})}, {"values", Value(*numbers)},
                                    {"interpolation", Value(std::string("catmull-rom"))}});
        return R(std::make_unique<AddNodeCommand>(std::move(tree), id));
    }
    std::vector<double> times = listOf(scene.node(track), "times"), values = listOf(scene.node(track), "values");
    const std::size_t width = numbers->size();
    if (times.empty() || values.size() != times.size() * width)
        return bad<std::unique_ptr<Command>>(scene.node(track), "its keys hold " + std::to_string(values.size()) + " numbers for " + std::to_string(times.size()) +
                                                                    " keys, not " + std::to_string(width) + " per key: fix or delete the track first");
    const auto at = std::lower_bound(times.begin(), times.end(), time - kKeyTimeTolerance);
    const auto k = static_cast<std::size_t>(at - times.begin());
    const std::size_t n = times.size();
    auto macro = std::make_unique<MacroCommand>("Set key");
    if (at != times.end() && std::abs(*at - time) <= kKeyTimeTolerance) {
        std::copy(numbers->begin(), numbers->end(), values.begin() + static_cast<std::ptrdiff_t>(k * width));
    } else {
        times.insert(at, time);
        values.insert(values.begin() + static_cast<std::ptrdiff_t>(k * width), numbers->begin(), numbers->end());
        // Per-key lists grow with the keys, so the track stays valid: a new key's tension,
        // continuity and bias are 0 (Catmull-Rom's), its Bezier handles the secant slope through
        // its neighbours (one-sided at the ends).
        if (std::vector<double> tcb = listOf(scene.node(track), "tcb"); tcb.size() == 3 * n) {
            tcb.insert(tcb.begin() + static_cast<std::ptrdiff_t>(3 * k), 3, 0.0);
            macro->add(std::make_unique<SetPropertyCommand>(track, "tcb", Value(tcb)));
        }
        if (std::vector<double> tangents = listOf(scene.node(track), "tangents"); tangents.size() == 2 * width * n) {
            const std::size_t lo = k > 0 ? k - 1 : k, hi = k + 1 < times.size() ? k + 1 : k;
            std::vector<double> slope(2 * width, 0.0);
            for (std::size_t i = 0; i < width && hi > lo; ++i)
                slope[i] = slope[width + i] = (values[hi * width + i] - values[lo * width + i]) / (times[hi] - times[lo]);
            tangents.insert(tangents.begin() + static_cast<std::ptrdiff_t>(2 * width * k), slope.begin(), slope.end());
            macro->add(std::make_unique<SetPropertyCommand>(track, "tangents", Value(tangents)));
        }
    }
    macro->add(std::make_unique<SetPropertyCommand>(track, "times", Value(times)));
    macro->add(std::make_unique<SetPropertyCommand>(track, "values", Value(values)));
    return R(std::move(macro));
}

Result<std::unique_ptr<Command>> moveKeyCommand(const Scene& scene, NodeId id, const std::string& property, double from, double to,
                                                const std::vector<double>& value) {
    using R = Result<std::unique_ptr<Command>>;
    if (!scene.contains(id)) return R::failure("there is no node " + std::to_string(id) + " to move a key of", "scene");
    if (!std::isfinite(to)) return bad<std::unique_ptr<Command>>(scene.node(id), "a key's time must be a finite number of seconds");
    const NodeId track = trackOf(scene, id, property);
    const Node* animation = track == kNoNode ? nullptr : &scene.node(track);
    std::vector<double> times = animation ? listOf(*animation, "times") : std::vector<double>{};
    const auto at = std::find_if(times.begin(), times.end(), [from](double t) { return std::abs(t - from) <= kKeyTimeTolerance; });
    if (at == times.end())
        return bad<std::unique_ptr<Command>>(scene.node(id), "property '" + property + "' has no key at " + std::to_string(from) + " s");
    const std::size_t n = times.size(), k = static_cast<std::size_t>(at - times.begin());
    for (std::size_t j = 0; j < n; ++j)
        if (j != k && std::abs(times[j] - to) <= kKeyTimeTolerance)
            return bad<std::unique_ptr<Command>>(scene.node(id), "property '" + property + "' already has a key at " + std::to_string(to) + " s");
    std::vector<double> values = listOf(*animation, "values");
    if (values.size() % n != 0)
        return bad<std::unique_ptr<Command>>(*animation, "its keys hold " + std::to_string(values.size()) + " numbers for " + std::to_string(n) + " keys");
    const std::size_t width = values.size() / n;
    if (!value.empty()) {
        if (value.size() != width)
            return bad<std::unique_ptr<Command>>(scene.node(id), "a key of property '" + property + "' holds " + std::to_string(width) + " numbers, not " +
                                                                    std::to_string(value.size()));
        for (double v : value)
            if (!std::isfinite(v)) return bad<std::unique_ptr<Command>>(scene.node(id), "a key's value must be finite");
        std::copy(value.begin(), value.end(), values.begin() + static_cast<std::ptrdiff_t>(k * width));
    }
    // Where the key lands among the others, then each per-key list rotated to match.
    times[k] = to;
    std::size_t dest = 0;
    for (std::size_t j = 0; j < n; ++j)
        if (j != k && times[j] < to) ++dest;
    const auto moveBlock = [&](std::vector<double>& list, std::size_t stride) {
        if (list.size() != n * stride || dest == k) return;
        const auto first = list.begin();
        const auto s = static_cast<std::ptrdiff_t>(stride);
        const auto kk = static_cast<std::ptrdiff_t>(k), dd = static_cast<std::ptrdiff_t>(dest);
        if (dest < k) std::rotate(first + dd * s, first + kk * s, first + (kk + 1) * s);
        else std::rotate(first + kk * s, first + (kk + 1) * s, first + (dd + 1) * s);
    };
    moveBlock(times, 1);
    moveBlock(values, width);
    auto macro = std::make_unique<MacroCommand>("Move key");
    macro->add(std::make_unique<SetPropertyCommand>(track, "times", Value(times)));
    macro->add(std::make_unique<SetPropertyCommand>(track, "values", Value(values)));
    for (const auto& [key, stride] : {std::pair{"tcb", std::size_t(3)}, std::pair{"tangents", 2 * width}}) {
        std::vector<double> list = listOf(*animation, key);
        if (list.size() != n * stride || dest == k) continue;  // one set for every key (or none): nothing moves
        moveBlock(list, stride);
        macro->add(std::make_unique<SetPropertyCommand>(track, key, Value(list)));
    }
    return R(std::move(macro));
}

Result<std::unique_ptr<Command>> deleteKeyCommand(const Scene& scene, NodeId id, const std::string& property, double time) {
    using R = Result<std::unique_ptr<Command>>;
    if (!scene.contains(id)) return R::failure("there is no node " + std::to_string(id) + " to delete a key of", "scene");
    const NodeId track = trackOf(scene, id, property);
    std::vector<double> times = track == kNoNode ? std::vector<double>{} : listOf(scene.node(track), "times");
    const auto at = std::find_if(times.begin(), times.end(), [time](double t) { return std::abs(t - time) <= kKeyTimeTolerance; });
    if (at == times.end())
        return bad<std::unique_ptr<Command>>(scene.node(id), "property '" + property + "' has no key at " + std::to_string(time) + " s");
    if (times.size() == 1) return R(std::make_unique<RemoveNodeCommand>(track));
    std::vector<double> values = listOf(scene.node(track), "values");
    const std::size_t width = values.size() / times.size(), k = static_cast<std::size_t>(at - times.begin());
    const std::size_t n = times.size();
    times.erase(at);
    values.erase(values.begin() + static_cast<std::ptrdiff_t>(k * width), values.begin() + static_cast<std::ptrdiff_t>((k + 1) * width));
    auto macro = std::make_unique<MacroCommand>("Delete key");
    for (const auto& [list, stride] : {std::pair{"tcb", std::size_t(3)}, std::pair{"tangents", 2 * width}}) {
        std::vector<double> perKey = listOf(scene.node(track), list);
        if (perKey.size() != n * stride) continue;
        perKey.erase(perKey.begin() + static_cast<std::ptrdiff_t>(k * stride), perKey.begin() + static_cast<std::ptrdiff_t>((k + 1) * stride));
        macro->add(std::make_unique<SetPropertyCommand>(track, list, Value(perKey)));
    }
    macro->add(std::make_unique<SetPropertyCommand>(track, "times", Value(times)));
    macro->add(std::make_unique<SetPropertyCommand>(track, "values", Value(values)));
    return R(std::move(macro));
}

}  // namespace isolab::plugin
