#pragma once
/// @file PovLexer.h
/// @brief Internal to the POV-Ray subset reader (PovParser.h): its tokens, its error and the tokeniser.

#include <string>
#include <vector>

namespace isolab::raytracer::pov {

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

/// "line:column".
std::string where(int line, int column);

/// Splits the text into tokens; // and (nested, as in POV-Ray) /* */ comments are skipped.
std::vector<Token> tokenize(const std::string& s);

}  // namespace isolab::raytracer::pov
