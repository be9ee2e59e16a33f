// bench_raytrace: the same POV-subset scenes rendered by Isolab's ray tracer (in process) and by
// POV-Ray 3.7 (`povray`, a child process), the same antialiasing and thread count. Prints
// JSON: per scene the median seconds of 3 runs for each, Isolab's Mrays/s, the time ratio
// povray/isolab and the image difference (mean absolute difference per channel in 0..255, the
// fraction of pixels with a channel differing by more than 16, the PSNR over the 8-bit channels),
// and the ray counts of both by kind (isolab_counts beside povray_counts). POV-Ray writes binary PPM (+FP)
// with sRGB file gamma, matching Isolab's sRGB-encoded output.
//
// Antialiasing (--aa N, default 3) is adaptive on both, POV-Ray's method 1 (+AM1 +R<N> +A<T>: a
// pixel that differs from its neighbours by more than T is supersampled with N×N rays) against
// Isolab's --adaptive (corners first, N×N where they differ by more than T); --aa 1 is one sample
// per pixel on both (-A). Defaults: 800x600, 2 threads, threshold 0.3 (POV-Ray's default).
//
//   bench_raytrace [--width W] [--height H] [--threads N] [--runs N] [--aa N] [--threshold T] [--keep DIR]
//                  [--scene NAME] [--profile N]
//
// --scene NAME runs that scene only; --profile N renders it (or every scene) N times with Isolab alone,
// POV-Ray not started, and prints the render seconds: a steady load to run under `perf record`.
//
// Exit codes: 0 done, 1 a render or read failed, 2 povray not on PATH or bad arguments.

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <sys/resource.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "PovParser.h"
#include "Renderer.h"
#include "isolab/geom/PngFile.h"

namespace fs = std::filesystem;
namespace geom = isolab::geom;
namespace rt = isolab::raytracer;

namespace {

struct Scene {
    const char* name;
    const char* text;
};

// Scenes inside docs/raytracer-pov-subset.md and valid POV-Ray 3.7. The camera's `right` gives
// POV-Ray the 4:3 aspect Isolab takes from the image size.
const Scene kScenes[] = {
    // The issue's scene: every primitive of the subset (plane, polygon, disc, sphere, cylinder, cone,
    // torus, box), one CSG difference, reflection and refraction, two lights.
    {"all_primitives", R"(#version 3.7;
global_settings { assumed_gamma 1.0 max_trace_level 6 }
background { color rgb <0.2, 0.25, 0.35> }
camera { location <0, 3, -8> look_at <0, 1, 0> right x*4/3 angle 55 }
light_source { <-6, 10, -8> color rgb <1, 1, 1> }
light_source { <7, 6, -4> color rgb <0.45, 0.45, 0.5> }
plane { y, 0 pigment { color rgb <0.75, 0.72, 0.65> } finish { reflection 0.15 } }
polygon { 4, <-5, 0, 4>, <5, 0, 4>, <5, 4, 4>, <-5, 4, 4> pigment { color rgb <0.55, 0.6, 0.75> } }
disc { <3.2, 0.01, -1.2>, y, 0.9, 0.35 pigment { color rgb <0.9, 0.3, 0.3> } }
sphere { <-2.6, 1, 0.5>, 1 pigment { color rgb <0.95, 0.95, 1> } finish { reflection 0.7 phong 0.9 phong_size 120 } }
sphere { <0.2, 0.9, -1.6>, 0.9
  pigment { color rgbt <1, 1, 1, 0.9> }
  finish { ambient 0 diffuse 0.1 phong 0.9 phong_size 200 reflection 0.1 }
  interior { ior 1.5 }
}
cylinder { <2.6, 0, 1.6>, <2.6, 2.2, 1.6>, 0.45 pigment { color rgb <0.85, 0.75, 0.2> } finish { phong 0.5 } }
cone { <-0.9, 0, 2.2>, 0.8, <-0.9, 2.4, 2.2>, 0.1 pigment { color rgb <0.3, 0.8, 0.4> } finish { phong 0.4 } }
torus { 0.9, 0.25 rotate <-60, 0, 20> translate <1.9, 1.3, -0.9> pigment { color rgb <0.3, 0.45, 0.95> } finish { phong 0.7 } }
box { <-4.3, 0, -2.2>, <-3.3, 0.8, -1.2> rotate <0, 25, 0> pigment { color rgb <0.7, 0.4, 0.9> } }
difference {
  box { <-0.7, 0, -0.7>, <0.7, 1.4, 0.7> }
  sphere { <0, 1.4, 0>, 0.85 }
  cylinder { <-1, 0.45, 0>, <1, 0.45, 0>, 0.3 }
  translate <0.6, 0, 1.2>
  pigment { color rgb <0.9, 0.55, 0.2> }
  finish { phong 0.6 phong_size 50 }
}
)"},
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
std::optional<geom::PngImage> readPpm(const fs::path& path, std::string& error) {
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
    geom::PngImage image{w, h, 3, {}};
    const std::size_t samples = static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3;
    image.pixels.resize(samples);
    const bool wide = maxval > 255;
    std::vector<unsigned char> raw(samples * (wide ? 2 : 1));
    in.read(reinterpret_cast<char*>(raw.data()), static_cast<std::streamsize>(raw.size()));
    if (in.gcount() != static_cast<std::streamsize>(raw.size())) {
        error = path.string() + ": truncated PPM raster";
        return std::nullopt;
    }
    for (std::size_t i = 0; i < samples; ++i) {
        const unsigned v = wide ? (static_cast<unsigned>(raw[2 * i]) << 8) | raw[2 * i + 1] : raw[i];
        image.pixels[i] = static_cast<std::uint8_t>(std::lround(255.0 * v / maxval));
    }
    return image;
}

nlohmann::json compareImages(const geom::PngImage& a, const geom::PngImage& b) {
    if (a.width != b.width || a.height != b.height) return {{"error", "image sizes differ"}};
    double sum = 0, sumSquares = 0;
    std::size_t differing = 0;
    const std::size_t pixels = a.pixels.size() / 3;
    for (std::size_t i = 0; i < pixels; ++i) {
        int worst = 0;
        for (std::size_t c = 0; c < 3; ++c) {
            const int d = std::abs(int(a.pixels[3 * i + c]) - int(b.pixels[3 * i + c]));
            sum += d;
            sumSquares += static_cast<double>(d) * d;
            worst = std::max(worst, d);
        }
        if (worst > 16) ++differing;
    }
    const double mse = sumSquares / static_cast<double>(a.pixels.size());
    return {{"psnr_db", mse > 0 ? round3(10 * std::log10(255.0 * 255.0 / mse)) : 999.0},
            {"mean_abs_diff", round3(sum / static_cast<double>(a.pixels.size()))},
            {"fraction_over_16", round6(static_cast<double>(differing) / static_cast<double>(pixels))}};
}

/// CPU seconds (user + system, all threads) of this process, and of its waited-for children.
double processCpuSeconds() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
double childrenCpuSeconds() {
    rusage u{};
    getrusage(RUSAGE_CHILDREN, &u);
    auto s = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
    return s(u.ru_utime) + s(u.ru_stime);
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

/// POV-Ray's render statistics: "Pixels: P Samples: S ...", "Rays: R Saved: A" and the counts by
/// kind. Its camera rays are P + S; R is those plus the reflected and refracted ones, shadow rays
/// apart ("Shadow Ray Tests", of which "Shadow Cache Hits" were answered by its shadow cache);
/// "Saved" are the rays adaptive depth control did not trace.
nlohmann::json povrayCounts(const fs::path& log) {
    std::ifstream in(log);
    std::string line;
    nlohmann::json out = nlohmann::json::object();
    auto number = [](const std::string& text, const std::string& key) -> std::optional<long long> {
        const auto at = text.find(key);
        if (at == std::string::npos) return std::nullopt;
        try {
            return std::stoll(text.substr(at + key.size()));
        } catch (const std::exception&) {
            return std::nullopt;
        }
    };
    // "Label:  N" lines of its statistics, and the key each goes to.
    const std::pair<const char*, const char*> labels[] = {
        {"Shadow Ray Tests:", "shadow_ray_tests"}, {"Shadow Cache Hits:", "shadow_cache_hits"},
        {"Reflected Rays:", "reflected"}, {"Refracted Rays:", "refracted"}, {"Transmitted Rays:", "transmitted"},
        {"Internal Reflected Rays:", "internal_reflected"}};
    while (std::getline(in, line)) {
        if (line.rfind("Pixels:", 0) == 0) {
            if (auto p = number(line, "Pixels:")) out["pixels"] = *p;
            if (auto s = number(line, "Samples:")) out["samples"] = *s;
        } else if (line.rfind("Rays:", 0) == 0) {
            if (auto r = number(line, "Rays:")) out["rays"] = *r;
            if (auto saved = number(line, "Saved:")) out["saved"] = *saved;
        } else {
            for (const auto& [label, key] : labels)
                if (line.rfind(label, 0) == 0)
                    if (auto v = number(line, label)) out[key] = *v;
        }
    }
    return out;
}

/// --profile: Isolab alone renders each selected scene @p times times (parsed once); prints the
/// median render seconds. Exit 1 when a scene does not parse.
template <class Selected>
int profileIsolab(const Selected& selected, const rt::RenderOptions& options, int times) {
    nlohmann::json scenes = nlohmann::json::array();
    for (const Scene& scene : kScenes) {
        if (!selected(scene)) continue;
        auto parsed = rt::parseScenePov(scene.text, fs::current_path());
        if (!parsed) {
            std::cout << nlohmann::json{{"scene", scene.name}, {"error", parsed.errorText()}}.dump() << '\n';
            return 1;
        }
        std::vector<double> seconds, cpu;
        rt::RenderStats stats;
        for (int r = 0; r < times; ++r) {
            const double cpu0 = processCpuSeconds();
            rt::render(**parsed, options, stats);
            cpu.push_back(processCpuSeconds() - cpu0);
            seconds.push_back(stats.seconds);
        }
        scenes.push_back({{"scene", scene.name}, {"isolab_render_seconds", round6(median(seconds))},
                          {"isolab_cpu_seconds", round6(median(cpu))}, {"isolab_rays", stats.rays}});
    }
    std::cout << nlohmann::json{{"bench", "raytrace"}, {"profile", times}, {"scenes", scenes}}.dump(2) << '\n';
    return 0;
}

int usage(const std::string& message) {
    std::cout << nlohmann::json{{"error", message}}.dump() << '\n';
    return 2;
}

}  // namespace

int main(int argc, char** argv) {
    int width = 800, height = 600, threads = 2, runs = 3, aa = 3;
    double threshold = 0.3;
    std::optional<fs::path> keep;
    std::optional<std::string> onlyScene;
    int profile = 0;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (i + 1 >= argc) return usage("missing value after " + arg);
        const std::string value = argv[++i];
        if (arg == "--keep") {
            keep = value;
            continue;
        }
        if (arg == "--scene") {
            if (std::none_of(std::begin(kScenes), std::end(kScenes), [&](const Scene& s) { return value == s.name; }))
                return usage("unknown scene " + value);
            onlyScene = value;
            continue;
        }
        if (arg == "--threshold") {
            try {
                threshold = std::stod(value);
            } catch (const std::exception&) {
                return usage("not a number: " + value);
            }
            if (!(threshold >= 0 && threshold <= 3)) return usage("--threshold must be in [0, 3]");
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
        else if (arg == "--profile") profile = number;
        else if (arg == "--aa" && number <= 9) aa = number;
        else if (arg == "--aa") return usage("--aa must be in [1, 9] (POV-Ray's Antialias_Depth)");
        else return usage("unknown option " + arg + " (--width, --height, --threads, --runs, --aa, --threshold, --keep, --scene, --profile)");
    }

    rt::RenderOptions options;
    options.width = width;
    options.height = height;
    options.threads = threads;
    options.samplesPerAxis = aa;
    options.adaptive = aa > 1;
    options.adaptiveThreshold = threshold;
    auto selected = [&](const Scene& scene) { return !onlyScene || *onlyScene == scene.name; };
    if (profile > 0) return profileIsolab(selected, options, profile);

    const auto povray = findOnPath("povray");
    if (!povray)
        return usage("povray not found on PATH (POV-Ray 3.7: scripts/setup installs it, Debian package povray)");

    std::error_code ec;
    const fs::path dir = keep ? *keep : fs::temp_directory_path() / ("isolab-bench-raytrace-" + std::to_string(::getpid()));
    fs::create_directories(dir, ec);
    if (ec) return usage("cannot create " + dir.string() + ": " + ec.message());

    using Clock = std::chrono::steady_clock;
    std::ostringstream aaFlags;
    aaFlags << "+A" << threshold << " +AM1 +R" << aa;
    const std::string povAntialias = aa > 1 ? aaFlags.str() : std::string("-A");
    nlohmann::json scenes = nlohmann::json::array();
    int status = 0;
    for (const Scene& scene : kScenes) {
        if (!selected(scene)) continue;
        const std::string base = scene.name;
        const fs::path pov = dir / (base + ".pov");
        std::ofstream(pov) << scene.text;
        nlohmann::json entry{{"scene", base}};

        // POV-Ray: a child process run in the scene folder (its default I/O restrictions allow
        // writes only below the working directory), the same antialiasing, sRGB file gamma.
        const fs::path ppm = dir / (base + ".povray.ppm");
        const std::string command = "cd " + shellQuote(dir.string()) + " && " + shellQuote(povray->string()) +
                                    " +I" + shellQuote(base + ".pov") + " +O" + shellQuote(base + ".povray.ppm") +
                                    " +FP8 +W" + std::to_string(width) + " +H" + std::to_string(height) +
                                    " -D " + povAntialias + " +WT" + std::to_string(threads) +
                                    " File_Gamma=sRGB >" + shellQuote(base + ".povray.log") + " 2>&1";

        // The two alternate run by run, so a shared machine's changing load falls on both alike.
        std::vector<double> ours, renderOnly, ourCpu, theirs, theirTrace, theirCpu;
        std::uint64_t rays = 0, primaryRays = 0, supersampled = 0;
        rt::RayCounts counts;
        std::optional<geom::PngImage> ourImage;
        for (int r = 0; r < runs && !entry.contains("error"); ++r) {
            // Isolab, in process: parse + BVH + render, as `isolab-cli render` does.
            const double cpu0 = processCpuSeconds();
            const auto t0 = Clock::now();
            auto parsed = rt::readScenePov(pov);
            if (!parsed) {
                entry["error"] = "isolab: " + parsed.errorText();
                break;
            }
            rt::RenderStats stats;
            const rt::Image image = rt::render(**parsed, options, stats);
            ours.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
            ourCpu.push_back(processCpuSeconds() - cpu0);
            renderOnly.push_back(stats.seconds);
            rays = stats.rays;
            primaryRays = stats.primaryRays;
            supersampled = stats.supersampledPixels;
            counts = stats.counts;
            if (r == 0) {
                ourImage = rt::toSrgb8(image);
                if (auto written = geom::writePng(*ourImage, dir / (base + ".isolab.png")); !written)
                    entry["isolab_png_error"] = written.errorText();
            }

            fs::remove(ppm, ec);
            const double childCpu0 = childrenCpuSeconds();
            const auto t1 = Clock::now();
            const int rc = std::system(command.c_str());
            theirs.push_back(std::chrono::duration<double>(Clock::now() - t1).count());
            theirCpu.push_back(childrenCpuSeconds() - childCpu0);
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
        const double renderSeconds = median(renderOnly);
        std::string readError;
        const auto theirImage = readPpm(ppm, readError);

        const double oursMedian = median(ours);
        const double theirsMedian = median(theirs);
        entry["isolab_seconds"] = round6(oursMedian);
        entry["isolab_render_seconds"] = round6(renderSeconds);
        entry["isolab_rays"] = rays;
        entry["isolab_primary_rays"] = primaryRays;
        entry["isolab_supersampled_pixels"] = supersampled;
        entry["povray_counts"] = povrayCounts(dir / (base + ".povray.log"));
        // The same kinds as POV-Ray's statistics: "rays" without the shadow rays, which it counts apart.
        entry["isolab_counts"] = {{"camera", counts.primary}, {"reflected", counts.reflected}, {"refracted", counts.refracted},
                                  {"rays", counts.primary + counts.reflected + counts.refracted}, {"shadow", counts.shadow},
                                  {"saved", counts.saved}};
        entry["isolab_mrays_per_s"] = round3(static_cast<double>(rays) / renderSeconds / 1e6);
        entry["povray_seconds"] = round6(theirsMedian);
        entry["isolab_cpu_seconds"] = round6(median(ourCpu));
        entry["povray_cpu_seconds"] = round6(median(theirCpu));
        entry["cpu_ratio_povray_over_isolab"] = round3(median(theirCpu) / median(ourCpu));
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
    std::vector<double> startup, startupCpu;
    for (int r = 0; r < runs; ++r) {
        const double cpu0 = childrenCpuSeconds();
        const auto t0 = Clock::now();
        const int rc = std::system(emptyCommand.c_str());
        startup.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
        startupCpu.push_back(childrenCpuSeconds() - cpu0);
        if (rc != 0) break;
    }

    nlohmann::json report{{"bench", "raytrace"},
                          {"peer", "POV-Ray 3.7 (" + povray->string() + ")"},
                          {"width", width},
                          {"height", height},
                          {"threads", threads},
                          {"antialiasing", aa > 1 ? "adaptive, " + std::to_string(aa) + "x" + std::to_string(aa) + " where neighbours differ by > threshold; povray " + povAntialias
                                                  : std::string("none: 1 sample per pixel")},
                          {"aa", aa},
                          {"threshold", threshold},
                          {"runs", runs},
                          {"timing", "wall seconds, median of runs, the two alternating run by run; isolab: parse + BVH + "
                                     "render in process; povray: the whole child process; povray_trace_seconds: its own "
                                     "Trace Time (3 decimals), compared with isolab_render_seconds; *_cpu_seconds: user + "
                                     "system CPU of the same spans (povray's child process, start-up included), less "
                                     "sensitive to other load on a shared machine"},
                          {"povray_startup_seconds", round6(median(startup))},
                          {"povray_startup_cpu_seconds", round6(median(startupCpu))},
                          {"scenes", scenes}};
    std::cout << report.dump(2) << '\n';
    if (!keep) fs::remove_all(dir, ec);
    return status;
}
