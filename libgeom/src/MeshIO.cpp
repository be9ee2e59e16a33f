// The public mesh file API: the format by extension, atomic writes, and reading with the format
// found from the file's first bytes and its extension. One file per format in io/.
#include "isolab/geom/MeshIO.h"
#include "isolab/geom/PolygonMesh.h"

#include <limits>

#include "io/MeshIOCommon.h"

namespace isolab::geom {

namespace {

std::string lowerExtension(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return ext;
}

Status checkWritable(const TriangleMesh& mesh, const std::string& where) {
    const std::size_t n = mesh.positions.size();
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
        const auto& t = mesh.triangles[i];
        if (t[0] >= n || t[1] >= n || t[2] >= n)
            return Status::failure("triangle " + std::to_string(i) + " has a vertex index out of range (" +
                                       std::to_string(n) + " vertices)",
                                   where);
    }
    return Ok{};
}

/// Prepends @p warnings (from decoding the text) to @p result's diagnostics.
Result<TriangleMesh> withWarnings(Result<TriangleMesh> result, const std::vector<Diagnostic>& warnings) {
    if (warnings.empty()) return result;
    std::vector<Diagnostic> all = warnings;
    all.insert(all.end(), result.diagnostics().begin(), result.diagnostics().end());
    if (!result) return Result<TriangleMesh>::failure(std::move(all));
    return Result<TriangleMesh>(std::move(*result), std::move(all));
}

bool startsWith(const std::vector<char>& data, std::string_view prefix) {
    return data.size() >= prefix.size() && std::string_view(data.data(), prefix.size()) == prefix;
}

Result<TriangleMesh> readText(const std::vector<char>& data, const std::string& ext, const std::string& where) {
    if (startsWith(data, "ply\n") || startsWith(data, "ply\r")) return detail::readPly(data, where);
    if (ext == ".ply") return Result<TriangleMesh>::failure("not a PLY file (no 'ply' magic line)", where);
    if (ext == ".stl") return detail::readStl(data, where);
    if (ext == ".obj") return detail::readObj(data, where);
    if (ext == ".off" || startsWith(data, "OFF\n") || startsWith(data, "OFF ") || startsWith(data, "OFF\r"))
        return detail::readOff(data, where);
    if (detail::hasBinaryStlSize(data)) return detail::readBinaryStl(data, where);
    return Result<TriangleMesh>::failure("unknown mesh format '" + ext + "' (expected .ply, .stl, .obj or .off)", where);
}

}  // namespace

Result<MeshFormat> meshFormatFromPath(const std::filesystem::path& path) {
    const std::string ext = lowerExtension(path);
    if (ext == ".ply") return MeshFormat::Ply;
    if (ext == ".stl") return MeshFormat::Stl;
    if (ext == ".obj") return MeshFormat::Obj;
    if (ext == ".off") return MeshFormat::Off;
    return Result<MeshFormat>::failure(
        "unknown mesh format '" + ext + "' (expected .ply, .stl, .obj or .off)", path.string());
}

Status writeMesh(const TriangleMesh& mesh, const std::filesystem::path& path) {
    const auto format = meshFormatFromPath(path);
    if (!format) return Status::failureFrom(format);
    return writeMesh(mesh, path, *format);
}

Status writeMesh(const TriangleMesh& mesh, const std::filesystem::path& path, MeshFormat format, const MeshWriteOptions& options) {
    const std::string where = path.string();
    if (auto ok = checkWritable(mesh, where); !ok) return ok;
    if (mesh.positions.size() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
        return Status::failure("too many vertices for a mesh file", where);
    if (format == MeshFormat::Stl && mesh.triangles.size() > std::numeric_limits<std::uint32_t>::max())
        return Status::failure("too many triangles for binary STL", where);

    AtomicFile file(path);
    if (auto opened = file.open(); !opened) return opened;
    detail::ChunkWriter out(file);
    switch (format) {
        case MeshFormat::Ply: detail::writePly(mesh, out, options.plyColours); break;
        case MeshFormat::Stl: detail::writeStl(mesh, out); break;
        case MeshFormat::Obj: detail::writeObj(mesh, out); break;
        case MeshFormat::Off: detail::writeOff(mesh, out); break;
    }
    out.flush();
    return file.commit();
}

Status writePolygonMesh(const PolygonMesh& mesh, const std::filesystem::path& path) {
    const auto format = meshFormatFromPath(path);
    if (!format) return Status::failureFrom(format);
    if (*format == MeshFormat::Stl) return writeMesh(triangulatePolygonMesh(mesh), path, MeshFormat::Stl);
    const std::string where = path.string();
    if (mesh.points.size() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
        return Status::failure("too many vertices for a mesh file", where);
    AtomicFile file(path);
    if (auto opened = file.open(); !opened) return opened;
    detail::ChunkWriter out(file);
    // Each number followed by @p after (none when 0); %.17g: the double exactly.
    const auto number = [&out](double v, char after) {
        char* p = out.reserve(40);
        p += std::snprintf(p, 40, "%.17g", v);
        if (after) *p++ = after;
        out.advance(p);
    };
    const auto integer = [&out](std::uint64_t v, char after) {
        char* p = out.reserve(24);
        p += std::snprintf(p, 24, "%llu", static_cast<unsigned long long>(v));
        if (after) *p++ = after;
        out.advance(p);
    };
    // " i j k ...\n": face @p f's corners counted from @p base (OBJ's 1).
    const auto corners = [&](std::size_t f, std::uint64_t base) {
        for (std::uint32_t v : mesh.face(f)) {
            out.text(" ");
            integer(std::uint64_t{v} + base, 0);
        }
        out.text("\n");
    };
    const std::size_t nv = mesh.vertexCount(), nf = mesh.faceCount();
    switch (*format) {
        case MeshFormat::Obj:
            out.text("# OBJ written by Isolab (LPS mm), polygons as they are\n");
            for (const Point3& q : mesh.points) {
                out.text("v ");
                number(q.x, ' ');
                number(q.y, ' ');
                number(q.z, '\n');
            }
            for (std::size_t f = 0; f < nf; ++f) {
                out.text("f");
                corners(f, 1);
            }
            break;
        case MeshFormat::Off:
            out.text("OFF\n");
            integer(nv, ' ');
            integer(nf, ' ');
            out.text("0\n");
            for (const Point3& q : mesh.points) {
                number(q.x, ' ');
                number(q.y, ' ');
                number(q.z, '\n');
            }
            for (std::size_t f = 0; f < nf; ++f) {
                integer(mesh.faceSize(f), 0);
                corners(f, 0);
            }
            break;
        case MeshFormat::Ply:
            out.text("ply\nformat ascii 1.0\ncomment written by Isolab (LPS mm), polygons as they are\nelement vertex ");
            integer(nv, '\n');
            out.text("property double x\nproperty double y\nproperty double z\nelement face ");
            integer(nf, '\n');
            out.text("property list uchar int vertex_indices\nend_header\n");
            for (const Point3& q : mesh.points) {
                number(q.x, ' ');
                number(q.y, ' ');
                number(q.z, '\n');
            }
            for (std::size_t f = 0; f < nf; ++f) {
                if (mesh.faceSize(f) > 255) return Status::failure("face " + std::to_string(f) + " has more than 255 corners (PLY uchar list)", where);
                integer(mesh.faceSize(f), 0);
                corners(f, 0);
            }
            break;
        case MeshFormat::Stl: break;
    }
    out.flush();
    return file.commit();
}

Result<PolygonMesh> readPolygonMesh(const std::filesystem::path& path) {
    detail::PolygonCapture capture;
    auto triangles = readMesh(path);
    if (!triangles) return Result<PolygonMesh>::failureFrom(triangles);
    PolygonMesh mesh;
    const bool stl = capture.vertices.empty() && !triangles->triangles.empty();  // STL: triangles only, no polygons to keep
    if (stl) mesh = polygonMeshFromTriangles(*triangles);
    else {
        mesh.points.reserve(triangles->positions.size());
        for (const auto& p : triangles->positions) mesh.points.emplace_back(p[0], p[1], p[2]);
        mesh.faceStarts = std::move(capture.starts);
        mesh.faceVertices = std::move(capture.vertices);
    }
    std::vector<Diagnostic> diagnostics = triangles.diagnostics();
    if (triangles->hasColours())
        diagnostics.push_back({Severity::Warning, "vertex colours not kept (a polygon mesh has none)", path.string()});
    return Result<PolygonMesh>(std::move(mesh), std::move(diagnostics));
}

Result<TriangleMesh> readMesh(const std::filesystem::path& path) {
    const std::string where = path.string();
    auto data = detail::readWholeFile(path, where);
    if (!data) return Result<TriangleMesh>::failureFrom(data);
    if (data->empty()) return Result<TriangleMesh>::failure("file is empty", where);
    const std::string ext = lowerExtension(path);

    // A binary STL's 80-byte header is free: it may start with "solid" or with bytes that look
    // like a byte-order mark, so its size decides first.
    if ((ext == ".stl" || ext.empty()) && detail::hasBinaryStlSize(*data)) return detail::readBinaryStl(*data, where);
    const auto first = static_cast<unsigned char>(data->front());
    if (first != 0xEF && first != 0xFE && first != 0xFF && first != 0x00) return readText(*data, ext, where);

    // Text with a byte-order mark (UTF-8, UTF-16 LE/BE): decode, then read as usual.
    auto text = detail::decodeText(*data, where);
    if (!text) {
        if (ext == ".stl") return detail::readBinaryStl(*data, where);  // not text after all
        return Result<TriangleMesh>::failureFrom(text);
    }
    if (text->empty()) return withWarnings(Result<TriangleMesh>::failure("file holds only a byte-order mark", where), text.diagnostics());
    if (ext == ".stl" && text->size() == data->size()) return detail::readStl(*data, where);  // no mark: binary
    return withWarnings(readText(*text, ext, where), text.diagnostics());
}

}  // namespace isolab::geom
