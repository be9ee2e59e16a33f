#include "CommandLine.h"

#include <charconv>
#include <cmath>

#include "isolab/volume/MemoryBudget.h"

#ifndef ISOLAB_VERSION
#define ISOLAB_VERSION "unknown"
#endif

namespace isolab::app {

namespace {

std::optional<double> parseNumber(const std::string& text) {
    double value = 0;
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, value);
    if (ec != std::errc() || ptr != end || !std::isfinite(value)) return std::nullopt;
    return value;
}

/// The options whose value names a file: where it goes, and what the message says is missing.
struct FileOption {
    const char* flag;
    std::optional<std::string> CommandLine::*field;
    const char* needs;
};

constexpr FileOption kFileOptions[] = {
    {"--screenshot", &CommandLine::screenshot, "an output file (OUT.png)"},
    {"--render", &CommandLine::render, "an output file (OUT.png)"},
    {"--session", &CommandLine::session, "a session file (FILE.isolab.json)"},
};

const FileOption* fileOption(const std::string& arg) {
    for (const FileOption& option : kFileOptions)
        if (arg == option.flag) return &option;
    return nullptr;
}

}  // namespace

Result<CommandLine> parseCommandLine(const std::vector<std::string>& args) {
    CommandLine cl;
    for (std::size_t i = 0; i < args.size(); ++i) {
        std::string arg = args[i];
        std::optional<std::string> inlineValue;
        if (arg.rfind("--", 0) == 0) {
            if (const auto eq = arg.find('='); eq != std::string::npos) {
                inlineValue = arg.substr(eq + 1);
                arg.resize(eq);
            }
        }
        auto takeValue = [&]() -> std::optional<std::string> {
            if (inlineValue) return inlineValue;
            if (i + 1 < args.size()) return args[++i];
            return std::nullopt;
        };

        if (arg == "--help" || arg == "-h") {
            cl.help = true;
        } else if (arg == "--version") {
            cl.version = true;
        } else if (const FileOption* option = fileOption(arg)) {
            const auto value = takeValue();
            if (!value || value->empty()) return Result<CommandLine>::failure(std::string(option->flag) + " needs " + option->needs);
            cl.*(option->field) = *value;
        } else if (arg == "--level") {
            const auto value = takeValue();
            if (!value) return Result<CommandLine>::failure("--level needs a value");
            const auto number = parseNumber(*value);
            if (!number) return Result<CommandLine>::failure("--level: '" + *value + "' is not a number");
            cl.level = *number;
        } else if (arg == "--max-memory") {
            const auto value = takeValue();
            if (!value) return Result<CommandLine>::failure("--max-memory needs a size (examples: 2G, 512M)");
            auto bytes = volume::parseMemorySize(*value);
            if (!bytes) return Result<CommandLine>::failure("--max-memory: " + bytes.errorText());
            cl.maxMemoryBytes = *bytes;
        } else if (arg.size() > 1 && arg[0] == '-' && !parseNumber(arg)) {
            return Result<CommandLine>::failure("unknown option '" + args[i] + "'");
        } else if (cl.path) {
            return Result<CommandLine>::failure("only one PATH may be given ('" + *cl.path + "' and '" + arg + "')");
        } else {
            cl.path = arg;
        }
    }
    if (cl.session && cl.path)
        return Result<CommandLine>::failure("give PATH or --session FILE, not both");
    if (cl.render && cl.screenshot) return Result<CommandLine>::failure("give --screenshot or --render, not both");
    if (cl.render && !cl.path && !cl.session) return Result<CommandLine>::failure("--render needs PATH or --session FILE");
    return cl;
}

std::string usageText() {
    return "Usage: isolab [PATH | --session FILE] [--screenshot OUT.png | --render OUT.png] [--level L]\n"
           "              [--max-memory SIZE] [--version] [--help]\n"
           "\n"
           "Shows a medical volume in axial, coronal and sagittal slices and as an isosurface.\n"
           "\n"
           "  PATH                  a volume file (.nii, .nii.gz, .hdr/.img, .nrrd, .nhdr, .mha, .mhd) or a DICOM folder\n"
           "  --session FILE        restore a session saved with File > Save Session (the scene: data,\n"
           "                        surfaces with their meshes, models; window/level, crosshair,\n"
           "                        camera, layout, measurements)\n"
           "  --screenshot OUT.png  load PATH, render every view once, save the window as PNG and exit\n"
           "  --render OUT.png      load PATH (or the session), ray trace its isosurface from the 3-D\n"
           "                        view's camera (800 x 600, 2 x 2 samples per pixel) without showing\n"
           "                        the window, save the image as PNG and exit; needs no display\n"
           "  --level L             isosurface level in the volume's units (default: 300 HU for CT,\n"
           "                        else the midpoint of the 1st-99th percentile range)\n"
           "  --max-memory SIZE     memory budget for volumes (2G, 512M, 1.5GiB; default: the available\n"
           "                        physical memory, or Edit > Memory Budget). A volume over it opens as\n"
           "                        a downsampled preview when it is an uncompressed .nii, a raw .nrrd/.nhdr\n"
           "                        or a raw .mha/.mhd, its isosurfaces extracted at full resolution by\n"
           "                        streaming the file (as isolab-cli iso --max-memory); others are refused\n"
           "  --version             print the version and exit\n"
           "  --help                print this help and exit\n"
           "\n"
           "Exit status: 0 success, 1 no display or OpenGL < 3.2 (--render: no renderer, the render\n"
           "failed or the image cannot be written), 2 usage error, 3 unreadable input.\n";
}

std::string versionText() { return std::string("isolab ") + ISOLAB_VERSION; }

}  // namespace isolab::app
