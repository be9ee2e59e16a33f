// The POV-Ray subset (docs/raytracer-pov-subset.md) translated onto the JSON scene format, and the scene readers' entry points.
#include "PovParser.h"

#include <cmath>
#include <numbers>

#include "PovGrammar.h"
#include "SceneJson.h"

namespace isolab::raytracer {

namespace pov {

PovTranslation Parser::run() {
    while (peek().kind != Token::Kind::End) statement();
    return translate();
}

json Parser::emit(const Node& node, const json& inherited, const std::string& path, std::vector<std::pair<std::string, std::string>>& locations) {
    json material = inherited;
    for (const auto& [k, v] : node.material.items()) material[k] = v;
    if (node.children.size() == 1) {  // a one-object union or intersection is that object
        Node child = node.children.front();
        for (const auto& e : node.transform) child.transform.push_back(e);
        json childMaterial = material;
        for (const auto& [k, v] : child.material.items()) childMaterial[k] = v;
        child.material = childMaterial;
        return emit(child, json::object(), path, locations);
    }
    locations.emplace_back(path, where(node.line, node.column));
    json j = node.params;
    j["type"] = node.type;
    if (!node.transform.empty()) j["transform"] = node.transform;
    if (!node.children.empty()) {
        json children = json::array();
        for (std::size_t i = 0; i < node.children.size(); ++i) children.push_back(emit(node.children[i], material, path + "/children/" + std::to_string(i), locations));
        j["children"] = std::move(children);
    } else {
        json full = {{"colour", json::array({0, 0, 0})}};  // POV-Ray's default pigment is black
        for (const auto& [k, v] : material.items()) full[k] = v;
        j["material"] = std::move(full);
    }
    return j;
}

PovTranslation Parser::translate() {
    PovTranslation out;
    json& s = out.scene;
    json cam = json::object();
    cam["location"] = m_camera.value("location", json::array({0, 0, 0}));
    // Without look_at POV-Ray looks along its direction <0, 0, 1> from the location.
    const json& at = cam["location"];
    cam["look_at"] = m_camera.value("look_at", json::array({at[0].get<double>(), at[1].get<double>(), at[2].get<double>() + 1}));
    // With look_at POV-Ray rolls the camera by its sky vector (y) and keeps only up's length.
    if (m_camera.contains("up")) cam["up"] = m_camera.contains("look_at") ? json::array({0, 1, 0}) : m_camera["up"];
    // POV-Ray's angle is the horizontal field of view; without it, from right (<1.33, 0, 0> by default, not 4/3)
    // over direction (1): 67.25°.
    const double right = m_camera.value("right", 1.33);
    cam["angle"] = m_camera.contains("angle") ? m_camera["angle"].get<double>() : 2 * std::atan(right / 2) * 180 / std::numbers::pi;
    s["camera"] = cam;
    out.locations.emplace_back("/camera", where(m_cameraLine ? m_cameraLine : 1, m_cameraLine ? m_cameraColumn : 1));
    s["lights"] = json::array();
    for (std::size_t i = 0; i < m_lights.size(); ++i) {
        s["lights"].push_back(m_lights[i].first);
        out.locations.emplace_back("/lights/" + std::to_string(i), m_lights[i].second);
    }
    for (const auto& [k, v] : m_globals.items()) s[k] = v;
    s["objects"] = json::array();
    for (std::size_t i = 0; i < m_objects.size(); ++i) s["objects"].push_back(emit(m_objects[i], json::object(), "/objects/" + std::to_string(i), out.locations));
    return out;
}

}  // namespace pov

using pov::Parser;
using pov::PovError;
using pov::tokenize;
using pov::where;

Result<PovTranslation> translatePov(const std::string& text) {
    try {
        return Parser(tokenize(text)).run();
    } catch (const PovError& e) {
        return Result<PovTranslation>::failure(e.message, where(e.line, e.column));
    }
}

Result<std::shared_ptr<RenderScene>> parseScenePov(const std::string& text, const std::filesystem::path& baseDirectory) {
    auto pov = translatePov(text);
    if (!pov) return Result<std::shared_ptr<RenderScene>>::failureFrom(pov);
    auto scene = parseSceneJson(pov->scene.dump(), baseDirectory);
    if (scene) return scene;
    // Report the JSON reader's fault at the POV statement it came from (the longest matching path).
    std::vector<Diagnostic> d = scene.diagnostics();
    for (auto& x : d) {
        std::size_t best = 0;
        const std::pair<std::string, std::string>* hit = nullptr;
        for (const auto& loc : pov->locations)
            if ((x.location == loc.first || x.location.rfind(loc.first + "/", 0) == 0) && loc.first.size() >= best) {
                best = loc.first.size();
                hit = &loc;
            }
        if (!hit) {
            x.location = "1:1";
            continue;
        }
        const std::string rest = x.location.substr(hit->first.size());
        if (rest.size() > 1) x.message = rest.substr(1) + ": " + x.message;
        x.location = hit->second;
    }
    return Result<std::shared_ptr<RenderScene>>::failure(d);
}

Result<std::shared_ptr<RenderScene>> readScenePov(const std::filesystem::path& path) { return readSceneFile(path, parseScenePov); }

Result<std::shared_ptr<RenderScene>> readScene(const std::filesystem::path& path) {
    if (path.extension() == ".pov") return readScenePov(path);
    return readSceneJson(path);
}

}  // namespace isolab::raytracer
