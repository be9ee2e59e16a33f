#include "io/MeshIOCommon.h"

#include <cerrno>
#include <cstdio>

namespace isolab::geom::detail {

Result<std::vector<char>> readWholeFile(const std::filesystem::path& path, const std::string& where) {
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);
    if (!ec && std::filesystem::exists(status) && !std::filesystem::is_regular_file(status))
        return Result<std::vector<char>>::failure("not a regular file", where);
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) return Result<std::vector<char>>::failure(std::string("cannot open: ") + std::strerror(errno), where);
    std::vector<char> data;
    char chunk[1 << 16];
    const auto size = std::filesystem::file_size(path, ec);
    if (!ec) data.reserve(static_cast<std::size_t>(size));
    std::size_t n;
    while ((n = std::fread(chunk, 1, sizeof(chunk), f)) > 0) data.insert(data.end(), chunk, chunk + n);
    const bool failed = std::ferror(f) != 0;
    const int error = errno;
    std::fclose(f);
    if (failed) return Result<std::vector<char>>::failure(std::string("read error: ") + std::strerror(error), where);
    return data;
}

std::string quoteLine(std::string_view text, std::size_t max) {
    std::string out = "'";
    for (std::size_t i = 0; i < text.size() && i < max; ++i) {
        const auto c = static_cast<unsigned char>(text[i]);
        out.push_back(c >= 0x20 && c < 0x7f ? static_cast<char>(c) : '?');
    }
    if (text.size() > max) out += "...";
    return out + "'";
}

namespace {

void appendUtf8(std::vector<char>& out, std::uint32_t cp) {
    const auto put = [&out](std::uint32_t byte) { out.push_back(static_cast<char>(static_cast<unsigned char>(byte))); };
    if (cp < 0x80) {
        put(cp);
    } else if (cp < 0x800) {
        put(0xC0 | (cp >> 6));
        put(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
        put(0xE0 | (cp >> 12));
        put(0x80 | ((cp >> 6) & 0x3F));
        put(0x80 | (cp & 0x3F));
    } else {
        put(0xF0 | (cp >> 18));
        put(0x80 | ((cp >> 12) & 0x3F));
        put(0x80 | ((cp >> 6) & 0x3F));
        put(0x80 | (cp & 0x3F));
    }
}

bool startsWith(const std::vector<char>& data, std::string_view prefix) {
    return data.size() >= prefix.size() && std::memcmp(data.data(), prefix.data(), prefix.size()) == 0;
}

}  // namespace

Result<std::vector<char>> decodeText(std::vector<char> data, const std::string& where) {
    using R = Result<std::vector<char>>;
    if (startsWith(data, "\xEF\xBB\xBF")) {  // UTF-8 byte-order mark: the text is already UTF-8
        data.erase(data.begin(), data.begin() + 3);
        return data;
    }
    if (startsWith(data, std::string_view("\xFF\xFE\0\0", 4)) || startsWith(data, std::string_view("\0\0\xFE\xFF", 4)))
        return R::failure("the file is UTF-32 text (byte-order mark); save it as UTF-8 or ASCII", where);
    const bool little = startsWith(data, "\xFF\xFE");
    if (!little && !startsWith(data, "\xFE\xFF")) return data;

    const char* name = little ? "UTF-16 LE" : "UTF-16 BE";
    if (data.size() % 2 != 0)
        return R::failure(std::string("the file is ") + name + " text (byte-order mark) with an odd number of bytes (truncated?)", where);
    std::vector<char> text;
    text.reserve(data.size() / 2);
    const auto unit = [&](std::size_t i) {
        const auto a = static_cast<unsigned char>(data[i]), b = static_cast<unsigned char>(data[i + 1]);
        return static_cast<std::uint32_t>(little ? (b << 8) | a : (a << 8) | b);
    };
    for (std::size_t i = 2; i < data.size(); i += 2) {
        std::uint32_t cp = unit(i);
        if (cp >= 0xD800 && cp < 0xDC00 && i + 3 < data.size()) {
            const std::uint32_t low = unit(i + 2);
            if (low >= 0xDC00 && low < 0xE000) {
                cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
                i += 2;
            }
        }
        if (cp >= 0xD800 && cp < 0xE000)
            return R::failure(std::string("invalid ") + name + " text: unpaired surrogate at byte " + std::to_string(i), where);
        appendUtf8(text, cp);
    }
    R result(std::move(text));
    result.addWarning(std::string("the file is ") + name + " text (byte-order mark); decoded to UTF-8", where);
    return result;
}

Status checkNoNulBytes(const std::vector<char>& data, std::string_view format, const std::string& where) {
    const void* nul = std::memchr(data.data(), '\0', data.size());
    if (!nul) return Ok{};
    const auto offset = static_cast<std::size_t>(static_cast<const char*>(nul) - data.data());
    return Status::failure("byte " + std::to_string(offset) + " is NUL: not a " + std::string(format) +
                               " text file (binary data, or UTF-16/UTF-32 text without a byte-order mark?)",
                           where);
}

Result<TriangleMesh> ReadNotes::finish(TriangleMesh mesh, std::string_view format) const {
    if (mesh.triangles.empty())
        return fail(std::string(format) + " file holds no faces (" + std::to_string(mesh.positions.size()) +
                    " vertices): Isolab reads surface meshes, not point clouds or wire frames");
    return Result<TriangleMesh>(std::move(mesh), m_diagnostics);
}

void FaceTally::report(ReadNotes& notes) const {
    // Read as polygons (readPolygonMesh), faces are kept whole: nothing was triangulated.
    const bool polygonsKept = PolygonCapture::active() != nullptr;
    if (polygons > 0 && !polygonsKept) {
        std::string how = std::to_string(polygons) + " faces with more than three corners into " + std::to_string(fromPolygons) + " triangles";
        if (earClipped > 0) how += " (" + std::to_string(earClipped) + " non-convex faces by ear clipping)";
        notes.warn("triangulated " + how);
    }
    if (repeats > 0) notes.warn("removed repeated corners from " + std::to_string(repeats) + " faces");
    if (notSimple > 0 && !polygonsKept)
        notes.warn(std::to_string(notSimple) + " faces are not simple polygons (they cross themselves or are degenerate): "
                   "fan-triangulated, the triangles may overlap");
    if (tooSmall > 0) notes.warn("skipped " + std::to_string(tooSmall) + " faces with fewer than three distinct corners");
}

}  // namespace isolab::geom::detail
