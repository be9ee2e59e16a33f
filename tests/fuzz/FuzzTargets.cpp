#include "FuzzTargets.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "isolab/geom/MeshIO.h"
#include "isolab/volume/MemoryBudget.h"
#include "isolab/volume/Segmentation.h"
#include "isolab/volume/VolumeIO.h"

namespace isolab::fuzz {
namespace fs = std::filesystem;

namespace {
const char* const kNames[] = {"in.nii", "in.nii.gz", "in.nrrd", "in.mha", "in.mhd", "dicom/in.dcm", "in.ply", "in.obj", "in.stl", "size"};
constexpr std::size_t kKinds = sizeof kNames / sizeof kNames[0];

[[noreturn]] void violation(const char* what, const std::string& detail) {
    std::fprintf(stderr, "fuzz contract violation: %s: %s\n", what, detail.c_str());
    std::abort();
}
}  // namespace

std::string fileNameFor(uint8_t selector) { return kNames[selector % kKinds]; }

int runOne(const uint8_t* data, std::size_t size, const fs::path& scratchDir) {
    if (size == 0) return 0;
    const std::string name = fileNameFor(data[0]);
    const std::string body(reinterpret_cast<const char*>(data + 1), size - 1);
    if (name == "size") {
        auto parsed = volume::parseMemorySize(body);
        if (!parsed && parsed.errorText().empty()) violation("parseMemorySize", "failure without a message");
        return 0;
    }
    std::error_code ec;
    fs::remove_all(scratchDir, ec);
    fs::create_directories(scratchDir / "dicom", ec);
    const fs::path path = scratchDir / name;
    {
        std::ofstream out(path, std::ios::binary);
        out.write(body.data(), static_cast<std::streamsize>(body.size()));
    }
    if (name == "in.mhd") {  // a detached header may name a data file: give it one
        std::ofstream raw(scratchDir / "in.raw", std::ios::binary);
        raw.write(body.data(), static_cast<std::streamsize>(body.size()));
    }
    const bool mesh = name == "in.ply" || name == "in.obj" || name == "in.stl";
    if (mesh) {
        auto result = geom::readMesh(path);
        if (!result && result.errorText().find(path.filename().string()) == std::string::npos)
            violation("readMesh", "message does not name the file: " + result.errorText());
        return 0;
    }
    volume::ReadOptions options;
    options.budget.bytes = 64ull << 20;  // fuzzed headers must not make us allocate much
    options.threads = 1;
    auto result = volume::readVolume(name == "dicom/in.dcm" ? scratchDir / "dicom" : path, options);
    if (!result) {
        const std::string text = result.errorText();
        if (text.empty()) violation("readVolume", "failure without a message");
        if (text.find("in.") == std::string::npos && text.find("dicom") == std::string::npos)
            violation("readVolume", "message does not name the file: " + text);
        return 0;
    }
    // The same file as a label map of the image it is (a session's label map sidecar, a map
    // ITK-SNAP or Slicer wrote): uint16 labels on the image's grid, or a failure with a message.
    if (name != "dicom/in.dcm") {
        auto labels = volume::readLabelMap(path, result->volume, options.budget);
        if (!labels && labels.errorText().empty()) violation("readLabelMap", "failure without a message");
        if (labels && (labels->scalarType() != volume::ScalarType::UInt16 || labels->dims() != result->volume.dims()))
            violation("readLabelMap", "a label map that is not uint16 on the image's grid");
        if (labels && !volume::checkLabelMap(result->volume, *labels)) violation("readLabelMap", "a label map checkLabelMap refuses");
    }
    return 0;
}

}  // namespace isolab::fuzz
