// The POV-Ray subset's grammar, part 2: statements (#declare, camera, light_source, global_settings, background) and objects.
#include "PovGrammar.h"

#include <cmath>

namespace isolab::raytracer::pov {

namespace {

const char* kTopLevel = "camera, light_source, global_settings, background, #declare, #local, #version, "
                        "sphere, plane, box, cylinder, cone, torus, disc, polygon, union, intersection, difference, merge, object";
const char* kModifiers = "translate, rotate, scale, pigment, finish, interior";

}  // namespace

void Parser::statement() {
    const Token& t = peek();
    if (t.kind == Token::Kind::Directive) {
        next();
        if (t.text == "#declare" || t.text == "#local") return declare();
        if (t.text == "#version") {
            scalar("#version");
            accept(";");
            return;
        }
        unsupported(t, "#declare, #local, #version");
    }
    if (t.kind != Token::Kind::Word) fail(t, "expected a statement, found " + describe(t));
    if (kObjectKeywords.count(t.text)) {
        m_objects.push_back(object());
        return;
    }
    next();
    if (t.text == "camera") return camera(t);
    if (t.text == "light_source") return light(t);
    if (t.text == "global_settings") return globals();
    if (t.text == "background") {
        expect("{", "after 'background'");
        const Value c = colourAfterKeyword();
        m_globals["background"] = json::array({c.v[0], c.v[1], c.v[2]});
        expect("}", "to close 'background'");
        return;
    }
    unsupported(t, kTopLevel);
}

void Parser::declare() {
    const Token& name = peek();
    if (name.kind != Token::Kind::Word) fail(name, "expected an identifier after #declare, found " + describe(name));
    static const std::set<std::string> reserved{"x", "y", "z", "pi", "rgb", "rgbf", "rgbt", "rgbft", "red", "green", "blue", "filter", "transmit", "color", "colour",
                                                "camera", "light_source", "global_settings", "background", "pigment", "finish", "interior", "translate", "rotate", "scale", "open"};
    if (reserved.count(name.text) || kObjectKeywords.count(name.text)) fail(name, "'" + name.text + "' is a keyword and cannot be declared");
    next();
    expect("=", "after the identifier being declared");
    const Token& t = peek();
    Value v;
    if (t.kind == Token::Kind::Word && kObjectKeywords.count(t.text)) {
        v.kind = Value::Kind::Object;
        v.object = std::make_shared<Node>(object());
    } else if (t.kind == Token::Kind::Word && (t.text == "color" || t.text == "colour")) {
        v = colourAfterKeyword();
    } else {
        v = expression();
    }
    accept(";");
    m_declared[name.text] = std::move(v);
}

void Parser::camera(const Token& at) {
    m_cameraLine = at.line;
    m_cameraColumn = at.column;
    expect("{", "after 'camera'");
    while (!accept("}")) {
        const Token& t = peek();
        if (t.kind != Token::Kind::Word) fail(t, "expected a camera item or '}', found " + describe(t));
        next();
        if (t.text == "location" || t.text == "look_at" || t.text == "up") {
            m_camera[t.text] = toJson(vector3("camera " + t.text));
        } else if (t.text == "angle") {
            m_camera["angle"] = scalar("camera angle");
        } else if (t.text == "right") {
            const auto r = vector3("camera right");
            if (!(r[0] > 0 && r[1] == 0 && r[2] == 0)) fail(t, "only a right vector along +x (left-handed) is supported");
            m_camera["right"] = r[0];
        } else {
            unsupported(t, "location, look_at, angle, right, up");
        }
    }
}

void Parser::light(const Token& at) {
    expect("{", "after 'light_source'");
    json l = json::object();
    l["location"] = toJson(vector3("the light position"));
    while (!accept("}")) {
        const Token& t = peek();
        if (t.kind == Token::Kind::Word && (t.text == "color" || t.text == "colour" || t.text == "rgb" || t.text == "red" || t.text == "green" || t.text == "blue")) {
            const Value c = colourAfterKeyword();
            l["colour"] = json::array({c.v[0], c.v[1], c.v[2]});
        } else if (t.kind == Token::Kind::Symbol && t.text == ",") {
            next();
        } else {
            unsupported(t, "the position <x, y, z>, color");
        }
    }
    m_lights.emplace_back(std::move(l), where(at.line, at.column));
}

void Parser::globals() {
    expect("{", "after 'global_settings'");
    while (!accept("}")) {
        const Token& t = peek();
        if (t.kind != Token::Kind::Word) fail(t, "expected a global setting or '}', found " + describe(t));
        next();
        if (t.text == "assumed_gamma") {
            const double g = scalar("assumed_gamma");
            if (std::abs(g - 1) > 1e-9) fail(t, "only assumed_gamma 1.0 is supported (colours are linear, the PNG is sRGB)");
        } else if (t.text == "max_trace_level") {
            const double n = scalar("max_trace_level");
            if (n < 1 || n != std::floor(n)) fail(t, "max_trace_level must be a whole number >= 1");
            m_globals["max_trace_level"] = n;
        } else if (t.text == "ambient_light") {
            const Value c = colourAfterKeyword();
            m_globals["ambient_light"] = json::array({c.v[0], c.v[1], c.v[2]});
        } else {
            unsupported(t, "assumed_gamma, max_trace_level, ambient_light");
        }
    }
}

Node Parser::object() {
    const Token& kw = next();
    Node n;
    n.type = kw.text;
    n.line = kw.line;
    n.column = kw.column;
    expect("{", "after '" + kw.text + "'");
    auto comma = [&] { expect(",", "between the arguments of '" + kw.text + "'"); };
    const std::string& type = kw.text;
    if (type == "sphere") {
        n.params["centre"] = toJson(vector3("the sphere centre"));
        comma();
        n.params["radius"] = scalar("the sphere radius");
    } else if (type == "plane") {
        n.params["normal"] = toJson(vector3("the plane normal"));
        comma();
        n.params["distance"] = scalar("the plane distance");
    } else if (type == "box") {
        const auto a = vector3("a box corner");
        comma();
        const auto b = vector3("a box corner");
        n.params["min"] = json::array({std::min(a[0], b[0]), std::min(a[1], b[1]), std::min(a[2], b[2])});
        n.params["max"] = json::array({std::max(a[0], b[0]), std::max(a[1], b[1]), std::max(a[2], b[2])});
    } else if (type == "cylinder") {
        n.params["base"] = toJson(vector3("the cylinder base point"));
        comma();
        n.params["cap"] = toJson(vector3("the cylinder cap point"));
        comma();
        n.params["radius"] = scalar("the cylinder radius");
    } else if (type == "cone") {
        n.params["base"] = toJson(vector3("the cone base point"));
        comma();
        n.params["base_radius"] = scalar("the cone base radius");
        comma();
        n.params["cap"] = toJson(vector3("the cone cap point"));
        comma();
        n.params["cap_radius"] = scalar("the cone cap radius");
    } else if (type == "torus") {
        n.params["major_radius"] = scalar("the torus major radius");
        comma();
        n.params["minor_radius"] = scalar("the torus minor radius");
    } else if (type == "disc") {
        n.params["centre"] = toJson(vector3("the disc centre"));
        comma();
        n.params["normal"] = toJson(vector3("the disc normal"));
        comma();
        n.params["radius"] = scalar("the disc radius");
        if (accept(",")) n.params["hole_radius"] = scalar("the disc hole radius");
    } else if (type == "polygon") {
        polygon(n);
    } else if (type == "object") {
        const Token& t = peek();
        if (t.kind == Token::Kind::Word && kObjectKeywords.count(t.text)) {
            n = object();
        } else {
            if (t.kind != Token::Kind::Word) fail(t, "expected a declared object, found " + describe(t));
            const auto it = m_declared.find(t.text);
            if (it == m_declared.end()) fail(t, "undeclared identifier " + describe(t));
            if (it->second.kind != Value::Kind::Object) fail(t, "'" + t.text + "' is not an object");
            next();
            n = *it->second.object;
        }
    } else {  // union, intersection, difference, merge
        n.type = type;  // a merge stays one: its union draws inner surfaces, the merge does not
    }
    const bool csg = type == "union" || type == "intersection" || type == "difference" || type == "merge";
    while (!accept("}")) {
        const Token& t = peek();
        if (csg && t.kind == Token::Kind::Word && kObjectKeywords.count(t.text)) {
            n.children.push_back(object());
            continue;
        }
        if (t.kind == Token::Kind::End) fail(kw, "'" + kw.text + "' is not closed: '}' missing");
        if (t.kind != Token::Kind::Word) fail(t, "expected an object modifier or '}', found " + describe(t));
        if (t.text == "open" && (n.type == "cylinder" || n.type == "cone")) {
            next();
            n.params["open"] = true;
        } else if (!modifier(n)) {
            unsupported(t, std::string(csg ? "objects, " : "") + ((n.type == "cylinder" || n.type == "cone") ? "open, " : "") + kModifiers);
        }
    }
    if (csg && n.children.empty()) fail(kw, "'" + kw.text + "' needs at least one object");
    if (type == "difference" && n.children.size() < 2) fail(kw, "'difference' needs at least two objects");
    return n;
}

void Parser::polygon(Node& n) {
    const Token& at = peek();
    const double count = scalar("the polygon point count");
    if (count < 3 || count != std::floor(count)) fail(at, "the polygon point count must be a whole number >= 3");
    std::vector<std::array<double, 3>> pts;
    for (int i = 0; i < static_cast<int>(count); ++i) {
        expect(",", "before polygon point " + std::to_string(i + 1) + " of " + std::to_string(static_cast<int>(count)));
        const Token& pt = peek();
        const Value v = expression();
        if (v.kind != Value::Kind::Vector || (v.v.size() != 2 && v.v.size() != 3)) fail(pt, "a polygon point must be <x, y> or <x, y, z>");
        pts.push_back({v.v[0], v.v[1], v.v.size() == 3 ? v.v[2] : 0.0});
        if (i > 0 && i + 1 < static_cast<int>(count) && pts.back() == pts.front()) fail(pt, "polygons of several sub-polygons are not supported");
    }
    if (accept(",")) fail(peek(), "more polygon points than the count " + std::to_string(static_cast<int>(count)));
    if (pts.size() > 3 && pts.back() == pts.front()) pts.pop_back();
    json p = json::array();
    for (const auto& q : pts) p.push_back(toJson(q));
    n.params["points"] = std::move(p);
}

bool Parser::modifier(Node& n) {
    const Token& t = peek();
    if (t.text == "translate" || t.text == "rotate") {
        next();
        n.transform.push_back({{t.text, toJson(vector3(t.text + " amount"))}});
    } else if (t.text == "scale") {
        next();
        const auto s = vector3("scale amount");
        n.transform.push_back({{"scale", toJson(s)}});
    } else if (t.text == "pigment") {
        next();
        expect("{", "after 'pigment'");
        static const std::set<std::string> colourWords{"color", "colour", "rgb", "rgbf", "rgbt", "rgbft", "red", "green", "blue"};
        if (const Token& k = peek(); k.kind == Token::Kind::Word && !colourWords.count(k.text) && !m_declared.count(k.text))
            unsupported(k, "color rgb <r, g, b>, rgbf, rgbt, rgbft, red/green/blue/filter/transmit, a declared colour");
        const Value c = colourAfterKeyword();
        n.material["colour"] = json::array({c.v[0], c.v[1], c.v[2]});
        n.material["transmit"] = std::min(1.0, c.v[3] + c.v[4]);
        if (c.v[3] > 0) n.material["filter"] = std::min({c.v[3], 1.0, c.v[3] + c.v[4]});
        expect("}", "to close 'pigment' (only a colour is supported inside it)");
    } else if (t.text == "finish") {
        next();
        finish(n);
    } else if (t.text == "interior") {
        next();
        expect("{", "after 'interior'");
        while (!accept("}")) {
            const Token& k = peek();
            if (!(k.kind == Token::Kind::Word && k.text == "ior")) unsupported(k, "ior");
            next();
            n.material["ior"] = scalar("ior");
        }
    } else {
        return false;
    }
    return true;
}

void Parser::finish(Node& n) {
    expect("{", "after 'finish'");
    while (!accept("}")) {
        const Token& k = peek();
        static const std::set<std::string> keys{"ambient", "diffuse", "phong", "phong_size", "specular", "roughness", "reflection"};
        if (!(k.kind == Token::Kind::Word && keys.count(k.text))) unsupported(k, "ambient, diffuse, phong, phong_size, specular, roughness, reflection");
        next();
        const double v = scalar(k.text);
        if (k.text == "roughness" && v <= 0) fail(k, "roughness must be > 0");
        n.material[k.text] = v;
    }
}

}  // namespace isolab::raytracer::pov
