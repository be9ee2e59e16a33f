// isolab-view: a standalone GLFW + OpenGL 3.3 core viewer for meshes and document scenes (course
// notes 1.1.3, 1.1.5, 2.2): z-buffer scan conversion with flat, Gouraud and Phong shading, wireframe
// and hidden-line drawing, and `--snapshot` for headless use under Xvfb. Scenes are the ones the
// ray tracer renders (SceneLoader.h), drawn as polygons.
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <GLFW/glfw3.h>

#include "Camera.h"
#include "GlFunctions.h"
#include "MeshSet.h"
#include "Overlay.h"
#include "Renderer.h"
#include "SceneLoader.h"
#include "isolab/plugin/PluginHost.h"

namespace isolab::view {
namespace {

enum ExitCode { ExitOk = 0, ExitNoDisplay = 1, ExitUsage = 2, ExitBadInput = 3, ExitWriteFailed = 4 };

constexpr const char* kUsage = R"(usage: isolab-view FILE... [options]

Shows PLY, STL, OBJ and OFF triangle meshes and document scenes (several files allowed) with
OpenGL 3.3 core, by z-buffer polygon scan conversion.

scenes: SCENE.json ("format": "isolab-scene", as the application and isolab-cli save them) or a
  file a plugin's scene importer reads (SCENE.pov through the ray tracer plugin; plugins load from
  $ISOLAB_PLUGIN_PATH, the user folder and the install folder, as for isolab-cli). Every visible
  node is drawn with its transforms composed from the root: mesh payloads as they are, primitive
  nodes tessellated by libgeom at their resolution, csg nodes by libgeom's level-set polygon CSG at
  their voxel_size (a plane operand as a box round the others), ray tracer planes as a quad clipped to a cube of 3 times the scene's radius,
  polygons triangulated; quadrics and other nodes it cannot draw are skipped with a warning naming
  the node. Objects take their material's diffuse colour; the first 4 point or directional lights
  shade the view (none: a headlight); the scene's camera (vertical fov) is the initial view.

colours: meshes with vertex colours (a PLY file's red, green, blue; a scene mesh's) are drawn in
  them, interpolated across each triangle; a mesh node with baked_lighting (its colours are a
  radiosity solution) is drawn unlit, as its colours are.

options:
  --snapshot OUT.png        render one frame offscreen, write it (atomically), print
                            {"triangles", "vertices_sent", "fps_estimate", ...} as JSON, exit
  --width W --height H      image or window size in pixels (default 800 x 600)
  --shading flat|gouraud|phong          (default phong)
  --mode solid|wireframe|hidden-line    (default solid)
  --projection perspective|orthographic (default perspective, 30 degree vertical field of view)
  --azimuth DEG --elevation DEG         view direction (default 30, 20; azimuth 0 looks from -y,
                            elevation 90 from +z); the bounding sphere fills 1/1.1 of the view.
                            Either one replaces a scene's camera by this framing.
  --no-scene-camera         frame the scene as a mesh (the angles above) instead of using its camera
  --voxel-size MM           level-set voxel size for every csg node (default: each node's voxel_size)
  --time S                  show a document scene at time S seconds: its animation nodes evaluated
                            there (default 0)
  --no-back-colour          draw back faces in the front colour (default: orange back faces)
  --overlay                 draw the statistics overlay into the snapshot too
  --no-reorder              keep the files' triangle order (default: reorder for the vertex cache)
  --help, --version

mouse: left drag orbit, right or middle drag (or shift + left) pan, wheel zoom
keys:  1 flat  2 Gouraud  3 Phong   S solid  W wireframe  H hidden-line
       B back-face colour on/off  P perspective/orthographic  O overlay on/off
       R reset view  Q or Esc quit

exit status: 0 ok, 1 no display or no OpenGL 3.3, 2 usage, 3 unreadable mesh or scene (or no
             importer for a scene's extension), 4 snapshot not written
)";

struct Options {
    std::vector<std::filesystem::path> inputs;
    std::optional<std::filesystem::path> snapshot;
    int width = 800, height = 600;
    RenderSettings render;
    Projection projection = Projection::Perspective;
    float azimuthDeg = 30, elevationDeg = 20;
    bool overlayInSnapshot = false;
    bool reorder = true;
    bool anglesGiven = false;  ///< --azimuth or --elevation: frame, ignore a scene camera
    bool sceneCamera = true;
    std::optional<double> voxelSize;  ///< --voxel-size
    double time = 0;                  ///< --time
};

int usageError(const std::string& message) {
    std::fprintf(stderr, "isolab-view: %s (see --help)\n", message.c_str());
    return ExitUsage;
}

// Returns an exit code to stop with, or -1 to go on.
int parseArguments(int argc, char** argv, Options& o) {
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto value = [&](const char* name) -> const char* {
            if (i + 1 >= argc) return nullptr;
            (void)name;
            return argv[++i];
        };
        auto number = [&](float& out) -> bool {
            const char* v = value(a.c_str());
            if (!v) return false;
            char* end = nullptr;
            out = std::strtof(v, &end);
            return end != v && *end == '\0' && std::isfinite(out);
        };
        if (a == "--help" || a == "-h") {
            std::fputs(kUsage, stdout);
            return ExitOk;
        }
        if (a == "--version") {
            std::printf("isolab-view %s\n", ISOLAB_VERSION);
            return ExitOk;
        }
        if (a == "--snapshot") {
            const char* v = value("--snapshot");
            if (!v) return usageError("--snapshot needs a file name");
            o.snapshot = v;
        } else if (a == "--width" || a == "--height") {
            float f = 0;
            if (!number(f) || f < 1 || f > 16384 || f != std::floor(f))
                return usageError(a + " needs a whole number of pixels from 1 to 16384");
            (a == "--width" ? o.width : o.height) = static_cast<int>(f);
        } else if (a == "--shading") {
            const char* v = value("--shading");
            const std::string s = v ? v : "";
            if (s == "flat") o.render.shading = Shading::Flat;
            else if (s == "gouraud") o.render.shading = Shading::Gouraud;
            else if (s == "phong") o.render.shading = Shading::Phong;
            else return usageError("--shading takes flat, gouraud or phong, not '" + s + "'");
        } else if (a == "--mode") {
            const char* v = value("--mode");
            const std::string s = v ? v : "";
            if (s == "solid") o.render.mode = DrawMode::Solid;
            else if (s == "wireframe") o.render.mode = DrawMode::Wireframe;
            else if (s == "hidden-line") o.render.mode = DrawMode::HiddenLine;
            else return usageError("--mode takes solid, wireframe or hidden-line, not '" + s + "'");
        } else if (a == "--projection") {
            const char* v = value("--projection");
            const std::string s = v ? v : "";
            if (s == "perspective") o.projection = Projection::Perspective;
            else if (s == "orthographic") o.projection = Projection::Orthographic;
            else return usageError("--projection takes perspective or orthographic, not '" + s + "'");
        } else if (a == "--azimuth") {
            if (!number(o.azimuthDeg)) return usageError("--azimuth needs a number of degrees");
            o.anglesGiven = true;
        } else if (a == "--elevation") {
            if (!number(o.elevationDeg) || std::fabs(o.elevationDeg) > 90)
                return usageError("--elevation needs degrees from -90 to 90");
            o.anglesGiven = true;
        } else if (a == "--voxel-size") {
            float f = 0;
            if (!number(f) || !(f > 0)) return usageError("--voxel-size needs a positive number of mm");
            o.voxelSize = f;
        } else if (a == "--time") {
            float f = 0;
            if (!number(f) || !std::isfinite(f)) return usageError("--time needs a number of seconds");
            o.time = f;
        } else if (a == "--no-scene-camera") {
            o.sceneCamera = false;
        } else if (a == "--no-back-colour") {
            o.render.distinctBackFaces = false;
        } else if (a == "--overlay") {
            o.overlayInSnapshot = true;
        } else if (a == "--no-reorder") {
            o.reorder = false;
        } else if (a.size() > 1 && a[0] == '-') {
            return usageError("unknown option '" + a + "'");
        } else {
            o.inputs.emplace_back(a);
        }
    }
    if (o.inputs.empty()) return usageError("no mesh or scene given");
    return -1;
}

std::string g_glfwError;
void onGlfwError(int code, const char* description) {
    g_glfwError = description ? description : ("GLFW error " + std::to_string(code));
}

std::string formatCount(double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.0f", v);
    return buf;
}

std::vector<std::string> overlayLines(const DrawStats& s, double fps, const RenderSettings& r, Projection p) {
    char line[3][128];
    std::snprintf(line[0], sizeof line[0], "FPS %.1f", fps);
    std::snprintf(line[1], sizeof line[1], "TRIANGLES %zu  INDICES %zu  VERTICES SENT %s (%.2f/TRI)", s.triangles,
                  s.indices, formatCount(s.verticesSent).c_str(), s.verticesPerTriangle());
    std::snprintf(line[2], sizeof line[2], "%s %s %s%s", shadingName(r.shading), drawModeName(r.mode),
                  p == Projection::Perspective ? "perspective" : "orthographic",
                  r.distinctBackFaces ? "" : " (no back colour)");
    return {line[0], line[1], line[2]};
}

struct Viewer {
    OrbitCamera camera;
    const MeshSet* set = nullptr;
    Options* options = nullptr;
    std::optional<SceneCamera> sceneCamera;  ///< used unless the options say otherwise
    bool showOverlay = true;
    double lastX = 0, lastY = 0;
    int dragButton = -1;  // GLFW_MOUSE_BUTTON_LEFT orbit, else pan
    bool shiftDrag = false;

    bool usesSceneCamera() const { return sceneCamera && options->sceneCamera && !options->anglesGiven; }

    void resetView() {
        camera = OrbitCamera{};
        camera.setProjection(options->projection);
        camera.setAngles(options->azimuthDeg, options->elevationDeg);
        if (usesSceneCamera()) camera.setFovYDeg(sceneCamera->fovYDeg);
        camera.frame(set->centre, set->radius);
        if (usesSceneCamera() && !camera.lookAt(sceneCamera->position, sceneCamera->target, sceneCamera->up)) {
            std::fprintf(stderr, "isolab-view: warning: %s: the camera's eye is on its target or its up is along the view: "
                                 "framing the scene instead\n", sceneCamera->node.c_str());
            sceneCamera.reset();
            resetView();
            return;
        }
        camera.setDepthBounds(set->extentCentre, set->extentRadius);
    }
};

Viewer* viewerOf(GLFWwindow* w) { return static_cast<Viewer*>(glfwGetWindowUserPointer(w)); }

void onKey(GLFWwindow* window, int key, int, int action, int) {
    if (action != GLFW_PRESS) return;
    Viewer& v = *viewerOf(window);
    RenderSettings& r = v.options->render;
    switch (key) {
        case GLFW_KEY_1: r.shading = Shading::Flat; break;
        case GLFW_KEY_2: r.shading = Shading::Gouraud; break;
        case GLFW_KEY_3: r.shading = Shading::Phong; break;
        case GLFW_KEY_S: r.mode = DrawMode::Solid; break;
        case GLFW_KEY_W: r.mode = DrawMode::Wireframe; break;
        case GLFW_KEY_H: r.mode = DrawMode::HiddenLine; break;
        case GLFW_KEY_B: r.distinctBackFaces = !r.distinctBackFaces; break;
        case GLFW_KEY_O: v.showOverlay = !v.showOverlay; break;
        case GLFW_KEY_P:
            v.camera.setProjection(v.camera.projection() == Projection::Perspective ? Projection::Orthographic
                                                                                    : Projection::Perspective);
            break;
        case GLFW_KEY_R: v.resetView(); break;
        case GLFW_KEY_Q:
        case GLFW_KEY_ESCAPE: glfwSetWindowShouldClose(window, GLFW_TRUE); break;
        default: break;
    }
}

void onMouseButton(GLFWwindow* window, int button, int action, int mods) {
    Viewer& v = *viewerOf(window);
    if (action == GLFW_PRESS) {
        v.dragButton = button;
        v.shiftDrag = (mods & GLFW_MOD_SHIFT) != 0;
        glfwGetCursorPos(window, &v.lastX, &v.lastY);
    } else if (button == v.dragButton) {
        v.dragButton = -1;
    }
}

void onCursor(GLFWwindow* window, double x, double y) {
    Viewer& v = *viewerOf(window);
    if (v.dragButton < 0) return;
    int w = 1, h = 1;
    glfwGetWindowSize(window, &w, &h);
    const float dx = static_cast<float>(x - v.lastX), dy = static_cast<float>(y - v.lastY);
    v.lastX = x;
    v.lastY = y;
    if (v.dragButton == GLFW_MOUSE_BUTTON_LEFT && !v.shiftDrag) {
        v.camera.orbit(-dx * 0.4f, dy * 0.4f);
    } else {
        const float scale = 2.0f / static_cast<float>(std::max(h, 1));
        v.camera.pan(dx * scale, -dy * scale);
    }
}

void onScroll(GLFWwindow* window, double, double yOffset) {
    viewerOf(window)->camera.zoom(static_cast<float>(std::pow(0.9, yOffset)));
}

int noDisplay(const std::string& what) {
    std::fprintf(stderr,
                 "isolab-view: %s: %s\n"
                 "  isolab-view needs an X display with OpenGL 3.3 core. Headless, run it under Xvfb:\n"
                 "    xvfb-run -a -s \"-screen 0 1280x1024x24\" isolab-view ...\n"
                 "  and where the GPU driver lacks OpenGL 3.3, use Mesa's software renderer: LIBGL_ALWAYS_SOFTWARE=1\n",
                 what.c_str(), g_glfwError.empty() ? "no details" : g_glfwError.c_str());
    return ExitNoDisplay;
}

bool isMeshFile(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return ext == ".ply" || ext == ".stl" || ext == ".obj" || ext == ".off";
}

/// The meshes and scenes of the command line as one set; scenes also give a camera and lights.
struct Input {
    MeshSet set;
    std::optional<SceneCamera> camera;
    std::vector<SceneLight> lights;
    std::size_t objects = 0;
    bool anyScene = false;
};

int loadInputs(const Options& o, Input& in) {
    const LoadOptions loadOptions{.optimiseVertexCache = o.reorder};
    const bool allMeshes = std::all_of(o.inputs.begin(), o.inputs.end(), isMeshFile);
    if (allMeshes) {
        auto loaded = loadMeshSet(o.inputs, loadOptions);
        if (!loaded) {
            std::fprintf(stderr, "isolab-view: %s\n", loaded.errorText().c_str());
            return ExitBadInput;
        }
        in.set = std::move(*loaded);
        in.objects = in.set.meshes.size();
        return -1;
    }
    plugin::PluginHost& host = plugin::sharedPluginHost();
    host.loadDefaultPlugins();
    for (const auto& path : o.inputs) {
        if (!isMeshFile(path) && (isSceneFile(path, host) || plugin::lowerExtension(path) == ".pov")) {
            auto scene = loadSceneFile(path, host, {.voxelSize = o.voxelSize, .time = o.time});
            if (!scene) {
                std::fprintf(stderr, "isolab-view: %s\n", scene.errorText().c_str());
                return ExitBadInput;
            }
            for (const auto& w : scene->warnings) std::fprintf(stderr, "isolab-view: warning: %s\n", w.c_str());
            in.anyScene = true;
            in.objects += scene->objects;
            if (!in.camera) in.camera = scene->camera;
            in.lights.insert(in.lights.end(), scene->lights.begin(), scene->lights.end());
            for (auto& m : scene->meshes) in.set.meshes.push_back(std::move(m));
        } else {
            auto mesh = readNamedMesh(path);
            if (!mesh) {
                std::fprintf(stderr, "isolab-view: %s\n", mesh.errorText().c_str());
                return ExitBadInput;
            }
            in.set.meshes.push_back(std::move(*mesh));
            ++in.objects;
        }
    }
    std::size_t triangles = 0;
    for (const auto& m : in.set.meshes) triangles += m.mesh.triangleCount();
    if (triangles == 0) {
        const std::string where = o.inputs.size() == 1 ? o.inputs.front().string() : std::string("the inputs");
        std::fprintf(stderr, "isolab-view: %s: nothing to draw (no triangles)\n", where.c_str());
        return ExitBadInput;
    }
    finishMeshSet(in.set, loadOptions);
    return -1;
}

std::string jsonVec(const std::array<float, 3>& v) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "[%g, %g, %g]", v[0], v[1], v[2]);
    return buf;
}

int run(Options& o) {
    Input input;
    if (const int stop = loadInputs(o, input); stop >= 0) return stop;
    const MeshSet& set = input.set;

    glfwSetErrorCallback(onGlfwError);
    if (!glfwInit()) return noDisplay("cannot open a display");
    struct GlfwGuard {
        ~GlfwGuard() { glfwTerminate(); }
    } glfwGuard;
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    glfwWindowHint(GLFW_DEPTH_BITS, 24);
    if (o.snapshot) glfwWindowHint(GLFW_VISIBLE, GLFW_FALSE);
    // A snapshot renders into a framebuffer object of its own size; the hidden window only holds the context.
    GLFWwindow* window = o.snapshot ? glfwCreateWindow(64, 64, "isolab-view", nullptr, nullptr)
                                    : glfwCreateWindow(o.width, o.height, "isolab-view", nullptr, nullptr);
    if (!window) return noDisplay("cannot create an OpenGL 3.3 core context");
    glfwMakeContextCurrent(window);
    if (const std::string missing = gl::loadFunctions(); !missing.empty()) {
        g_glfwError = missing + " is missing";
        return noDisplay("the OpenGL driver lacks OpenGL 3.3 core");
    }

    Renderer renderer;
    if (auto ok = renderer.initialise(); !ok) {
        std::fprintf(stderr, "isolab-view: %s\n", ok.errorText().c_str());
        return ExitNoDisplay;
    }
    renderer.upload(set);
    renderer.setLights(input.lights);
    Overlay overlay;
    std::string overlayError;
    const bool haveOverlay = overlay.initialise(overlayError);
    if (!haveOverlay) std::fprintf(stderr, "isolab-view: warning: no overlay: %s\n", overlayError.c_str());

    Viewer viewer;
    viewer.set = &set;
    viewer.options = &o;
    viewer.sceneCamera = input.camera;
    viewer.resetView();

    if (o.snapshot) {
        OffscreenTarget target;
        if (auto ok = target.create(o.width, o.height); !ok) {
            std::fprintf(stderr, "isolab-view: %s\n", ok.errorText().c_str());
            return ExitNoDisplay;
        }
        target.bind();
        // The fps estimate: whole frames (draw and finish) for about a quarter of a second.
        renderer.draw(viewer.camera, o.width, o.height, o.render);
        gl::Finish();
        const auto start = std::chrono::steady_clock::now();
        int frames = 0;
        double seconds = 0;
        while (frames < 100 && seconds < 0.25) {
            renderer.draw(viewer.camera, o.width, o.height, o.render);
            gl::Finish();
            ++frames;
            seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        }
        const double fps = seconds > 0 ? frames / seconds : 0;
        if (o.overlayInSnapshot && haveOverlay)
            overlay.draw(overlayLines(set.stats, fps, o.render, o.projection), o.width, o.height);
        gl::Finish();
        const geom::PngImage image = target.read();
        if (auto written = geom::writePng(image, *o.snapshot); !written) {
            std::fprintf(stderr, "isolab-view: %s\n", written.errorText().c_str());
            return ExitWriteFailed;
        }
        const float halfHeight = o.projection == Projection::Orthographic
                                     ? viewer.camera.orthoHalfHeight()
                                     : 0.0f;
        std::printf("{\"triangles\": %zu, \"indices\": %zu, \"vertices\": %zu, \"vertices_sent\": %.0f, "
                    "\"vertices_per_triangle\": %.4f, \"fps_estimate\": %.1f, \"width\": %d, \"height\": %d, "
                    "\"shading\": \"%s\", \"mode\": \"%s\", \"centre\": [%g, %g, %g], \"radius\": %g, "
                    "\"distance\": %g, \"fov_y_deg\": %g, \"ortho_half_height\": %g, \"renderer\": \"%s\", "
                    "\"objects\": %zu, \"lights\": %zu, \"scene_camera\": %s, \"eye\": %s, \"target\": %s, \"up\": %s}\n",
                    set.stats.triangles, set.stats.indices, set.stats.vertices, set.stats.verticesSent,
                    set.stats.verticesPerTriangle(), fps, o.width, o.height, shadingName(o.render.shading),
                    drawModeName(o.render.mode), set.centre[0], set.centre[1], set.centre[2], set.radius,
                    viewer.camera.distance(), viewer.camera.fovYDeg(), halfHeight,
                    reinterpret_cast<const char*>(gl::GetString(GL_RENDERER)), input.objects,
                    std::min<std::size_t>(input.lights.size(), kMaxLights), viewer.usesSceneCamera() ? "true" : "false",
                    jsonVec(viewer.camera.eye()).c_str(), jsonVec(viewer.camera.target()).c_str(),
                    jsonVec(viewer.camera.viewUp()).c_str());
        return ExitOk;
    }

    glfwSetWindowUserPointer(window, &viewer);
    glfwSetKeyCallback(window, onKey);
    glfwSetMouseButtonCallback(window, onMouseButton);
    glfwSetCursorPosCallback(window, onCursor);
    glfwSetScrollCallback(window, onScroll);
    glfwSwapInterval(1);
    double fps = 0, windowStart = glfwGetTime();
    int windowFrames = 0;
    while (!glfwWindowShouldClose(window)) {
        int w = 0, h = 0;
        glfwGetFramebufferSize(window, &w, &h);
        gl::BindFramebuffer(GL_FRAMEBUFFER, 0);
        renderer.draw(viewer.camera, w, h, o.render);
        if (viewer.showOverlay && haveOverlay)
            overlay.draw(overlayLines(set.stats, fps, o.render, viewer.camera.projection()), w, h);
        glfwSwapBuffers(window);
        glfwPollEvents();
        ++windowFrames;
        const double now = glfwGetTime();
        if (now - windowStart >= 0.5) {
            fps = windowFrames / (now - windowStart);
            windowFrames = 0;
            windowStart = now;
        }
    }
    return ExitOk;
}

}  // namespace
}  // namespace isolab::view

int main(int argc, char** argv) {
    isolab::view::Options options;
    if (const int stop = isolab::view::parseArguments(argc, argv, options); stop >= 0) return stop;
    return isolab::view::run(options);
}
