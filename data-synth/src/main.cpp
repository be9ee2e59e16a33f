// isolab-synth: writes a phantom volume and its analytic truth (<name>.truth.json).
// Exit status (DESIGN.md, headless contract): 0 ok, 2 usage error, 3 invalid input or failed write.
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <initializer_list>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "isolab/synth/Phantom.h"
#include "isolab/volume/VolumeIO.h"

namespace fs = std::filesystem;
using namespace isolab;

namespace {

constexpr int kExitOk = 0;
constexpr int kExitUsage = 2;
constexpr int kExitInvalid = 3;

struct UsageError {
    std::string message;
};

const char* kUsage =
    "usage: isolab-synth KIND -o OUT [options]\n"
    "  KIND: sphere, ellipsoid, torus, shepp-logan, ct-torso\n"
    "  OUT:  a file (.nii, .nii.gz, .nrrd, .nhdr, .mha, .mhd; format from the extension)\n"
    "        or a folder with --format dicom. The truth goes to <name>.truth.json beside it.\n"
    "grid:\n"
    "  --dims X,Y,Z          full grid (default 128,128,128; ct-torso 256,256,160)\n"
    "  --spacing SX,SY,SZ    mm; SZ along the slice normal (default 1,1,1; ct-torso 1.5,1.5,2)\n"
    "  --centre X,Y,Z        LPS mm of the grid centre (default 0,0,0)\n"
    "  --tilt DEG            gantry tilt: slices tilted about x, step along z (DICOM, or a writer that takes it)\n"
    "  --missing K1,K2,...   remove these slices of the full grid (DICOM only)\n"
    "intensities:\n"
    "  --noise SIGMA         additive Gaussian noise (stored units)\n"
    "  --seed N              noise seed (default 1)\n"
    "  --type T              int16 (default), uint16, uint8, float32\n"
    "  --inside V --outside V   primitives' values (default 1000 / 0; uint8 200 / 0)\n"
    "  --contrast            ct-torso: contrast-enhanced heart (300 HU)\n"
    "shape:\n"
    "  --radius MM           sphere\n"
    "  --radii A,B,C         ellipsoid semi-axes, mm\n"
    "  --major R --minor r   torus, mm\n"
    "  --shape-centre X,Y,Z  primitive centre, LPS mm (default: the grid centre)\n"
    "output:\n"
    "  --format F            nifti, nrrd, metaimage, dicom (default: from the extension)\n"
    "  --threads N           0: all cores\n"
    "  --max-memory SIZE     budget for the voxels (e.g. 2G)\n"
    "prints JSON {output, truth, dims, spacing, suggested_level, ...} on stdout.\n"
    "isolab-synth KIND --help describes one phantom.\n";

const char* kindHelp(const std::string& kind) {
    if (kind == "sphere")
        return "sphere: a ball of radius --radius (default 0.35 x the smallest extent), inside 1000, outside 0;\n"
               "  exact signed distance, suggested level 500; truth: volume 4/3 pi r^3, area 4 pi r^2.\n";
    if (kind == "ellipsoid")
        return "ellipsoid: axis-aligned, semi-axes --radii A,B,C (default 0.4/0.3/0.25 x the extents), inside 1000;\n"
               "  suggested level 500; truth: volume 4/3 pi abc, area by numerical integration.\n";
    if (kind == "torus")
        return "torus: axis along z, --major R --minor r (default 0.28 x in-plane extent, 0.4 R), inside 1000;\n"
               "  suggested level 500; truth: volume 2 pi^2 R r^2, area 4 pi^2 R r.\n";
    if (kind == "shepp-logan")
        return "shepp-logan: the 3D Shepp-Logan head (Kak & Slaney ellipsoids, modified contrast x1000:\n"
               "  skull 1000, brain 200, ventricles 0, ...), scaled to the grid; suggested level 100.\n";
    if (kind == "ct-torso")
        return "ct-torso: CT-like chest in HU (int16, no rescaling): air -1000, fat -100, soft tissue 40,\n"
               "  lungs -850, heart 40 (--contrast: 300), vertebrae 700, sternum 800, ribs 700.\n"
               "  Suggested level -550 (body minus lungs); DICOM written with rescale intercept -1024.\n";
    return nullptr;
}

double parseDouble(const std::string& text, const std::string& option) {
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v))
        throw UsageError{option + ": '" + text + "' is not a number"};
    return v;
}

int64_t parseInt(const std::string& text, const std::string& option) {
    int64_t v = 0;
    const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (text.empty() || ec != std::errc() || ptr != text.data() + text.size())
        throw UsageError{option + ": '" + text + "' is not an integer"};
    return v;
}

std::vector<std::string> splitCommas(const std::string& text) {
    std::vector<std::string> parts;
    std::size_t start = 0;
    while (true) {
        const std::size_t comma = text.find(',', start);
        parts.push_back(text.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    return parts;
}

std::array<double, 3> parseTriple(const std::string& text, const std::string& option) {
    const auto parts = splitCommas(text);
    if (parts.size() != 3) throw UsageError{option + ": expected three comma-separated numbers, got '" + text + "'"};
    return {parseDouble(parts[0], option), parseDouble(parts[1], option), parseDouble(parts[2], option)};
}

/// @p text as one of @p choices (name, value), or a usage error for @p option that lists them.
template <class T>
T parseChoice(const std::string& text, const std::string& option, std::initializer_list<std::pair<const char*, T>> choices) {
    std::string names;
    for (const auto& [name, value] : choices) {
        if (text == name) return value;
        names += (names.empty() ? "" : ", ") + std::string(name);
    }
    throw UsageError{option + ": '" + text + "' is not one of " + names};
}

volume::ScalarType parseType(const std::string& text) {
    using volume::ScalarType;
    return parseChoice<ScalarType>(
        text, "--type", {{"int16", ScalarType::Int16}, {"uint16", ScalarType::UInt16}, {"uint8", ScalarType::UInt8}, {"float32", ScalarType::Float32}});
}

volume::VolumeFormat parseFormat(const std::string& text) {
    using volume::VolumeFormat;
    return parseChoice<VolumeFormat>(text, "--format",
                                     {{"nifti", VolumeFormat::Nifti},
                                      {"nrrd", VolumeFormat::Nrrd},
                                      {"metaimage", VolumeFormat::MetaImage},
                                      {"dicom", VolumeFormat::DicomSeries}});
}

/// The format an extension names (no dependency on the file existing).
std::optional<volume::VolumeFormat> formatFromExtension(const std::string& path) {
    auto ends = [&](const char* e) {
        const std::string ext(e);
        return path.size() > ext.size() && path.compare(path.size() - ext.size(), ext.size(), ext) == 0;
    };
    if (ends(".nii") || ends(".nii.gz")) return volume::VolumeFormat::Nifti;
    if (ends(".nrrd") || ends(".nhdr")) return volume::VolumeFormat::Nrrd;
    if (ends(".mha") || ends(".mhd")) return volume::VolumeFormat::MetaImage;
    return std::nullopt;
}

struct Command {
    std::string kind;
    std::string output;
    std::optional<volume::VolumeFormat> format;
    synth::PhantomOptions options;
    bool help = false;
};

Command parse(int argc, char** argv) {
    Command cmd;
    std::vector<std::string> args(argv + 1, argv + argc);
    if (args.empty()) throw UsageError{"missing KIND (sphere, ellipsoid, torus, shepp-logan, ct-torso); see --help"};
    std::size_t n = 0;
    if (args[0] == "--help" || args[0] == "-h") {
        cmd.help = true;
        return cmd;
    }
    cmd.kind = args[n++];
    if (!kindHelp(cmd.kind)) throw UsageError{"unknown phantom '" + cmd.kind + "' (sphere, ellipsoid, torus, shepp-logan, ct-torso)"};
    cmd.options = synth::defaultOptions(cmd.kind);
    auto& o = cmd.options;
    while (n < args.size()) {
        const std::string a = args[n++];
        if (a == "--help" || a == "-h") {
            cmd.help = true;
            return cmd;
        }
        if (a == "--contrast") {
            o.contrast = true;
            continue;
        }
        if (a.rfind("-", 0) != 0) throw UsageError{"unexpected argument '" + a + "'"};
        if (n >= args.size()) throw UsageError{a + ": missing value"};
        const std::string v = args[n++];
        if (a == "-o" || a == "--output") cmd.output = v;
        else if (a == "--dims") {
            const auto parts = splitCommas(v);
            if (parts.size() != 3) throw UsageError{"--dims: expected X,Y,Z, got '" + v + "'"};
            for (int i = 0; i < 3; ++i) o.dims[i] = parseInt(parts[i], a);
        } else if (a == "--spacing") o.spacingMm = parseTriple(v, a);
        else if (a == "--centre" || a == "--center") {
            const auto c = parseTriple(v, a);
            o.centreMm = {c[0], c[1], c[2]};
        } else if (a == "--shape-centre" || a == "--shape-center") {
            const auto c = parseTriple(v, a);
            o.shapeCentreMm = synth::Vec3d{c[0], c[1], c[2]};
        } else if (a == "--tilt") o.tiltDegrees = parseDouble(v, a);
        else if (a == "--missing") {
            for (const auto& part : splitCommas(v)) o.missingSlices.push_back(parseInt(part, a));
        } else if (a == "--noise") o.noiseSigma = parseDouble(v, a);
        else if (a == "--seed") {
            const int64_t seed = parseInt(v, a);
            if (seed < 0 || seed > 0xFFFFFFFFll) throw UsageError{"--seed: must be 0..4294967295"};
            o.seed = static_cast<uint32_t>(seed);
        } else if (a == "--radius") o.radiusMm = parseDouble(v, a);
        else if (a == "--radii") o.radiiMm = parseTriple(v, a);
        else if (a == "--major") o.majorRadiusMm = parseDouble(v, a);
        else if (a == "--minor") o.minorRadiusMm = parseDouble(v, a);
        else if (a == "--inside") o.insideValue = parseDouble(v, a);
        else if (a == "--outside") o.outsideValue = parseDouble(v, a);
        else if (a == "--type") o.type = parseType(v);
        else if (a == "--format") cmd.format = parseFormat(v);
        else if (a == "--threads") {
            const int64_t t = parseInt(v, a);
            if (t < 0 || t > 1024) throw UsageError{"--threads: must be 0..1024"};
            o.threads = static_cast<int>(t);
        } else if (a == "--max-memory") {
            auto bytes = volume::parseMemorySize(v);
            if (!bytes) throw UsageError{"--max-memory: " + bytes.errorText()};
            o.budget.bytes = *bytes;
        } else throw UsageError{"unknown option '" + a + "'"};
    }
    if (cmd.output.empty()) throw UsageError{"missing -o OUT"};
    const auto fromExtension = formatFromExtension(cmd.output);
    if (!cmd.format) {
        if (!fromExtension)
            throw UsageError{"cannot tell the format of '" + cmd.output + "' (use .nii, .nii.gz, .nrrd, .nhdr, .mha, .mhd or --format dicom)"};
        cmd.format = fromExtension;
    } else if (*cmd.format == volume::VolumeFormat::DicomSeries) {
        if (fromExtension) throw UsageError{"--format dicom writes a folder, not '" + cmd.output + "'"};
    } else if (fromExtension != cmd.format) {
        throw UsageError{std::string("--format ") + volume::volumeFormatName(*cmd.format) + " does not match the extension of '" +
                         cmd.output + "'"};
    }
    if (*cmd.format != volume::VolumeFormat::DicomSeries && !o.missingSlices.empty())
        throw UsageError{"--missing: only a DICOM series (--format dicom) can hold per-slice positions"};
    if (*cmd.format == volume::VolumeFormat::DicomSeries && o.type == volume::ScalarType::Float32)
        throw UsageError{"--type float32 cannot be written as DICOM (use int16, uint16 or uint8)"};
    return cmd;
}

nlohmann::ordered_json vec(const synth::Vec3d& v) { return nlohmann::ordered_json::array({v.x, v.y, v.z}); }

}  // namespace

int main(int argc, char** argv) {
    Command cmd;
    try {
        cmd = parse(argc, argv);
    } catch (const UsageError& e) {
        std::fprintf(stderr, "isolab-synth: %s\n", e.message.c_str());
        return kExitUsage;
    }
    if (cmd.help) {
        if (!cmd.kind.empty()) std::fputs(kindHelp(cmd.kind), stdout);
        else std::fputs(kUsage, stdout);
        return kExitOk;
    }

    using Clock = std::chrono::steady_clock;
    const auto t0 = Clock::now();
    auto phantom = synth::makePhantom(cmd.kind, cmd.options);
    if (!phantom) {
        std::fprintf(stderr, "isolab-synth: %s: %s\n", cmd.kind.c_str(), phantom.errorText().c_str());
        return kExitUsage;
    }
    const auto t1 = Clock::now();

    const fs::path out = cmd.output;
    Status written = Ok{};
    if (*cmd.format == volume::VolumeFormat::DicomSeries) {
        volume::DicomWriteOptions dicom;
        dicom.seriesDescription = "isolab-synth " + cmd.kind;
        dicom.modality = cmd.kind == "ct-torso" ? "CT" : "OT";
        if (cmd.kind == "ct-torso") dicom.rescaleIntercept = -1024;
        written = volume::writeDicomSeries(phantom->volume, out, dicom);
    } else {
        written = volume::writeVolume(phantom->volume, out);
    }
    if (!written) {
        const std::string reason = written.errorText();
        const bool named = reason.find(out.string()) != std::string::npos;
        std::fprintf(stderr, "isolab-synth: %s%s\n", named ? "" : (out.string() + ": ").c_str(), reason.c_str());
        return kExitInvalid;
    }
    const fs::path truthPath = synth::truthPathFor(out);
    if (auto t = synth::writeTruth(phantom->truth, truthPath); !t) {
        std::fprintf(stderr, "isolab-synth: %s: %s\n", truthPath.string().c_str(), t.errorText().c_str());
        return kExitInvalid;
    }
    const auto t2 = Clock::now();

    const auto& vol = phantom->volume;
    const auto& truth = phantom->truth;
    nlohmann::ordered_json j;
    j["output"] = out.string();
    j["truth"] = truthPath.string();
    j["kind"] = cmd.kind;
    j["format"] = volume::volumeFormatName(*cmd.format);
    j["scalar_type"] = volume::scalarTypeName(vol.scalarType());
    j["dims"] = vol.dims();
    j["spacing"] = cmd.options.spacingMm;
    j["slice_step_mm"] = vol.geometry.spacingMm[2];
    j["tilt_degrees"] = truth.geometry.tiltDegrees;
    j["missing_slices"] = truth.geometry.missingSlices;
    j["origin"] = vec(vol.geometry.originMm);
    j["suggested_level"] = phantom->suggestedLevel;
    j["volume_mm3"] = truth.volumeMm3;
    j["area_mm2"] = truth.areaMm2;
    j["centroid_lps_mm"] = vec(truth.centroidLpsMm);
    std::vector<std::string> warnings;
    for (const auto& d : phantom.diagnostics()) warnings.push_back(d.text());
    for (const auto& d : written.diagnostics()) warnings.push_back(d.text());
    j["warnings"] = warnings;
    j["seconds"] = {{"generate", std::chrono::duration<double>(t1 - t0).count()},
                    {"write", std::chrono::duration<double>(t2 - t1).count()}};
    std::cout << j.dump(2) << std::endl;
    return kExitOk;
}
