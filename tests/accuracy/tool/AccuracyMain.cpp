// isolab-accuracy: measures the phantom isosurfaces (tests/accuracy/Accuracy.h) and writes
// docs/accuracy.md (or stdout). Run through scripts/accuracy.
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>

#include "Accuracy.h"

using namespace isolab;

int main(int argc, char** argv) {
    std::string output;
    for (int i = 1; i < argc; ++i) {
        if ((!std::strcmp(argv[i], "-o") || !std::strcmp(argv[i], "--output")) && i + 1 < argc) {
            output = argv[++i];
        } else {
            std::fprintf(stderr, "usage: isolab-accuracy [-o docs/accuracy.md]   (stdout without -o)\n");
            return 2;
        }
    }
    std::vector<accuracy::Row> rows;
    int outside = 0;
    for (const auto& c : accuracy::cases()) {
        auto row = accuracy::measure(c);
        if (!row) {
            std::fprintf(stderr, "isolab-accuracy: %s: %s\n", c.id.c_str(), row.errorText().c_str());
            return 3;
        }
        if (!row->withinBounds()) {
            std::fprintf(stderr, "isolab-accuracy: %s is outside the bounds\n", c.id.c_str());
            ++outside;
        }
        rows.push_back(*row);
    }
    const std::string text = accuracy::markdown(rows);
    if (output.empty()) {
        std::cout << text;
    } else {
        const std::string temporary = output + ".tmp";
        std::ofstream(temporary, std::ios::binary) << text;
        if (std::rename(temporary.c_str(), output.c_str()) != 0) {
            std::fprintf(stderr, "isolab-accuracy: %s: cannot write\n", output.c_str());
            return 3;
        }
        std::fprintf(stderr, "isolab-accuracy: wrote %s (%zu cases, %d outside the bounds)\n", output.c_str(), rows.size(), outside);
    }
    return outside ? 1 : 0;
}
