// The `isolab` binary end to end: command line without a display, and screenshots taken under a
// private Xvfb display (xvfb-run -a), measured with QImage.
#include <catch2/catch.hpp>

#include <QImage>
#include <QRect>
#include <QSet>

#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "TestSupport.h"
#include "core/CommandLine.h"
#include "isolab/volume/VolumeIO.h"

using namespace isolab;

namespace {

struct RunResult {
    int exitCode = -1;
    std::string out, err;
};

std::string quoted(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

RunResult runCommand(const std::string& command, const test::TempDir& dir) {
    const auto out = dir / "stdout.txt";
    const auto err = dir / "stderr.txt";
    const std::string full = command + " >" + quoted(out.string()) + " 2>" + quoted(err.string()) + " </dev/null";
    const int status = std::system(full.c_str());
    RunResult r;
    r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = test::readText(out);
    r.err = test::readText(err);
    return r;
}

bool haveXvfb() { return std::string(ISOLAB_XVFB_RUN).size() > 0; }

/// Skips the test, with a warning, where xvfb-run is not installed.
#define REQUIRE_XVFB()                               \
    if (!haveXvfb()) {                               \
        WARN("xvfb-run not installed: skipped");     \
        return;                                      \
    }

/// Writes a sphere phantom to @p output with isolab-synth (`sphere -o OUTPUT` then @p options); the
/// test fails if isolab-synth does not exit 0.
void synthSphere(const std::filesystem::path& output, const std::string& options, const test::TempDir& dir) {
    const auto synth = runCommand(quoted(ISOLAB_SYNTH) + " sphere -o " + quoted(output.string()) + " " + options, dir);
    CAPTURE(synth.out, synth.err);
    REQUIRE(synth.exitCode == 0);
}

/// isolab with arguments under its own X server, with a 1600×1200 screen (the window is 1280×900).
/// The X authority file lives in the test's folder: xvfb-run's own temporary folder clean-up can
/// fail and would replace isolab's exit status by 5.
RunResult runIsolabOnXvfb(const std::string& args, const test::TempDir& dir) {
    // Settings (window/level per dataset, recent files) in the test's folder, not the user's.
    return runCommand("env XDG_CONFIG_HOME=" + quoted((dir / "config").string()) + " " + std::string(ISOLAB_XVFB_RUN) + " -a -f " + quoted((dir / "Xauthority").string()) + " -s " +
                          quoted("-screen 0 1600x1200x24") + " " + quoted(ISOLAB_APP) + " " + args,
                      dir);
}

/// "isolab: view axial X Y W H" lines of screenshot mode.
std::map<std::string, QRect> parseViews(const std::string& out) {
    std::map<std::string, QRect> views;
    std::istringstream in(out);
    std::string line;
    while (std::getline(in, line)) {
        std::istringstream words(line);
        std::string prefix, view, name;
        int x = 0, y = 0, w = 0, h = 0;
        if (words >> prefix >> view >> name >> x >> y >> w >> h && prefix == "isolab:" && view == "view")
            views[name] = QRect(x, y, w, h);
    }
    return views;
}

struct Component {
    QRect box;
    qint64 area = 0;
    double cx = 0, cy = 0;  ///< centroid relative to the region's centre, pixels (y down)
};

/// Connected (4-neighbour) regions with grey > threshold inside rect, largest first.
std::vector<Component> brightComponents(const QImage& image, const QRect& rect, int threshold) {
    const int w = rect.width(), h = rect.height();
    std::vector<char> bright(static_cast<std::size_t>(w) * h, 0);
    // The slice image is grey; coloured pixels are overlays (crosshair, contours, labels) drawn over
    // it: a thin line counts as what lies on both sides of it, so it neither splits nor joins regions.
    auto isGrey = [&](int x, int y) {
        const QRgb c = image.pixel(rect.x() + x, rect.y() + y);
        return std::max({qRed(c), qGreen(c), qBlue(c)}) - std::min({qRed(c), qGreen(c), qBlue(c)}) < 24;
    };
    auto greyBright = [&](int x, int y) {
        if (x < 0 || y < 0 || x >= w || y >= h || !isGrey(x, y)) return false;
        return qGray(image.pixel(rect.x() + x, rect.y() + y)) > threshold;
    };
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            bright[static_cast<std::size_t>(y) * w + x] =
                isGrey(x, y) ? greyBright(x, y)
                             : ((greyBright(x - 3, y) && greyBright(x + 3, y)) || (greyBright(x, y - 3) && greyBright(x, y + 3)));
    std::vector<Component> components;
    std::vector<int> stack;
    for (int start = 0; start < w * h; ++start) {
        if (!bright[static_cast<std::size_t>(start)]) continue;
        Component c;
        int x0 = w, y0 = h, x1 = -1, y1 = -1;
        double sx = 0, sy = 0;
        stack.assign(1, start);
        bright[static_cast<std::size_t>(start)] = 0;
        while (!stack.empty()) {
            const int p = stack.back();
            stack.pop_back();
            const int x = p % w, y = p / w;
            ++c.area;
            sx += x;
            sy += y;
            x0 = std::min(x0, x);
            x1 = std::max(x1, x);
            y0 = std::min(y0, y);
            y1 = std::max(y1, y);
            const int neighbours[4][2] = {{x - 1, y}, {x + 1, y}, {x, y - 1}, {x, y + 1}};
            for (const auto& n : neighbours) {
                if (n[0] < 0 || n[1] < 0 || n[0] >= w || n[1] >= h) continue;
                const auto q = static_cast<std::size_t>(n[1]) * w + n[0];
                if (bright[q]) {
                    bright[q] = 0;
                    stack.push_back(n[1] * w + n[0]);
                }
            }
        }
        c.box = QRect(QPoint(x0, y0), QPoint(x1, y1));
        c.cx = sx / double(c.area) - 0.5 * (w - 1);
        c.cy = sy / double(c.area) - 0.5 * (h - 1);
        components.push_back(c);
    }
    std::sort(components.begin(), components.end(), [](const Component& a, const Component& b) { return a.area > b.area; });
    return components;
}

int distinctGreyLevels(const QImage& image, const QRect& rect) {
    QSet<int> levels;
    for (int y = rect.top(); y <= rect.bottom(); ++y)
        for (int x = rect.left(); x <= rect.right(); ++x) levels.insert(qGray(image.pixel(x, y)));
    return levels.size();
}

}  // namespace

TEST_CASE("isolab: --version and --help work without a display", "[app][cli]") {
    test::TempDir dir;
    const auto version = runCommand("env -u DISPLAY -u WAYLAND_DISPLAY -u QT_QPA_PLATFORM " + quoted(ISOLAB_APP) + " --version", dir);
    CHECK(version.exitCode == 0);
    CHECK_THAT(version.out, Catch::StartsWith("isolab "));
    const auto help = runCommand("env -u DISPLAY -u WAYLAND_DISPLAY -u QT_QPA_PLATFORM " + quoted(ISOLAB_APP) + " --help", dir);
    CHECK(help.exitCode == 0);
    CHECK_THAT(help.out, Catch::Contains("--screenshot"));
}

TEST_CASE("isolab: usage errors exit 2, no display exits 1 with a message", "[app][cli]") {
    test::TempDir dir;
    const auto usage = runCommand(quoted(ISOLAB_APP) + " --frobnicate", dir);
    CHECK(usage.exitCode == 2);
    CHECK_THAT(usage.err, Catch::Contains("--frobnicate"));
    const auto noDisplay = runCommand("env -u DISPLAY -u WAYLAND_DISPLAY -u QT_QPA_PLATFORM " + quoted(ISOLAB_APP) + " scan.nii", dir);
    CHECK(noDisplay.exitCode == 1);
    CHECK_THAT(noDisplay.err, Catch::Contains("DISPLAY"));
}

TEST_CASE("isolab: an unreadable file exits 3 naming the file", "[app][xvfb]") {
    REQUIRE_XVFB();
    test::TempDir dir;
    const auto bad = dir / "bad.nii.gz";
    test::writeBytes(bad, test::randomBytes(4096, 7));
    const auto shot = dir / "never.png";
    const auto r = runIsolabOnXvfb(quoted(bad.string()) + " --screenshot " + quoted(shot.string()), dir);
    CAPTURE(r.out, r.err);
    CHECK(r.exitCode == 3);
    CHECK_THAT(r.err, Catch::Contains("bad.nii.gz"));
    CHECK_FALSE(std::filesystem::exists(shot));
}

TEST_CASE("isolab: a session that cannot be opened exits 3 naming the reason, in screenshot and render mode", "[app][xvfb]") {
    REQUIRE_XVFB();
    test::TempDir dir;
    const auto writeText = [](const std::filesystem::path& path, const std::string& text) { std::ofstream(path) << text; };
    // A newer session version, and a version 2 session whose mesh file is missing.
    writeText(dir / "v7.isolab.json", R"({"format": "isolab-session", "version": 7, "dataPath": "x.nii"})");
    writeText(dir / "lost.isolab.json",
                    R"({"format": "isolab-scene", "version": 2, "root": 1, "next_id": 3, "nodes": [{"id": 1, "type": "group", "children": [2]},
                       {"id": 2, "type": "mesh", "name": "m", "mesh": {"file": "lost.isolab.json.payload/mesh-0123456789abcdef.ply",
                        "vertices": 3, "triangles": 1}}], "workspace": {"session_version": 2}})");
    const auto shot = dir / "never.png";
    for (const auto& [file, expected] : {std::pair<std::string, std::string>{"v7.isolab.json", "session version 7"},
                                         std::pair<std::string, std::string>{"lost.isolab.json", "mesh-0123456789abcdef.ply' is missing"}}) {
        for (const char* mode : {" --screenshot ", " --render "}) {
            CAPTURE(file, mode);
            const auto r = runIsolabOnXvfb("--session " + quoted((dir / file).string()) + mode + quoted(shot.string()), dir);
            CAPTURE(r.out, r.err);
            CHECK(r.exitCode == 3);
            CHECK_THAT(r.err, Catch::Contains(expected));
            CHECK_FALSE(std::filesystem::exists(shot));
        }
    }
}

TEST_CASE("isolab: screenshot of an anisotropic sphere is round in every slice view", "[app][xvfb]") {
    REQUIRE_XVFB();
    test::TempDir dir;
    const auto phantom = dir / "sphere.nii.gz";
    // 0.6 × 0.7 × 2.5 mm voxels: shown in voxel proportions, coronal and sagittal would squash the
    // sphere by about 2.5 / 0.65.
    synthSphere(phantom, "--dims 96,96,40 --spacing 0.6,0.7,2.5 --radius 20", dir);

    const auto shot = dir / "sphere.png";
    const auto r = runIsolabOnXvfb(quoted(phantom.string()) + " --screenshot " + quoted(shot.string()), dir);
    CAPTURE(r.out, r.err);
    REQUIRE(r.exitCode == 0);
    REQUIRE(std::filesystem::exists(shot));

    const QImage image(QString::fromStdString(shot.string()));
    REQUIRE_FALSE(image.isNull());
    CHECK(image.width() == app::kInitialWindowWidth);
    CHECK(image.height() == app::kInitialWindowHeight);

    const auto views = parseViews(r.out);
    REQUIRE(views.size() == 4);
    for (const auto& [name, rect] : views) {
        CAPTURE(name);
        REQUIRE(image.rect().contains(rect));
        CHECK(rect.width() > 200);
        CHECK(rect.height() > 200);
        CHECK(distinctGreyLevels(image, rect) >= 16);  // not blank
    }

    // Image extents (mm) of each slice: the volume's bounding box in the view's plane.
    const std::map<std::string, std::pair<double, double>> extentsMm{
        {"axial", {96 * 0.6, 96 * 0.7}}, {"coronal", {96 * 0.6, 40 * 2.5}}, {"sagittal", {96 * 0.7, 40 * 2.5}}};
    for (const auto& [name, extent] : extentsMm) {
        CAPTURE(name);
        REQUIRE(views.count(name));
        const QRect rect = views.at(name);
        const auto components = brightComponents(image, rect, 128);
        REQUIRE_FALSE(components.empty());
        const auto& disc = components.front();
        const double width = disc.box.width(), height = disc.box.height();
        CAPTURE(width, height);
        CHECK(std::abs(width - height) <= 0.05 * std::max(width, height));
        // In the middle of the view, 40 mm across at the view's mm-to-pixel scale.
        CHECK(std::abs(disc.cx) < 0.05 * rect.width());
        CHECK(std::abs(disc.cy) < 0.05 * rect.height());
        const double pixelsPerMm = std::min(rect.width() / extent.first, rect.height() / extent.second);
        CHECK(width == Approx(40 * pixelsPerMm).epsilon(0.1));
    }

    // The 3-D view shows the lit (bone-coloured, warm) surface in its centre on a cool background.
    const QRect view3d = views.at("3d");
    const QRgb centre = image.pixel(view3d.center());
    CAPTURE(qRed(centre), qGreen(centre), qBlue(centre));
    CHECK(qRed(centre) > qBlue(centre) + 10);
    CHECK(qGray(centre) > 60);
}

TEST_CASE("isolab: slice views follow the radiological convention", "[app][xvfb]") {
    REQUIRE_XVFB();
    // Three bright balls off the centre: towards patient left (+x), posterior (+y) and superior (+z).
    test::TempDir dir;
    auto v = test::allocatedVolume({64, 64, 32}, volume::ScalarType::Int16, {1, 1, 2}, {-31.5, -31.5, -31});
    const std::vector<geom::Vec3d> balls{{15, 0, 0}, {0, 15, 0}, {0, 0, 15}};
    test::fillFromPatient<int16_t>(v, [&](const geom::Vec3d& p) {
        double value = 0;
        for (const auto& c : balls) value = std::max(value, test::smoothSphere(p, c, 8, 1));
        return value;
    });
    const auto path = dir / "balls.nii.gz";
    REQUIRE(volume::writeVolume(v, path));

    const auto shot = dir / "balls.png";
    const auto r = runIsolabOnXvfb(quoted(path.string()) + " --screenshot " + quoted(shot.string()), dir);
    CAPTURE(r.out, r.err);
    REQUIRE(r.exitCode == 0);
    const QImage image(QString::fromStdString(shot.string()));
    REQUIRE_FALSE(image.isNull());
    const auto views = parseViews(r.out);

    // Expected screen direction (x right, y down) of the two balls each plane cuts.
    struct Expectation {
        const char* view;
        double dx1, dy1, dx2, dy2;
    };
    const Expectation expectations[] = {
        {"axial", +1, 0, 0, +1},     // left → right, posterior → down
        {"coronal", +1, 0, 0, -1},   // left → right, superior → up
        {"sagittal", +1, 0, 0, -1},  // posterior → right, superior → up
    };
    for (const auto& e : expectations) {
        CAPTURE(e.view);
        REQUIRE(views.count(e.view));
        const QRect rect = views.at(e.view);
        auto components = brightComponents(image, rect, 128);
        REQUIRE(components.size() >= 2);
        components.resize(2);
        const double minOffset = 0.08 * std::min(rect.width(), rect.height());
        auto matches = [&](const Component& c, double dx, double dy) {
            auto along = [&](double value, double expected) {
                return expected == 0 ? std::abs(value) < 0.5 * minOffset : value * expected > minOffset;
            };
            return along(c.cx, dx) && along(c.cy, dy);
        };
        const auto& a = components[0];
        const auto& b = components[1];
        CAPTURE(a.cx, a.cy, b.cx, b.cy);
        CHECK(((matches(a, e.dx1, e.dy1) && matches(b, e.dx2, e.dy2)) || (matches(b, e.dx1, e.dy1) && matches(a, e.dx2, e.dy2))));
    }
}

TEST_CASE("isolab: with patient details hidden, a screenshot's title and overlays carry no name or ID", "[app][xvfb]") {
    REQUIRE_XVFB();
    test::TempDir dir;
    // isolab-synth writes patient Isolab^Phantom, ID ISOLAB0001, into a folder named after the patient.
    const auto folder = dir / "Isolab_Phantom";
    synthSphere(folder, "--format dicom --dims 48,48,20 --spacing 1,1,2 --radius 12", dir);
    const auto shot = dir / "shot.png";

    // Shown: the title and the slice overlays name the patient.
    auto r = runIsolabOnXvfb(quoted(folder.string()) + " --screenshot " + quoted(shot.string()), dir);
    CAPTURE(r.out, r.err);
    REQUIRE(r.exitCode == 0);
    std::smatch title;
    REQUIRE(std::regex_search(r.out, title, std::regex("isolab: title ([^\n]*)")));
    CHECK_THAT(title[1].str(), Catch::Contains("Isolab^Phantom"));
    CHECK_THAT(r.out, Catch::Contains("isolab: overlay axial Isolab^Phantom  ID ISOLAB0001"));

    // Hidden (the remembered QSettings switch): neither the title nor any overlay names the patient.
    std::filesystem::create_directories(dir / "config" / "Isolab");
    {
        std::ofstream conf(dir / "config" / "Isolab" / "Isolab.conf", std::ios::app);
        conf << "\n[privacy]\nhidePatientDetails=true\n";
    }
    r = runIsolabOnXvfb(quoted(folder.string()) + " --screenshot " + quoted(shot.string()), dir);
    CAPTURE(r.out, r.err);
    REQUIRE(r.exitCode == 0);
    REQUIRE(std::regex_search(r.out, title, std::regex("isolab: title ([^\n]*)")));
    CHECK_THAT(title[1].str(), Catch::Contains("Isolab"));
    std::string shown;
    const std::regex shownLine("isolab: (title|overlay) ([^\n]*)");
    for (std::sregex_iterator it(r.out.begin(), r.out.end(), shownLine), end; it != end; ++it)
        shown += (*it)[2].str() + "\n";
    CHECK_THAT(shown, Catch::Contains("synth sphere"));  // the series line stays
    for (const char* secret : {"Phantom", "ISOLAB0001"}) {
        CAPTURE(secret);
        CHECK_THAT(shown, !Catch::Contains(secret, Catch::CaseSensitive::No));
    }
    const QImage image(QString::fromStdString(shot.string()));
    CHECK_FALSE(image.isNull());
}
