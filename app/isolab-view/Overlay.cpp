#include "Overlay.h"

#include <algorithm>
#include <array>
#include <cctype>

#include "GlFunctions.h"

namespace isolab::view {
namespace {

constexpr int kGlyphW = 5, kGlyphH = 7;

// 5 × 7 glyphs, one string per row, '#' set.
const std::array<const char*, kGlyphH>* glyph(char c) {
    using G = std::array<const char*, kGlyphH>;
    static const G digits[10] = {
        {".###.", "#...#", "#..##", "#.#.#", "##..#", "#...#", ".###."},
        {"..#..", ".##..", "..#..", "..#..", "..#..", "..#..", ".###."},
        {".###.", "#...#", "....#", "...#.", "..#..", ".#...", "#####"},
        {"#####", "...#.", "..#..", "...#.", "....#", "#...#", ".###."},
        {"...#.", "..##.", ".#.#.", "#..#.", "#####", "...#.", "...#."},
        {"#####", "#....", "####.", "....#", "....#", "#...#", ".###."},
        {"..##.", ".#...", "#....", "####.", "#...#", "#...#", ".###."},
        {"#####", "....#", "...#.", "..#..", ".#...", ".#...", ".#..."},
        {".###.", "#...#", "#...#", ".###.", "#...#", "#...#", ".###."},
        {".###.", "#...#", "#...#", ".####", "....#", "...#.", ".##.."},
    };
    static const G letters[26] = {
        {".###.", "#...#", "#...#", "#####", "#...#", "#...#", "#...#"},  // A
        {"####.", "#...#", "#...#", "####.", "#...#", "#...#", "####."},
        {".###.", "#...#", "#....", "#....", "#....", "#...#", ".###."},
        {"###..", "#..#.", "#...#", "#...#", "#...#", "#..#.", "###.."},
        {"#####", "#....", "#....", "####.", "#....", "#....", "#####"},
        {"#####", "#....", "#....", "####.", "#....", "#....", "#...."},
        {".###.", "#...#", "#....", "#.###", "#...#", "#...#", ".####"},
        {"#...#", "#...#", "#...#", "#####", "#...#", "#...#", "#...#"},
        {".###.", "..#..", "..#..", "..#..", "..#..", "..#..", ".###."},
        {"..###", "...#.", "...#.", "...#.", "...#.", "#..#.", ".##.."},
        {"#...#", "#..#.", "#.#..", "##...", "#.#..", "#..#.", "#...#"},
        {"#....", "#....", "#....", "#....", "#....", "#....", "#####"},
        {"#...#", "##.##", "#.#.#", "#.#.#", "#...#", "#...#", "#...#"},
        {"#...#", "#...#", "##..#", "#.#.#", "#..##", "#...#", "#...#"},
        {".###.", "#...#", "#...#", "#...#", "#...#", "#...#", ".###."},
        {"####.", "#...#", "#...#", "####.", "#....", "#....", "#...."},
        {".###.", "#...#", "#...#", "#...#", "#.#.#", "#..#.", ".##.#"},
        {"####.", "#...#", "#...#", "####.", "#.#..", "#..#.", "#...#"},
        {".####", "#....", "#....", ".###.", "....#", "....#", "####."},
        {"#####", "..#..", "..#..", "..#..", "..#..", "..#..", "..#.."},
        {"#...#", "#...#", "#...#", "#...#", "#...#", "#...#", ".###."},
        {"#...#", "#...#", "#...#", "#...#", "#...#", ".#.#.", "..#.."},
        {"#...#", "#...#", "#...#", "#.#.#", "#.#.#", "#.#.#", ".#.#."},
        {"#...#", "#...#", ".#.#.", "..#..", ".#.#.", "#...#", "#...#"},
        {"#...#", "#...#", ".#.#.", "..#..", "..#..", "..#..", "..#.."},
        {"#####", "....#", "...#.", "..#..", ".#...", "#....", "#####"},  // Z
    };
    static const G dot{".....", ".....", ".....", ".....", ".....", ".##..", ".##.."};
    static const G colon{".....", ".##..", ".##..", ".....", ".##..", ".##..", "....."};
    static const G slash{".....", "....#", "...#.", "..#..", ".#...", "#....", "....."};
    static const G open{"...#.", "..#..", ".#...", ".#...", ".#...", "..#..", "...#."};
    static const G close{".#...", "..#..", "...#.", "...#.", "...#.", "..#..", ".#..."};
    static const G minus{".....", ".....", ".....", "#####", ".....", ".....", "....."};
    static const G equals{".....", ".....", "#####", ".....", "#####", ".....", "....."};
    static const G comma{".....", ".....", ".....", ".....", ".##..", "..#..", ".#..."};
    static const G percent{"##...", "##..#", "...#.", "..#..", ".#...", "#..##", "...##"};
    const unsigned char u = static_cast<unsigned char>(std::toupper(static_cast<unsigned char>(c)));
    if (u >= '0' && u <= '9') return &digits[u - '0'];
    if (u >= 'A' && u <= 'Z') return &letters[u - 'A'];
    switch (u) {
        case '.': return &dot;
        case ':': return &colon;
        case '/': return &slash;
        case '(': return &open;
        case ')': return &close;
        case '-': return &minus;
        case '=': return &equals;
        case ',': return &comma;
        case '%': return &percent;
        default: return nullptr;
    }
}

constexpr const char* kVertexShader = R"(#version 330 core
uniform vec2 uOriginNdc;
uniform vec2 uSizeNdc;
out vec2 vUv;
void main() {
    vec2 corner = vec2(gl_VertexID & 1, gl_VertexID >> 1);  // triangle strip over the unit square
    vUv = vec2(corner.x, corner.y);
    gl_Position = vec4(uOriginNdc + vec2(corner.x, -corner.y) * uSizeNdc, 0.0, 1.0);
}
)";

constexpr const char* kFragmentShader = R"(#version 330 core
uniform sampler2D uText;
in vec2 vUv;
out vec4 fragColour;
void main() {
    float coverage = texture(uText, vUv).r;
    fragColour = mix(vec4(0.0, 0.0, 0.0, 0.55), vec4(1.0, 1.0, 0.6, 1.0), coverage);
}
)";

}  // namespace

std::vector<std::uint8_t> rasteriseText(const std::vector<std::string>& lines, int scale, int& width, int& height) {
    constexpr int pad = 2, advance = kGlyphW + 1, lineHeight = kGlyphH + 3;
    std::size_t longest = 1;
    for (const auto& l : lines) longest = std::max(longest, l.size());
    width = (static_cast<int>(longest) * advance + 2 * pad) * scale;
    height = (static_cast<int>(lines.size()) * lineHeight + 2 * pad) * scale;
    std::vector<std::uint8_t> image(static_cast<std::size_t>(width) * height, 0);
    for (std::size_t li = 0; li < lines.size(); ++li)
        for (std::size_t ci = 0; ci < lines[li].size(); ++ci) {
            const auto* g = glyph(lines[li][ci]);
            if (!g) continue;
            for (int gy = 0; gy < kGlyphH; ++gy)
                for (int gx = 0; gx < kGlyphW; ++gx) {
                    if ((*g)[gy][gx] != '#') continue;
                    const int x0 = (pad + static_cast<int>(ci) * advance + gx) * scale;
                    const int y0 = (pad + static_cast<int>(li) * lineHeight + gy) * scale;
                    for (int sy = 0; sy < scale; ++sy)
                        for (int sx = 0; sx < scale; ++sx)
                            image[static_cast<std::size_t>(y0 + sy) * width + x0 + sx] = 255;
                }
        }
    return image;
}

Overlay::~Overlay() {
    if (m_texture) gl::DeleteTextures(1, &m_texture);
    if (m_vao) gl::DeleteVertexArrays(1, &m_vao);
    if (m_program) gl::DeleteProgram(m_program);
}

bool Overlay::initialise(std::string& error) {
    auto compileOne = [&](GLenum type, const char* source) -> unsigned {
        const unsigned s = gl::CreateShader(type);
        gl::ShaderSource(s, 1, &source, nullptr);
        gl::CompileShader(s);
        GLint ok = 0;
        gl::GetShaderiv(s, GL_COMPILE_STATUS, &ok);
        if (!ok) {
            char log[1024] = {};
            gl::GetShaderInfoLog(s, sizeof log, nullptr, log);
            error = std::string("overlay shader: ") + log;
        }
        return s;
    };
    const unsigned vs = compileOne(GL_VERTEX_SHADER, kVertexShader);
    const unsigned fs = compileOne(GL_FRAGMENT_SHADER, kFragmentShader);
    m_program = gl::CreateProgram();
    gl::AttachShader(m_program, vs);
    gl::AttachShader(m_program, fs);
    gl::LinkProgram(m_program);
    gl::DeleteShader(vs);
    gl::DeleteShader(fs);
    GLint ok = 0;
    gl::GetProgramiv(m_program, GL_LINK_STATUS, &ok);
    if (!ok) {
        if (error.empty()) error = "overlay shader link failed";
        return false;
    }
    gl::GenVertexArrays(1, &m_vao);
    gl::GenTextures(1, &m_texture);
    gl::BindTexture(GL_TEXTURE_2D, m_texture);
    gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    return true;
}

void Overlay::draw(const std::vector<std::string>& lines, int viewportWidth, int viewportHeight) {
    if (viewportWidth <= 0 || viewportHeight <= 0) return;
    int w = 0, h = 0;
    const int scale = viewportHeight >= 700 ? 2 : 1;
    const auto pixels = rasteriseText(lines, scale, w, h);
    gl::ActiveTexture(GL_TEXTURE0);
    gl::BindTexture(GL_TEXTURE_2D, m_texture);
    gl::PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    gl::TexImage2D(GL_TEXTURE_2D, 0, GL_R8, w, h, 0, GL_RED, GL_UNSIGNED_BYTE, pixels.data());
    gl::Disable(GL_DEPTH_TEST);
    gl::Enable(GL_BLEND);
    gl::BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    gl::PolygonMode(GL_FRONT_AND_BACK, GL_FILL);
    gl::UseProgram(m_program);
    const float origin[2] = {-1.0f, 1.0f};
    const float size[2] = {2.0f * static_cast<float>(w) / static_cast<float>(viewportWidth),
                           2.0f * static_cast<float>(h) / static_cast<float>(viewportHeight)};
    gl::Uniform1i(gl::GetUniformLocation(m_program, "uText"), 0);
    const GLint o = gl::GetUniformLocation(m_program, "uOriginNdc");
    const GLint s = gl::GetUniformLocation(m_program, "uSizeNdc");
    gl::Uniform2f(o, origin[0], origin[1]);
    gl::Uniform2f(s, size[0], size[1]);
    gl::BindVertexArray(m_vao);
    gl::DrawArrays(GL_TRIANGLE_STRIP, 0, 4);
    gl::BindVertexArray(0);
    gl::UseProgram(0);
    gl::Disable(GL_BLEND);
}

}  // namespace isolab::view
