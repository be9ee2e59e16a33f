// bench_raytrace: the same POV-subset scenes rendered by Isolab's ray tracer (in process) and by
// POV-Ray 3.7 (`povray`, a child process), one sample per pixel, the same thread count. Prints
// JSON: per scene the median seconds of 3 runs for each, Isolab's Mrays/s, the time ratio
// povray/isolab and the image difference (mean absolute difference per channel in 0..255, the
// fraction of pixels with a channel differing by more than 16). POV-Ray writes binary PPM (+FP)
// with sRGB file gamma, matching Isolab's sRGB-encoded output.
//
//   bench_raytrace [--width W] [--height H] [--threads N] [--runs N] [--keep DIR]
//
// Exit codes: 0 done, 1 a render or read failed, 2 povray not on PATH or bad arguments.

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "PngWriter.h"
#include "PovParser.h"
#include "Renderer.h"

namespace fs = std::filesystem;
namespace rt = isolab::raytracer;

namespace {

struct Scene {
    const char* name;
    const char* text;
};

// Scenes inside docs/raytracer-pov-subset.md and valid POV-Ray 3.7. The camera's `right` gives
// POV-Ray the 4:3 aspect Isolab takes from the image size.
const Scene kScenes[] = {
    {"spheres_shadows_reflection", R"(#version 3.7;
global_settings { assumed_gamma 1.0 max_trace_level 5 }
background { color rgb <0.1, 0.1, 0.15> }
camera { location <0, 2, -7> look_at <0, 0.8, 0> right x*4/3 angle 60 }
light_source { <-5, 8, -6> color rgb <1, 1, 1> }
light_source { <6, 5, -3> color rgb <0.4, 0.4, 0.4> }
plane { y, 0 pigment { color rgb <0.8, 0.8, 0.8> } finish { reflection 0.2 } }
sphere { <-1.6, 1, 0>, 1 pigment { color rgb <0.9, 0.2, 0.2> } finish { phong 0.8 phong_size 60 } }
sphere { <0.6, 0.7, -0.8>, 0.7 pigment { color rgb <0.2, 0.8, 0.3> } finish { phong 0.5 } }
sphere { <1.8, 1.2, 1.2>, 1.2 pigment { color rgb <0.9, 0.9, 0.95> } finish { reflection 0.6 phong 0.9 phong_size 120 } }
box { <-0.5, 0, 1.5>, <0.5, 0.6, 2.5> rotate <0, 30, 0> pigment { color rgb <0.2, 0.3, 0.9> } }
)"},
    {"csg_difference_torus", R"(#version 3.7;
global_settings { assumed_gamma 1.0 }
background { color rgb <0.05, 0.05, 0.08> }
camera { location <3, 3.5, -5> look_at <0, 0.5, 0> right x*4/3 angle 55 }
light_source { <-4, 9, -7> color rgb <1, 1, 1> }
plane { y, -1 pigment { color rgb <0.6, 0.6, 0.5> } }
difference {
  box { <-1.2, -1, -1.2>, <1.2, 1.2, 1.2> }
  sphere { <0, 1.2, 0>, 1.1 }
  cylinder { <-2, 0, 0>, <2, 0, 0>, 0.45 }
  pigment { color rgb <0.85, 0.55, 0.2> }
  finish { phong 0.6 phong_size 50 }
}
torus { 1.8, 0.3 rotate <20, 0, 10> translate <0, 0.3, 0> pigment { color rgb <0.3, 0.5, 0.9> } finish { phong 0.7 } }
)"},
    {"glass_sphere_refraction", R"(#version 3.7;
global_settings { assumed_gamma 1.0 max_trace_level 8 }
background { color rgb <0.3, 0.4, 0.6> }
camera { location <0, 1.5, -6> look_at <0, 0.8, 0> right x*4/3 angle 50 }
light_source { <-3, 6, -5> color rgb <1, 1, 1> }
plane { y, 0 pigment { color rgb <0.9, 0.85, 0.7> } }
box { <-3, 0, 3>, <-1.5, 2.5, 3.5> pigment { color rgb <0.9, 0.1, 0.1> } }
box { <-0.75, 0, 3>, <0.75, 2.5, 3.5> pigment { color rgb <0.1, 0.8, 0.1> } }
box { <1.5, 0, 3>, <3, 2.5, 3.5> pigment { color rgb <0.1, 0.2, 0.9> } }
sphere { <0, 1, 0>, 1
  pigment { color rgbt <1, 1, 1, 0.9> }
  finish { ambient 0 diffuse 0.1 phong 0.9 phong_size 200 reflection 0.1 }
  interior { ior 1.5 }
}
cylinder { <1.8, 0, -0.8>, <1.8, 1.4, -0.8>, 0.4 pigment { color rgb <0.8, 0.7, 0.2> } }
)"},
};

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double round3(double v) { return std::round(v * 1000) / 1000; }
double round6(double v) { return std::round(v * 1e6) / 1e6; }

std::optional<fs::path> findOnPath(const std::string& program) {
    const char* path = std::getenv("PATH");
    if (!path) return std::nullopt;
    std::stringstream dirs(path);
    std::string dir;
    while (std::getline(dirs, dir, ':')) {
        if (dir.empty()) continue;
        const fs::path candidate = fs::path(dir) / program;
        std::error_code ec;
        if (fs::is_regular_file(candidate, ec) && access(candidate.c_str(), X_OK) == 0) return candidate;
    }
    return std::nullopt;
}

/// Single-quoted for /bin/sh.
std::string shellQuote(const std::string& s) {
    std::string out = "'";
    for (char c : s) {
        if (c == '\'') out += "'\\''";
        else out += c;
    }
    return out + "'";
}

struct Rgb8Image {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgb;  // width × height × 3, rows top to bottom
};

/// Skips whitespace and '#' comments in a PNM header.
void skipPnmSpace(std::istream& in) {
    for (;;) {
        const int c = in.peek();
        if (c == '#') {
            std::string line;
            std::getline(in, line);
        } else if (c != EOF && std::isspace(c)) {
            in.get();
        } else {
            return;
        }
    }
}

/// Reads a binary PPM (P6), 8- or 16-bit; 16-bit samples are rounded to 8 bits.
std::optional<Rgb8Image> readPpm(const fs::path& path, std::string& error) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        error = "cannot open " + path.string();
        return std::nullopt;
    }
    std::string magic;
    in >> magic;
    if (magic != "P6") {
        error = path.string() + ": not a binary PPM (P6)";
        return std::nullopt;
    }
    int w = 0, h = 0, maxval = 0;
    skipPnmSpace(in);
    in >> w;
    skipPnmSpace(in);
    in >> h;
    skipPnmSpace(in);
    in >> maxval;
    in.get();  // the single whitespace byte before the raster
    if (!in || w <= 0 || h <= 0 || maxval <= 0 || maxval > 65535) {
        error = path.string() + ": bad PPM header";
        return std::nullopt;
    }
    Rgb8Image image{w, h, {}};
    const std::size_t samples = static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3;
    image.rgb.resize(samples);
    const bool wide = maxval > 255;
    std::vector<unsigned char> raw(samples * (wide ? 2 : 1));
    in.read(reinterpret_cast<char*>(raw.data()), static_cast<std::streamsize>(raw.size()));
    if (in.gcount() != static_cast<std::streamsize>(raw.size())) {
        error = path.string() + ": truncated PPM raster";
        return std::nullopt;
    }
    for (std::size_t i = 0; i < samples; ++i) {
        const unsigned v = wide ? (static_cast<unsigned>(raw[2 * i]) << 8) | raw[2 * i + 1] : raw[i];
        image.rgb[i] = static_cast<std::uint8_t>(std::lround(255.0 * v / maxval));
    }
    return image;
}

Rgb8Image toSrgb8(const rt::Image& image) {
    Rgb8Image out{image.width, image.height, {}};
    out.rgb.reserve(image.pixels.size() * 3);
    for (const rt::Rgb& p : image.pixels) {
        out.rgb.push_back(rt::linearToSrgb8(p.r));
        out.rgb.push_back(rt::linearToSrgb8(p.g));
        out.rgb.push_back(rt::linearToSrgb8(p.b));
    }
    return out;
}

nlohmann::json compareImages(const Rgb8Image& a, const Rgb8Image& b) {
    if (a.width != b.width || a.height != b.height) return {{"error", "image sizes differ"}};
    double sum = 0;
    std::size_t differing = 0;
    const std::size_t pixels = a.rgb.size() / 3;
    for (std::size_t i = 0; i < pixels; ++i) {
        int worst = 0;
        for (std::size_t c = 0; c < 3; ++c) {
            const int d = std::abs(int(a.rgb[3 * i + c]) - int(b.rgb[3 * i + c]));
            sum += d;
            worst = std::max(worst, d);
        }
        if (worst > 16) ++differing;
    }
    return {{"mean_abs_diff", round3(sum / static_cast<double>(a.rgb.size()))},
            {"fraction_over_16", round6(static_cast<double>(differing) / static_cast<double>(pixels))}};
}

/// POV-Ray's own "Trace Time: ... (S seconds)" from its log, or a negative value.
double povrayTraceSeconds(const fs::path& log) {
    std::ifstream in(log);
    std::string line;
    while (std::getline(in, line)) {
        if (line.find("Trace Time:") == std::string::npos) continue;
        const auto open = line.rfind('(');
        if (open == std::string::npos) return -1;
        try {
            return std::stod(line.substr(open + 1));
        } catch (const std::exception&) {
            return -1;
        }
    }
    return -1;
}

int usage(const std::string& message) {
    std::cout << nlohmann::json{{"error", message}}.dump() << '\n';
    return 2;
}

}  // namespace

int main(int argc, char** argv) {
    int width = 320, height = 240, threads = 2, runs = 3;
    std::optional<fs::path> keep;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (i + 1 >= argc) return usage("missing value after " + arg);
        const std::string value = argv[++i];
        if (arg == "--keep") {
            keep = value;
            continue;
        }
        int number = 0;
        try {
            number = std::stoi(value);
        } catch (const std::exception&) {
            return usage("not a number: " + value);
        }
        if (number <= 0) return usage(arg + " must be > 0");
        if (arg == "--width") width = number;
        else if (arg == "--height") height = number;
        else if (arg == "--threads") threads = number;
        else if (arg == "--runs") runs = number;
        else return usage("unknown option " + arg + " (--width, --height, --threads, --runs, --keep)");
    }

    const auto povray = findOnPath("povray");
    if (!povray)
        return usage("povray not found on PATH (POV-Ray 3.7: scripts/setup --peers, Debian package povray)");

    std::error_code ec;
    const fs::path dir = keep ? *keep : fs::temp_directory_path() / ("isolab-bench-raytrace-" + std::to_string(::getpid()));
    fs::create_directories(dir, ec);
    if (ec) return usage("cannot create " + dir.string() + ": " + ec.message());

    using Clock = std::chrono::steady_clock;
    nlohmann::json scenes = nlohmann::json::array();
    int status = 0;
    for (const Scene& scene : kScenes) {
        const std::string base = scene.name;
        const fs::path pov = dir / (base + ".pov");
        std::ofstream(pov) << scene.text;
        nlohmann::json entry{{"scene", base}};

        // Isolab, in process: parse + BVH + render, as `isolab-cli render` does.
        std::vector<double> ours;
        std::uint64_t rays = 0;
        double renderSeconds = 0;
        std::optional<Rgb8Image> ourImage;
        std::vector<double> renderOnly;
        for (int r = 0; r < runs; ++r) {
            const auto t0 = Clock::now();
            auto parsed = rt::readScenePov(pov);
            if (!parsed) {
                entry["error"] = "isolab: " + parsed.errorText();
                break;
            }
            rt::RenderOptions options;
            options.width = width;
            options.height = height;
            options.threads = threads;
            rt::RenderStats stats;
            const rt::Image image = rt::render(**parsed, options, stats);
            ours.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
            renderOnly.push_back(stats.seconds);
            rays = stats.rays;
            if (r == 0) {
                ourImage = toSrgb8(image);
                if (auto written = rt::writeImagePng(image, dir / (base + ".isolab.png")); !written)
                    entry["isolab_png_error"] = written.errorText();
            }
        }
        if (entry.contains("error")) {
            status = 1;
            scenes.push_back(entry);
            continue;
        }
        renderSeconds = median(renderOnly);

        // POV-Ray: a child process run in the scene folder (its default I/O restrictions allow
        // writes only below the working directory), 1 sample per pixel, sRGB file gamma.
        const fs::path ppm = dir / (base + ".povray.ppm");
        const std::string command = "cd " + shellQuote(dir.string()) + " && " + shellQuote(povray->string()) +
                                    " +I" + shellQuote(base + ".pov") + " +O" + shellQuote(base + ".povray.ppm") +
                                    " +FP8 +W" + std::to_string(width) + " +H" + std::to_string(height) +
                                    " -D -A +WT" + std::to_string(threads) +
                                    " File_Gamma=sRGB >" + shellQuote(base + ".povray.log") + " 2>&1";
        std::vector<double> theirs, theirTrace;
        for (int r = 0; r < runs; ++r) {
            fs::remove(ppm, ec);
            const auto t0 = Clock::now();
            const int rc = std::system(command.c_str());
            theirs.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
            if (rc != 0) {
                entry["error"] = "povray failed (exit " + std::to_string(rc) + "), see " + (dir / (base + ".povray.log")).string();
                break;
            }
            theirTrace.push_back(povrayTraceSeconds(dir / (base + ".povray.log")));
        }
        if (entry.contains("error")) {
            status = 1;
            scenes.push_back(entry);
            continue;
        }
        std::string readError;
        const auto theirImage = readPpm(ppm, readError);

        const double oursMedian = median(ours);
        const double theirsMedian = median(theirs);
        entry["isolab_seconds"] = round6(oursMedian);
        entry["isolab_render_seconds"] = round6(renderSeconds);
        entry["isolab_rays"] = rays;
        entry["isolab_mrays_per_s"] = round3(static_cast<double>(rays) / renderSeconds / 1e6);
        entry["povray_seconds"] = round6(theirsMedian);
        entry["ratio_povray_over_isolab"] = round3(theirsMedian / oursMedian);
        const double traceMedian = median(theirTrace);
        if (traceMedian > 0) {
            entry["povray_trace_seconds"] = traceMedian;
            entry["trace_ratio_povray_over_isolab_render"] = round3(traceMedian / renderSeconds);
        }
        if (theirImage) {
            entry["image_difference"] = compareImages(*ourImage, *theirImage);
        } else {
            entry["image_difference"] = {{"error", readError}};
            status = 1;
        }
        scenes.push_back(entry);
    }

    // POV-Ray's fixed cost per run (start-up, parse, file output): an empty 1x1 scene.
    const fs::path empty = dir / "empty.pov";
    std::ofstream(empty) << "#version 3.7;\nglobal_settings { assumed_gamma 1.0 }\n";
    const std::string emptyCommand = "cd " + shellQuote(dir.string()) + " && " + shellQuote(povray->string()) +
                                     " +Iempty.pov +Oempty.ppm +FP8 +W1 +H1 -D -A +WT1 >empty.log 2>&1";
    std::vector<double> startup;
    for (int r = 0; r < runs; ++r) {
        const auto t0 = Clock::now();
        const int rc = std::system(emptyCommand.c_str());
        startup.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
        if (rc != 0) break;
    }

    nlohmann::json report{{"bench", "raytrace"},
                          {"peer", "POV-Ray 3.7 (" + povray->string() + ")"},
                          {"width", width},
                          {"height", height},
                          {"threads", threads},
                          {"samples_per_pixel", 1},
                          {"runs", runs},
                          {"timing", "wall seconds, median of runs; isolab: parse + BVH + render in process; "
                                     "povray: the whole child process; povray_trace_seconds: its own Trace Time "
                                     "(3 decimals), compared with isolab_render_seconds"},
                          {"povray_startup_seconds", round6(median(startup))},
                          {"scenes", scenes}};
    std::cout << report.dump(2) << '\n';
    if (!keep) fs::remove_all(dir, ec);
    return status;
}
