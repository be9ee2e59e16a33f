// The POV-Ray subset's lexer: scene text to tokens (numbers, words, directives, strings, symbols), comments skipped.
#include "PovLexer.h"

#include <cctype>
#include <cmath>

namespace isolab::raytracer::pov {

std::string where(int line, int column) { return std::to_string(line) + ":" + std::to_string(column); }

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

}  // namespace isolab::raytracer::pov
