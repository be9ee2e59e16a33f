#pragma once
// Helpers of the DICOM tests: running DCMTK's and GDCM's tools and writing files with dump2dcm.

#include <catch2/catch.hpp>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "RunProcess.h"

namespace isolab::test {

/// Runs a tool and requires it to succeed (its stderr is shown when it does not).
inline void runTool(const std::string& program, const std::vector<std::string>& args) {
    const auto r = runProcess(program, args);
    INFO(program << " stderr: " << r.err);
    REQUIRE(r.status == 0);
}

/// Writes `name` in `folder` from a dump2dcm text (one "(gggg,eeee) VR value" line per element)
/// and a raw pixel file (OB or OW).
inline std::filesystem::path dump2dcm(const std::filesystem::path& folder, const std::string& name, const std::string& header,
                                      const std::filesystem::path& pixels, const char* pixelVr = "OW") {
    const std::filesystem::path dump = folder / (name + ".dump"), file = folder / name;
    std::ofstream(dump) << header << "(7fe0,0010) " << pixelVr << " =" << pixels.string() << "\n";
    runTool("dump2dcm", {"-q", dump.string(), file.string()});
    std::filesystem::remove(dump);
    return file;
}

/// The value of voxel (i, j) of slice k in phase p of writeFourDSeries's files: the phases differ
/// everywhere but share one range, as the phases of a 4-D CT do.
inline int16_t fourDTestValue(int i, int j, int k, int p) { return static_cast<int16_t>(i + 10 * j + 100 * k + 7 * p); }

/// A 4-D CT series: phases x slices single-frame files (3 mm apart, 0.8 mm pixels), named in an
/// order that is neither phase nor position order. `key` names the element that tells the phases
/// apart: "TemporalPositionIdentifier", "TriggerTime", or "" (none does). Instance k·phases + p + 1
/// (counting from the top slice) is in a file named "...-<instance>.dcm".
inline void writeFourDSeries(const std::filesystem::path& folder, const std::string& key, const std::string& seriesUid, int columns,
                             int rows, int slices, int phases) {
    std::filesystem::create_directories(folder);
    int instance = 0;
    for (int k = slices - 1; k >= 0; --k)
        for (int p = 0; p < phases; ++p) {
            ++instance;
            const std::filesystem::path raw = folder / "px.raw";
            {
                std::ofstream out(raw, std::ios::binary);
                for (int j = 0; j < rows; ++j)
                    for (int i = 0; i < columns; ++i) {
                        const auto v = static_cast<uint16_t>(fourDTestValue(i, j, k, p));
                        const char bytes[2] = {static_cast<char>(v & 0xff), static_cast<char>(v >> 8)};
                        out.write(bytes, 2);
                    }
            }
            std::string phaseLine;
            if (key == "TemporalPositionIdentifier") phaseLine = "(0020,0100) IS [" + std::to_string(p + 1) + "]\n";
            if (key == "TriggerTime") phaseLine = "(0018,1060) DS [" + std::to_string(100 * p) + ".5]\n";
            const std::string header = "(0008,0016) UI =CTImageStorage\n"
                                       "(0008,0018) UI [" + seriesUid + "." + std::to_string(instance) + "]\n"
                                       "(0008,0060) CS [CT]\n" + phaseLine +
                                       "(0020,000e) UI [" + seriesUid + "]\n"
                                       "(0020,0013) IS [" + std::to_string(instance) + "]\n"
                                       "(0020,0032) DS [-5\\-4\\" + std::to_string(3 * k) + "]\n"
                                       "(0020,0037) DS [1\\0\\0\\0\\1\\0]\n"
                                       "(0028,0002) US 1\n(0028,0004) CS [MONOCHROME2]\n"
                                       "(0028,0010) US " + std::to_string(rows) + "\n(0028,0011) US " + std::to_string(columns) + "\n"
                                       "(0028,0030) DS [0.8\\0.8]\n(0028,0100) US 16\n(0028,0101) US 16\n(0028,0102) US 15\n(0028,0103) US 1\n";
            dump2dcm(folder, "img" + std::to_string((instance * 7) % 13) + "-" + std::to_string(instance) + ".dcm", header, raw);
            std::filesystem::remove(raw);
        }
}

}  // namespace isolab::test
