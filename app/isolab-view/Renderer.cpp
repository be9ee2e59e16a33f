#include "Renderer.h"

#include <algorithm>

#include "GlFunctions.h"
#include "isolab/geom/Srgb.h"

namespace isolab::view {
namespace {

// One source, three programs: SHADING selects where the lighting is evaluated.
//   flat (0): per face, from the plane of the triangle (screen-space derivatives of the view-space
//             position), so each face is one colour;
//   Gouraud (1): per vertex, colours interpolated across the face;
//   Phong (2): normals interpolated, lighting per fragment.
// Back faces (gl_FrontFacing false; counter-clockwise is front) are lit with the flipped normal in
// their own colour (uBackFromFront: in the front's). Lighting is the ambient + diffuse + Phong
// specular model of the course with the scene's lights (point or directional, up to kMaxLights,
// given in view space) or, without any, a light above-left of the eye.
// Gamma-correct: lighting is computed in linear light and the result written sRGB-encoded by the
// fragment shader itself (so the offscreen RGBA8 target and any default framebuffer, sRGB-capable
// or not, hold the same bytes; GL_FRAMEBUFFER_SRGB stays off). Material and default colours are
// linear; vAlbedo carries the albedo sRGB-encoded and is decoded before lighting.
// A mesh with vertex colours (uVertexColours) takes its albedo from them, interpolated across each
// triangle in their 8-bit sRGB encoding, what the file holds and the app's 3-D view shows. An unlit
// mesh (uUnlit: baked radiosity) shows those bytes as they are on front faces (and on back faces
// when they take the front's colour).
constexpr const char* kVertexShader = R"(
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec3 aColour;
uniform mat4 uViewFromWorld;
uniform mat4 uClipFromView;
uniform vec3 uFrontColour;
uniform vec3 uBackColour;
uniform int uOrthographic;
uniform int uVertexColours;
uniform int uUnlit;
uniform int uBackFromFront;
out vec3 vViewPosition;
out vec3 vViewNormal;
out vec3 vAlbedo;
out vec3 vFrontLit;
out vec3 vBackLit;
vec3 srgbFromLinear(vec3 c);
vec3 frontLit(vec3 n, vec3 p, vec3 albedo);
vec3 backLit(vec3 n, vec3 p, vec3 albedo);
void main() {
    vec4 p = uViewFromWorld * vec4(aPosition, 1.0);
    vViewPosition = p.xyz;
    vViewNormal = mat3(uViewFromWorld) * aNormal;  // the view matrix is rigid
    vAlbedo = uVertexColours != 0 ? aColour : srgbFromLinear(uFrontColour);
#if SHADING == 1
    vec3 n = normalize(vViewNormal);
    vFrontLit = frontLit(n, p.xyz, vAlbedo);
    vBackLit = backLit(-n, p.xyz, vAlbedo);
#else
    vFrontLit = vec3(0.0);
    vBackLit = vec3(0.0);
#endif
    gl_Position = uClipFromView * p;
}
)";

constexpr const char* kShadeFunction = R"(
uniform int uLightCount;
uniform vec4 uLights[MAX_LIGHTS];
// The sRGB transfer function (IEC 61966-2-1), as geom::srgbFromLinear and geom::linearFromSrgb.
vec3 srgbFromLinear(vec3 c) {
    c = clamp(c, 0.0, 1.0);
    return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
}
vec3 linearFromSrgb(vec3 e) {
    e = clamp(e, 0.0, 1.0);
    return mix(e / 12.92, pow((e + 0.055) / 1.055, vec3(2.4)), step(vec3(0.04045), e));
}
uniform vec3 uLightColours[MAX_LIGHTS];
vec3 shade(vec3 n, vec3 p, vec3 albedo) {
    vec3 v = uOrthographic != 0 ? vec3(0.0, 0.0, 1.0) : normalize(-p);
    if (uLightCount == 0) {
        vec3 l = normalize(vec3(-0.4, 0.5, 1.0));
        float diffuse = max(dot(n, l), 0.0);
        vec3 r = reflect(-l, n);
        float specular = diffuse > 0.0 ? pow(max(dot(r, v), 0.0), 40.0) : 0.0;
        return albedo * (0.15 + 0.75 * diffuse) + vec3(0.45 * specular);
    }
    vec3 c = albedo * 0.15;
    for (int i = 0; i < MAX_LIGHTS; ++i) {
        if (i >= uLightCount) break;
        vec3 l = uLights[i].w > 0.5 ? normalize(uLights[i].xyz - p) : normalize(uLights[i].xyz);
        float diffuse = max(dot(n, l), 0.0);
        vec3 r = reflect(-l, n);
        float specular = diffuse > 0.0 ? pow(max(dot(r, v), 0.0), 40.0) : 0.0;
        c += uLightColours[i] * (albedo * 0.75 * diffuse + vec3(0.45 * specular));
    }
    return c;
}
// The linear colour of a lit front face with normal n and sRGB-encoded albedo, and of a back face lit
// with normal n; whether a face shows its encoded albedo unlit instead.
vec3 frontLit(vec3 n, vec3 p, vec3 albedo) { return shade(n, p, linearFromSrgb(albedo)); }
vec3 backLit(vec3 n, vec3 p, vec3 albedo) { return uBackFromFront != 0 ? frontLit(n, p, albedo) : shade(n, p, uBackColour); }
bool drawnUnlit(bool front) { return uUnlit != 0 && (front || uBackFromFront != 0); }
)";

constexpr const char* kFragmentShader = R"(
in vec3 vViewPosition;
in vec3 vViewNormal;
in vec3 vAlbedo;
in vec3 vFrontLit;
in vec3 vBackLit;
uniform vec3 uFrontColour;
uniform vec3 uBackColour;
uniform int uOrthographic;
uniform int uUnlit;
uniform int uBackFromFront;
uniform float uOpacity;
out vec4 fragColour;
vec3 srgbFromLinear(vec3 c);
vec3 frontLit(vec3 n, vec3 p, vec3 albedo);
vec3 backLit(vec3 n, vec3 p, vec3 albedo);
bool drawnUnlit(bool front);
void main() {
    if (drawnUnlit(gl_FrontFacing)) {
        fragColour = vec4(vAlbedo, uOpacity);
        return;
    }
#if SHADING == 0
    // Tangents of the face's plane; their cross product points towards the eye on either side.
    vec3 n = normalize(cross(dFdx(vViewPosition), dFdy(vViewPosition)));
    vec3 c = gl_FrontFacing ? frontLit(n, vViewPosition, vAlbedo) : backLit(n, vViewPosition, vAlbedo);
#elif SHADING == 1
    vec3 c = gl_FrontFacing ? vFrontLit : vBackLit;
#else
    vec3 n = normalize(vViewNormal);
    vec3 c = gl_FrontFacing ? frontLit(n, vViewPosition, vAlbedo) : backLit(-n, vViewPosition, vAlbedo);
#endif
    fragColour = vec4(srgbFromLinear(c), uOpacity);
}
)";

constexpr const char* kLineVertexShader = R"(#version 330 core
layout(location = 0) in vec3 aPosition;
uniform mat4 uViewFromWorld;
uniform mat4 uClipFromView;
void main() { gl_Position = uClipFromView * uViewFromWorld * vec4(aPosition, 1.0); }
)";

// uColour is sRGB-encoded already (encodedColour), so that the hidden-line fill equals the clear.
constexpr const char* kLineFragmentShader = R"(#version 330 core
uniform vec3 uColour;
out vec4 fragColour;
void main() { fragColour = vec4(uColour, 1.0); }
)";

/// @p object (a shader or a program) if its @p status is set; else a failure with @p failed and its
/// info log, the object deleted.
template <class GetStatus, class GetLog, class Delete>
Result<unsigned> built(unsigned object, GLenum status, GetStatus getStatus, GetLog getLog, Delete destroy, const char* failed) {
    GLint ok = 0;
    getStatus(object, status, &ok);
    if (!ok) {
        char log[2048] = {};
        getLog(object, sizeof log, nullptr, log);
        destroy(object);
        return Result<unsigned>::failure(std::string(failed) + log);
    }
    return object;
}

Result<unsigned> compile(GLenum type, const std::string& source) {
    const unsigned shader = gl::CreateShader(type);
    const char* text = source.c_str();
    gl::ShaderSource(shader, 1, &text, nullptr);
    gl::CompileShader(shader);
    return built(shader, GL_COMPILE_STATUS, gl::GetShaderiv, gl::GetShaderInfoLog, gl::DeleteShader, "shader compilation failed: ");
}

Result<unsigned> link(const std::string& vertexSource, const std::string& fragmentSource) {
    auto vs = compile(GL_VERTEX_SHADER, vertexSource);
    if (!vs) return Result<unsigned>::failureFrom(vs);
    auto fs = compile(GL_FRAGMENT_SHADER, fragmentSource);
    if (!fs) {
        gl::DeleteShader(*vs);
        return Result<unsigned>::failureFrom(fs);
    }
    const unsigned program = gl::CreateProgram();
    gl::AttachShader(program, *vs);
    gl::AttachShader(program, *fs);
    gl::LinkProgram(program);
    gl::DeleteShader(*vs);
    gl::DeleteShader(*fs);
    return built(program, GL_LINK_STATUS, gl::GetProgramiv, gl::GetProgramInfoLog, gl::DeleteProgram, "shader link failed: ");
}

void setMatrices(unsigned program, const OrbitCamera& camera, float aspect) {
    gl::UniformMatrix4fv(gl::GetUniformLocation(program, "uViewFromWorld"), 1, GL_FALSE, camera.viewFromWorld().m.data());
    gl::UniformMatrix4fv(gl::GetUniformLocation(program, "uClipFromView"), 1, GL_FALSE,
                         camera.clipFromView(aspect).m.data());
}

/// A linear colour sRGB-encoded, as the framebuffer holds it.
std::array<float, 3> encodedColour(const std::array<float, 3>& linear) {
    std::array<float, 3> e{};
    for (std::size_t i = 0; i < 3; ++i) e[i] = static_cast<float>(geom::srgbFromLinear(linear[i]));
    return e;
}

}  // namespace

const char* shadingName(Shading s) {
    switch (s) {
        case Shading::Flat: return "flat";
        case Shading::Gouraud: return "gouraud";
        case Shading::Phong: return "phong";
    }
    return "?";
}

const char* drawModeName(DrawMode m) {
    switch (m) {
        case DrawMode::Solid: return "solid";
        case DrawMode::Wireframe: return "wireframe";
        case DrawMode::HiddenLine: return "hidden-line";
    }
    return "?";
}

Renderer::~Renderer() {
    for (auto& m : m_meshes) {
        gl::DeleteVertexArrays(1, &m.vao);
        gl::DeleteBuffers(1, &m.vbo);
        gl::DeleteBuffers(1, &m.ebo);
        if (m.cbo) gl::DeleteBuffers(1, &m.cbo);
    }
    for (unsigned p : m_programs)
        if (p) gl::DeleteProgram(p);
    if (m_lineProgram) gl::DeleteProgram(m_lineProgram);
}

Status Renderer::initialise() {
    for (int s = 0; s < 3; ++s) {
        const std::string header = "#version 330 core\n#define SHADING " + std::to_string(s) +
                                   "\n#define MAX_LIGHTS " + std::to_string(kMaxLights) + "\n";
        auto program = link(header + kVertexShader + kShadeFunction, header + kFragmentShader + kShadeFunction);
        if (!program) return Status::failureFrom(program);
        m_programs[s] = *program;
    }
    auto lines = link(kLineVertexShader, kLineFragmentShader);
    if (!lines) return Status::failureFrom(lines);
    m_lineProgram = *lines;
    return Ok{};
}

void Renderer::upload(const MeshSet& set) {
    for (const auto& named : set.meshes) {
        const geom::TriangleMesh& mesh = named.mesh;
        GpuMesh g;
        g.hasColour = named.colour.has_value();
        if (named.colour) g.colour = *named.colour;
        std::vector<float> interleaved;
        interleaved.reserve(mesh.vertexCount() * 6);
        for (std::size_t i = 0; i < mesh.vertexCount(); ++i) {
            interleaved.insert(interleaved.end(), mesh.positions[i].begin(), mesh.positions[i].end());
            interleaved.insert(interleaved.end(), mesh.normals[i].begin(), mesh.normals[i].end());
        }
        gl::GenVertexArrays(1, &g.vao);
        gl::BindVertexArray(g.vao);
        gl::GenBuffers(1, &g.vbo);
        gl::BindBuffer(GL_ARRAY_BUFFER, g.vbo);
        gl::BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(interleaved.size() * sizeof(float)), interleaved.data(),
                       GL_STATIC_DRAW);
        gl::GenBuffers(1, &g.ebo);
        gl::BindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ebo);
        gl::BufferData(GL_ELEMENT_ARRAY_BUFFER,
                       static_cast<GLsizeiptr>(mesh.triangles.size() * sizeof(mesh.triangles[0])), mesh.triangles.data(),
                       GL_STATIC_DRAW);
        gl::EnableVertexAttribArray(0);
        gl::VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
        gl::EnableVertexAttribArray(1);
        gl::VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                                reinterpret_cast<const void*>(3 * sizeof(float)));
        if (mesh.hasColours()) {
            // 8-bit sRGB, four bytes a vertex (aligned), normalised to [0, 1] by the GPU: an unlit
            // vertex is drawn in exactly its bytes.
            std::vector<std::uint8_t> bytes(mesh.vertexCount() * 4, 255);
            for (std::size_t i = 0; i < mesh.vertexCount(); ++i) {
                const auto rgb = geom::srgbBytesFromLinear(mesh.colours[i]);
                std::copy(rgb.begin(), rgb.end(), bytes.begin() + static_cast<std::ptrdiff_t>(4 * i));
            }
            gl::GenBuffers(1, &g.cbo);
            gl::BindBuffer(GL_ARRAY_BUFFER, g.cbo);
            gl::BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(bytes.size()), bytes.data(), GL_STATIC_DRAW);
            gl::EnableVertexAttribArray(2);
            gl::VertexAttribPointer(2, 3, GL_UNSIGNED_BYTE, GL_TRUE, 4, nullptr);
            g.vertexColours = true;
            g.unlit = named.unlit;
        }
        gl::BindVertexArray(0);
        g.indexCount = static_cast<int>(mesh.triangles.size() * 3);
        g.opacity = std::clamp(named.opacity, 0.0f, 1.0f);
        if (!mesh.positions.empty()) {
            std::array<float, 3> lo = mesh.positions.front(), hi = lo;
            for (const auto& p : mesh.positions)
                for (std::size_t a = 0; a < 3; ++a) {
                    lo[a] = std::min(lo[a], p[a]);
                    hi[a] = std::max(hi[a], p[a]);
                }
            for (std::size_t a = 0; a < 3; ++a) g.centre[a] = 0.5f * (lo[a] + hi[a]);
        }
        m_meshes.push_back(g);
    }
}

void Renderer::drawMesh(const GpuMesh& m, const SurfaceUniforms* surface) const {
    if (surface) {
        gl::Uniform3fv(surface->frontColour, 1, m.hasColour ? m.colour.data() : kFrontColour.data());
        gl::Uniform1i(surface->vertexColours, m.vertexColours ? 1 : 0);
        gl::Uniform1i(surface->unlit, m.unlit ? 1 : 0);
        gl::Uniform1f(surface->opacity, m.opacity);
    }
    gl::BindVertexArray(m.vao);
    gl::DrawElements(GL_TRIANGLES, m.indexCount, GL_UNSIGNED_INT, nullptr);
}

void Renderer::drawTriangles(const SurfaceUniforms* surface, const float* viewFromWorld) const {
    std::vector<std::pair<float, const GpuMesh*>> translucent;
    for (const auto& m : m_meshes) {
        if (viewFromWorld && m.opacity < 1.0f) {
            // Depth along the view direction (column-major: z = row 2); farther is more negative.
            const float* v = viewFromWorld;
            translucent.emplace_back(v[2] * m.centre[0] + v[6] * m.centre[1] + v[10] * m.centre[2] + v[14], &m);
            continue;
        }
        drawMesh(m, surface);
    }
    if (!translucent.empty()) {
        std::stable_sort(translucent.begin(), translucent.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
        gl::Enable(GL_BLEND);
        gl::BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
        gl::DepthMask(GL_FALSE);
        for (const auto& [depth, m] : translucent) drawMesh(*m, surface);
        gl::DepthMask(GL_TRUE);
        gl::Disable(GL_BLEND);
    }
    gl::BindVertexArray(0);
}

void Renderer::draw(const OrbitCamera& camera, int width, int height, const RenderSettings& settings) const {
    const float aspect = height > 0 ? static_cast<float>(width) / static_cast<float>(height) : 1.0f;
    gl::Viewport(0, 0, width, height);
    const std::array<float, 3> background = encodedColour(kBackgroundColour);
    gl::ClearColor(background[0], background[1], background[2], 1.0f);
    gl::Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    gl::Disable(GL_CULL_FACE);
    gl::Enable(GL_DEPTH_TEST);
    gl::DepthFunc(GL_LESS);
    gl::DepthMask(GL_TRUE);

    if (settings.mode == DrawMode::Solid) {
        const unsigned program = m_programs[static_cast<int>(settings.shading)];
        gl::UseProgram(program);
        setMatrices(program, camera, aspect);
        const SurfaceUniforms surface{gl::GetUniformLocation(program, "uFrontColour"), gl::GetUniformLocation(program, "uVertexColours"),
                                      gl::GetUniformLocation(program, "uUnlit"), gl::GetUniformLocation(program, "uOpacity")};
        gl::Uniform3fv(gl::GetUniformLocation(program, "uBackColour"), 1, kBackColour.data());
        // Without a distinct back colour the back faces take each mesh's front colour too.
        gl::Uniform1i(gl::GetUniformLocation(program, "uBackFromFront"), settings.distinctBackFaces ? 0 : 1);
        gl::Uniform1i(gl::GetUniformLocation(program, "uOrthographic"),
                      camera.projection() == Projection::Orthographic ? 1 : 0);
        // The lights in view space (the view matrix is rigid: directions turn, positions move too).
        const Mat4 v = camera.viewFromWorld();
        const int count = std::min<int>(kMaxLights, static_cast<int>(m_lights.size()));
        std::vector<float> positions(4 * kMaxLights, 0.0f), colours(3 * kMaxLights, 0.0f);
        for (int i = 0; i < count; ++i) {
            const auto& l = m_lights[static_cast<std::size_t>(i)];
            for (int row = 0; row < 4; ++row) {
                float sum = 0;
                for (int k = 0; k < 4; ++k) sum += v.m[k * 4 + row] * l.position[static_cast<std::size_t>(k)];
                positions[static_cast<std::size_t>(4 * i + row)] = sum;
            }
            for (int k = 0; k < 3; ++k) colours[static_cast<std::size_t>(3 * i + k)] = l.colour[static_cast<std::size_t>(k)];
        }
        gl::Uniform1i(gl::GetUniformLocation(program, "uLightCount"), count);
        gl::Uniform4fv(gl::GetUniformLocation(program, "uLights"), kMaxLights, positions.data());
        gl::Uniform3fv(gl::GetUniformLocation(program, "uLightColours"), kMaxLights, colours.data());
        gl::PolygonMode(GL_FRONT_AND_BACK, GL_FILL);
        drawTriangles(&surface, v.m.data());
        gl::UseProgram(0);
        return;
    }

    gl::UseProgram(m_lineProgram);
    setMatrices(m_lineProgram, camera, aspect);
    const GLint colour = gl::GetUniformLocation(m_lineProgram, "uColour");
    if (settings.mode == DrawMode::HiddenLine) {
        // Hidden-line removal by the z-buffer (course notes 1.1.5): fill the faces in the background
        // colour, pushed slightly back, then draw the edges with the depth test.
        gl::Uniform3fv(colour, 1, background.data());
        gl::PolygonMode(GL_FRONT_AND_BACK, GL_FILL);
        gl::Enable(GL_POLYGON_OFFSET_FILL);
        gl::PolygonOffset(1.0f, 1.0f);
        drawTriangles();
        gl::Disable(GL_POLYGON_OFFSET_FILL);
        gl::DepthFunc(GL_LEQUAL);
    } else {
        gl::Disable(GL_DEPTH_TEST);  // see-through: every edge
    }
    const std::array<float, 3> line = encodedColour(kLineColour);
    gl::Uniform3fv(colour, 1, line.data());
    gl::PolygonMode(GL_FRONT_AND_BACK, GL_LINE);
    drawTriangles();
    gl::PolygonMode(GL_FRONT_AND_BACK, GL_FILL);
    gl::UseProgram(0);
}

OffscreenTarget::~OffscreenTarget() {
    if (m_fbo) gl::DeleteFramebuffers(1, &m_fbo);
    if (m_colour) gl::DeleteRenderbuffers(1, &m_colour);
    if (m_depth) gl::DeleteRenderbuffers(1, &m_depth);
}

Status OffscreenTarget::create(int width, int height) {
    m_width = width;
    m_height = height;
    gl::GenFramebuffers(1, &m_fbo);
    gl::BindFramebuffer(GL_FRAMEBUFFER, m_fbo);
    gl::GenRenderbuffers(1, &m_colour);
    gl::BindRenderbuffer(GL_RENDERBUFFER, m_colour);
    gl::RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    gl::FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, m_colour);
    gl::GenRenderbuffers(1, &m_depth);
    gl::BindRenderbuffer(GL_RENDERBUFFER, m_depth);
    gl::RenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
    gl::FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, m_depth);
    if (gl::CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        return Status::failure("the " + std::to_string(width) + "x" + std::to_string(height) +
                               " offscreen framebuffer is incomplete (size over the driver's limit?)");
    return Ok{};
}

void OffscreenTarget::bind() const { gl::BindFramebuffer(GL_FRAMEBUFFER, m_fbo); }

geom::PngImage OffscreenTarget::read() const {
    geom::PngImage image;
    image.width = m_width;
    image.height = m_height;
    image.channels = 3;
    std::vector<std::uint8_t> bottomUp(static_cast<std::size_t>(m_width) * m_height * 3);
    gl::BindFramebuffer(GL_READ_FRAMEBUFFER, m_fbo);
    gl::ReadBuffer(GL_COLOR_ATTACHMENT0);
    gl::PixelStorei(GL_PACK_ALIGNMENT, 1);
    gl::ReadPixels(0, 0, m_width, m_height, GL_RGB, GL_UNSIGNED_BYTE, bottomUp.data());
    image.pixels.resize(bottomUp.size());
    const std::size_t stride = static_cast<std::size_t>(m_width) * 3;
    for (int y = 0; y < m_height; ++y)
        std::copy_n(bottomUp.data() + stride * (m_height - 1 - y), stride, image.pixels.data() + stride * y);
    return image;
}

}  // namespace isolab::view
