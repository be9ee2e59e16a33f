#pragma once
/// @file PovGrammar.h
/// @brief Internal to the POV-Ray subset reader (PovParser.h): the recursive-descent parser with declared
/// identifiers and simple arithmetic, and what it builds (objects before translation, expression values).
/// Its members are defined by part: expressions and colours (PovExpressions.cpp), statements and
/// objects (PovStatements.cpp), the translation onto the JSON scene (PovParser.cpp).

#include <algorithm>
#include <array>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "PovLexer.h"
#include "PovParser.h"

namespace isolab::raytracer::pov {

using nlohmann::json;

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

inline const std::set<std::string> kObjectKeywords{"sphere", "plane", "box", "cylinder", "cone", "torus", "disc", "polygon",
                                                   "union", "intersection", "difference", "merge", "object"};

class Parser {
public:
    explicit Parser(std::vector<Token> tokens) : m_t(std::move(tokens)) {}

    PovTranslation run();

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
    Value combine(const Token& at, Value a, Value b, char op);
    Value expression();
    Value term();
    Value unary();
    Value primary();
    double scalarOf(const Value& v, const Token& at, const std::string& what);
    double scalar(const std::string& what);
    std::array<double, 3> vector3(const std::string& what);
    static json toJson(const std::array<double, 3>& a) { return json::array({a[0], a[1], a[2]}); }

    /// A colour: rgb/rgbf/rgbt/rgbft EXPR, a declared colour or vector, then red/green/blue/filter/transmit items.
    Value colourValue();
    Value colourAfterKeyword();

    // ---- statements -------------------------------------------------------------------------
    void statement();
    void declare();
    void camera(const Token& at);
    void light(const Token& at);
    void globals();

    // ---- objects ----------------------------------------------------------------------------
    Node object();
    void polygon(Node& n);
    /// translate, rotate, scale, pigment, finish, interior; false when the next word is none of them.
    bool modifier(Node& n);
    void finish(Node& n);

    // ---- translation ------------------------------------------------------------------------
    json emit(const Node& node, const json& inherited, const std::string& path, std::vector<std::pair<std::string, std::string>>& locations);
    PovTranslation translate();
};

}  // namespace isolab::raytracer::pov
