// The POV-Ray subset (docs/raytracer-pov-subset.md): a lexer, a recursive-descent parser with
// declared identifiers and simple arithmetic, and a translation onto the JSON scene format.
#include "PovParser.h"

#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

#include "SceneJson.h"

namespace isolab::raytracer {

using nlohmann::json;

namespace {

struct PovError {
    int line = 0, column = 0;
    std::string message;
};

struct Token {
    enum class Kind { Number, Word, Directive, String, Symbol, End } kind = Kind::End;
    std::string text;
    double number = 0;
    int line = 1, column = 1;
};

std::string where(int line, int column) { return std::to_string(line) + ":" + std::to_string(column); }

/// Splits the text into tokens; // and (nested, as in POV-Ray) /* */ comments are skipped.
std::vector<Token> tokenize(const std::string& s) {
    std::vector<Token> out;
    std::size_t i = 0;
    int line = 1, column = 1;
    auto advance = [&] {
        if (s[i] == '\n') {
            ++line;
            column = 1;
        } else {
            ++column;
        }
        ++i;
    };
    while (i < s.size()) {
        const char c = s[i];
        if (std::isspace(static_cast<unsigned char>(c))) {
            advance();
            continue;
        }
        if (c == '/' && i + 1 < s.size() && s[i + 1] == '/') {
            while (i < s.size() && s[i] != '\n') advance();
            continue;
        }
        if (c == '/' && i + 1 < s.size() && s[i + 1] == '*') {
            const int l0 = line, c0 = column;
            int depth = 0;
            do {
                if (i + 1 < s.size() && s[i] == '/' && s[i + 1] == '*') {
                    ++depth;
                    advance();
                    advance();
                } else if (i + 1 < s.size() && s[i] == '*' && s[i + 1] == '/') {
                    --depth;
                    advance();
                    advance();
                } else if (i < s.size()) {
                    advance();
                }
                if (i >= s.size() && depth > 0) throw PovError{l0, c0, "unterminated /* comment"};
            } while (depth > 0);
            continue;
        }
        Token t;
        t.line = line;
        t.column = column;
        if (std::isdigit(static_cast<unsigned char>(c)) || (c == '.' && i + 1 < s.size() && std::isdigit(static_cast<unsigned char>(s[i + 1])))) {
            const std::size_t start = i;
            while (i < s.size() && (std::isdigit(static_cast<unsigned char>(s[i])) || s[i] == '.')) advance();
            if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
                const std::size_t save = i;
                const int saveColumn = column;
                advance();
                if (i < s.size() && (s[i] == '+' || s[i] == '-')) advance();
                if (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) {
                    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) advance();
                } else {
                    i = save;
                    column = saveColumn;
                }
            }
            t.kind = Token::Kind::Number;
            t.text = s.substr(start, i - start);
            std::size_t used = 0;
            try {
                t.number = std::stod(t.text, &used);
            } catch (const std::exception&) {
                used = 0;
            }
            if (used != t.text.size()) throw PovError{t.line, t.column, "malformed number '" + t.text + "'"};
        } else if (std::isalpha(static_cast<unsigned char>(c)) || c == '_' || c == '#') {
            const std::size_t start = i;
            advance();
            while (i < s.size() && (std::isalnum(static_cast<unsigned char>(s[i])) || s[i] == '_')) advance();
            t.kind = c == '#' ? Token::Kind::Directive : Token::Kind::Word;
            t.text = s.substr(start, i - start);
            if (t.text == "#") throw PovError{t.line, t.column, "'#' must be followed by a directive name"};
        } else if (c == '"') {
            advance();
            const std::size_t start = i;
            while (i < s.size() && s[i] != '"' && s[i] != '\n') advance();
            if (i >= s.size() || s[i] != '"') throw PovError{t.line, t.column, "unterminated string"};
            t.kind = Token::Kind::String;
            t.text = s.substr(start, i - start);
            advance();
        } else if (std::string_view("{}<>(),;=+-*/").find(c) != std::string_view::npos) {
            t.kind = Token::Kind::Symbol;
            t.text = std::string(1, c);
            advance();
        } else {
            throw PovError{line, column, std::string("unexpected character '") + c + "'"};
        }
        out.push_back(std::move(t));
    }
    Token end;
    end.line = line;
    end.column = column;
    out.push_back(end);
    return out;
}

/// A POV object before translation: its JSON keys, CSG children, transforms and the material items
/// it sets itself (a CSG parent's items reach the children that do not set them).
struct Node {
    std::string type;
    json params = json::object();
    std::vector<Node> children;
    json transform = json::array();
    json material = json::object();
    int line = 0, column = 0;
};

/// An expression's value: a number, a vector (2–5 components), a colour (r, g, b, filter,
/// transmit) or a declared object.
struct Value {
    enum class Kind { Number, Vector, Colour, Object } kind = Kind::Number;
    std::vector<double> v;
    std::shared_ptr<Node> object;
};

const std::set<std::string> kObjectKeywords{"sphere", "plane", "box", "cylinder", "cone", "torus", "disc", "polygon",
                                            "union", "intersection", "difference", "merge", "object"};
const char* kTopLevel = "camera, light_source, global_settings, background, #declare, #local, #version, "
                        "sphere, plane, box, cylinder, cone, torus, disc, polygon, union, intersection, difference, merge, object";
const char* kModifiers = "translate, rotate, scale, pigment, finish, interior";

class Parser {
public:
    explicit Parser(std::vector<Token> tokens) : m_t(std::move(tokens)) {}

    PovTranslation run() {
        while (peek().kind != Token::Kind::End) statement();
        return translate();
    }

private:
    std::vector<Token> m_t;
    std::size_t m_at = 0;
    std::map<std::string, Value> m_declared;
    std::vector<Node> m_objects;
    json m_camera = json::object();
    int m_cameraLine = 0, m_cameraColumn = 0;
    std::vector<std::pair<json, std::string>> m_lights;
    json m_globals = json::object();

    const Token& peek(std::size_t ahead = 0) const { return m_t[std::min(m_at + ahead, m_t.size() - 1)]; }
    const Token& next() {
        const Token& t = m_t[m_at];
        if (m_at + 1 < m_t.size()) ++m_at;
        return t;
    }
    [[noreturn]] static void fail(const Token& t, const std::string& message) { throw PovError{t.line, t.column, message}; }
    static std::string describe(const Token& t) { return t.kind == Token::Kind::End ? "the end of the file" : "'" + t.text + "'"; }
    bool isSymbol(const char* s, std::size_t ahead = 0) const { return peek(ahead).kind == Token::Kind::Symbol && peek(ahead).text == s; }
    bool isWord(const char* s) const { return peek().kind == Token::Kind::Word && peek().text == s; }
    bool accept(const char* s) {
        if (!isSymbol(s)) return false;
        next();
        return true;
    }
    void expect(const char* s, const std::string& context) {
        if (!accept(s)) fail(peek(), std::string("expected '") + s + "' " + context + ", found " + describe(peek()));
    }
    [[noreturn]] void unsupported(const Token& t, const std::string& supported) {
        fail(t, describe(t) + " is not supported (supported: " + supported + ")");
    }

    // ---- expressions ------------------------------------------------------------------------
    static Value number(double x) { return {Value::Kind::Number, {x}, nullptr}; }

    Value combine(const Token& at, Value a, Value b, char op) {
        if (a.kind == Value::Kind::Object || b.kind == Value::Kind::Object) fail(at, "objects cannot take part in arithmetic");
        const bool scalarA = a.kind == Value::Kind::Number, scalarB = b.kind == Value::Kind::Number;
        Value r;
        r.kind = a.kind == Value::Kind::Colour || b.kind == Value::Kind::Colour ? Value::Kind::Colour
               : scalarA && scalarB ? Value::Kind::Number : Value::Kind::Vector;
        if (!scalarA && !scalarB && a.v.size() != b.v.size()) fail(at, "vectors of different sizes (" + std::to_string(a.v.size()) + " and " + std::to_string(b.v.size()) + ")");
        const std::size_t n = std::max(a.v.size(), b.v.size());
        if (scalarA) a.v.assign(n, a.v[0]);
        if (scalarB) b.v.assign(n, b.v[0]);
        r.v.resize(n);
        for (std::size_t i = 0; i < n; ++i) {
            switch (op) {
            case '+': r.v[i] = a.v[i] + b.v[i]; break;
            case '-': r.v[i] = a.v[i] - b.v[i]; break;
            case '*': r.v[i] = a.v[i] * b.v[i]; break;
            default:
                if (b.v[i] == 0) fail(at, "division by zero");
                r.v[i] = a.v[i] / b.v[i];
            }
        }
        return r;
    }
    Value expression() {
        Value v = term();
        while (isSymbol("+") || isSymbol("-")) {
            const Token& op = next();
            v = combine(op, v, term(), op.text[0]);
        }
        return v;
    }
    Value term() {
        Value v = unary();
        while (isSymbol("*") || isSymbol("/")) {
            const Token& op = next();
            v = combine(op, v, unary(), op.text[0]);
        }
        return v;
    }
    Value unary() {
        if (isSymbol("-")) {
            const Token& op = next();
            return combine(op, number(0), unary(), '-');
        }
        if (accept("+")) return unary();
        return primary();
    }
    Value primary() {
        const Token& t = peek();
        if (t.kind == Token::Kind::Number) {
            next();
            return number(t.number);
        }
        if (accept("(")) {
            Value v = expression();
            expect(")", "to close '('");
            return v;
        }
        if (accept("<")) {
            Value v;
            v.kind = Value::Kind::Vector;
            do {
                v.v.push_back(scalarOf(expression(), t, "a vector component"));
            } while (accept(","));
            expect(">", "to close the vector");
            if (v.v.size() < 2 || v.v.size() > 5) fail(t, "a vector has 2 to 5 components, not " + std::to_string(v.v.size()));
            return v;
        }
        if (t.kind == Token::Kind::Word) {
            if (t.text == "x" || t.text == "y" || t.text == "z") {
                next();
                Value v{Value::Kind::Vector, {0, 0, 0}, nullptr};
                v.v[static_cast<std::size_t>(t.text[0] - 'x')] = 1;
                return v;
            }
            if (t.text == "pi") {
                next();
                return number(std::numbers::pi);
            }
            if (t.text == "rgb" || t.text == "rgbf" || t.text == "rgbt" || t.text == "rgbft" || t.text == "red" || t.text == "green" || t.text == "blue") return colourValue();
            if (auto it = m_declared.find(t.text); it != m_declared.end()) {
                next();
                return it->second;
            }
            if (kObjectKeywords.count(t.text) || t.text == "color" || t.text == "colour") fail(t, "expected a number or vector, found " + describe(t));
            fail(t, "undeclared identifier " + describe(t));
        }
        fail(t, "expected a number or vector, found " + describe(t));
    }
    double scalarOf(const Value& v, const Token& at, const std::string& what) {
        if (v.kind != Value::Kind::Number) fail(at, what + " must be a number");
        return v.v[0];
    }
    double scalar(const std::string& what) {
        const Token& at = peek();
        return scalarOf(expression(), at, what);
    }
    std::array<double, 3> vector3(const std::string& what) {  // a number stands for <n, n, n>, as in POV-Ray
        const Token& at = peek();
        const Value v = expression();
        if (v.kind == Value::Kind::Number) return {v.v[0], v.v[0], v.v[0]};
        if (v.kind != Value::Kind::Vector || v.v.size() != 3) fail(at, what + " must be a 3-component vector <x, y, z>");
        return {v.v[0], v.v[1], v.v[2]};
    }
    static json toJson(const std::array<double, 3>& a) { return json::array({a[0], a[1], a[2]}); }

    /// A colour: rgb/rgbf/rgbt/rgbft EXPR, a declared colour or vector, then red/green/blue/filter/transmit items.
    Value colourValue() {
        Value c{Value::Kind::Colour, {0, 0, 0, 0, 0}, nullptr};
        const Token& t = peek();
        static const std::map<std::string, std::size_t> sizes{{"rgb", 3}, {"rgbf", 4}, {"rgbt", 4}, {"rgbft", 5}};
        static const std::map<std::string, std::size_t> items{{"red", 0}, {"green", 1}, {"blue", 2}, {"filter", 3}, {"transmit", 4}};
        if (t.kind == Token::Kind::Word && sizes.count(t.text)) {
            next();
            const std::size_t n = sizes.at(t.text);
            const Token& at = peek();
            const Value v = expression();
            std::vector<double> comp;
            if (v.kind == Value::Kind::Number) comp.assign(n, v.v[0]);
            else if ((v.kind == Value::Kind::Vector || v.kind == Value::Kind::Colour) && v.v.size() >= n) comp.assign(v.v.begin(), v.v.begin() + static_cast<std::ptrdiff_t>(n));
            else fail(at, "'" + t.text + "' takes a number or a vector of " + std::to_string(n) + " components");
            for (std::size_t i = 0; i < 3; ++i) c.v[i] = comp[i];
            if (t.text == "rgbf" || t.text == "rgbft") c.v[3] = comp[3];
            if (t.text == "rgbt") c.v[4] = comp[3];
            if (t.text == "rgbft") c.v[4] = comp[4];
        } else if (!(t.kind == Token::Kind::Word && items.count(t.text))) {
            const Value v = expression();
            if (v.kind == Value::Kind::Colour) c = v;
            else if (v.kind == Value::Kind::Vector && v.v.size() >= 3) for (std::size_t i = 0; i < v.v.size(); ++i) c.v[i] = v.v[i];
            else fail(t, "expected a colour (rgb <r, g, b>, rgbf <r, g, b, f>, a declared colour or red/green/blue)");
        }
        while (peek().kind == Token::Kind::Word && items.count(peek().text)) {
            const std::size_t i = items.at(next().text);
            c.v[i] = scalar("a colour component");
        }
        return c;
    }
    Value colourAfterKeyword() {
        if (isWord("color") || isWord("colour")) next();
        return colourValue();
    }

    // ---- statements -------------------------------------------------------------------------
    void statement() {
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

    void declare() {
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

    void camera(const Token& at) {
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

    void light(const Token& at) {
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

    void globals() {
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

    // ---- objects ----------------------------------------------------------------------------
    Node object() {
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
            n.type = type == "merge" ? "union" : type;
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

    void polygon(Node& n) {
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

    /// translate, rotate, scale, pigment, finish, interior; false when the next word is none of them.
    bool modifier(Node& n) {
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

    void finish(Node& n) {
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

    // ---- translation ------------------------------------------------------------------------
    json emit(const Node& node, const json& inherited, const std::string& path, std::vector<std::pair<std::string, std::string>>& locations) {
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

    PovTranslation translate() {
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
};

}  // namespace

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

Result<std::shared_ptr<RenderScene>> readScenePov(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return Result<std::shared_ptr<RenderScene>>::failure("cannot open the scene file", path.string());
    std::stringstream buffer;
    buffer << in.rdbuf();
    auto scene = parseScenePov(buffer.str(), path.parent_path());
    if (!scene) {
        std::vector<Diagnostic> d = scene.diagnostics();
        for (auto& x : d) x.location = path.string() + ":" + x.location;
        return Result<std::shared_ptr<RenderScene>>::failure(d);
    }
    return scene;
}

Result<std::shared_ptr<RenderScene>> readScene(const std::filesystem::path& path) {
    if (path.extension() == ".pov") return readScenePov(path);
    return readSceneJson(path);
}

}  // namespace isolab::raytracer
