// The POV-Ray subset's grammar, part 1: expressions (arithmetic on numbers, vectors and colours) and colours.
#include "PovGrammar.h"

#include <cmath>
#include <numbers>

namespace isolab::raytracer::pov {

Value Parser::combine(const Token& at, Value a, Value b, char op) {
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

Value Parser::expression() {
    Value v = term();
    while (isSymbol("+") || isSymbol("-")) {
        const Token& op = next();
        v = combine(op, v, term(), op.text[0]);
    }
    return v;
}

Value Parser::term() {
    Value v = unary();
    while (isSymbol("*") || isSymbol("/")) {
        const Token& op = next();
        v = combine(op, v, unary(), op.text[0]);
    }
    return v;
}

Value Parser::unary() {
    if (isSymbol("-")) {
        const Token& op = next();
        return combine(op, number(0), unary(), '-');
    }
    if (accept("+")) return unary();
    return primary();
}

Value Parser::primary() {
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

double Parser::scalarOf(const Value& v, const Token& at, const std::string& what) {
    if (v.kind != Value::Kind::Number) fail(at, what + " must be a number");
    return v.v[0];
}

double Parser::scalar(const std::string& what) {
    const Token& at = peek();
    return scalarOf(expression(), at, what);
}

std::array<double, 3> Parser::vector3(const std::string& what) {  // a number stands for <n, n, n>, as in POV-Ray
    const Token& at = peek();
    const Value v = expression();
    if (v.kind == Value::Kind::Number) return {v.v[0], v.v[0], v.v[0]};
    if (v.kind != Value::Kind::Vector || v.v.size() != 3) fail(at, what + " must be a 3-component vector <x, y, z>");
    return {v.v[0], v.v[1], v.v[2]};
}

Value Parser::colourValue() {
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

Value Parser::colourAfterKeyword() {
    if (isWord("color") || isWord("colour")) next();
    return colourValue();
}

}  // namespace isolab::raytracer::pov
