#include "SchemeSupport.h"

#include <algorithm>
#include <cstdio>
#include <numeric>

namespace isolab::geom::detail::schemes {

CornerTopology::CornerTopology(const PolygonMesh& mesh) : m_mesh(&mesh) {
    const std::size_t nc = mesh.faceVertices.size();
    m_face.resize(nc);
    for (std::size_t f = 0; f < mesh.faceCount(); ++f)
        for (std::uint32_t c = mesh.faceStarts[f]; c < mesh.faceStarts[f + 1]; ++c) m_face[c] = static_cast<std::uint32_t>(f);
    // Half-edges sorted by (from, to); the opposite of from -> to is found as to -> from.
    const auto key = [&](std::uint32_t c) { return (std::uint64_t{vertex(c)} << 32) | vertex(next(c)); };
    std::vector<std::uint32_t> order(nc);
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return key(a) < key(b); });
    m_opposite.assign(nc, kNoCorner);
    for (std::uint32_t c = 0; c < nc; ++c) {
        const std::uint64_t reverse = (std::uint64_t{vertex(next(c))} << 32) | vertex(c);
        const auto it = std::lower_bound(order.begin(), order.end(), reverse, [&](std::uint32_t o, std::uint64_t k) { return key(o) < k; });
        if (it != order.end() && key(*it) == reverse) m_opposite[c] = *it;
        else ++m_boundaryEdges;
    }
    m_fanStart.assign(mesh.vertexCount(), kNoCorner);
    std::vector<std::uint32_t> cornersAt(mesh.vertexCount(), 0);
    for (std::uint32_t c = 0; c < nc; ++c) {
        const std::uint32_t v = vertex(c);
        ++cornersAt[v];
        // A boundary fan starts at the corner whose outgoing edge is on the boundary.
        if (m_fanStart[v] == kNoCorner || m_opposite[c] == kNoCorner) m_fanStart[v] = c;
    }
    for (std::uint32_t v = 0; v < mesh.vertexCount(); ++v) {
        if (m_fanStart[v] == kNoCorner) continue;
        if (boundaryVertex(v)) m_boundaryCorners += cornersAt[v];
        else ++m_interiorVertices;
    }
}

std::vector<std::uint32_t> CornerTopology::fan(std::uint32_t v) const {
    std::vector<std::uint32_t> out;
    const std::uint32_t start = m_fanStart[v];
    if (start == kNoCorner) return out;
    std::uint32_t c = start;
    do {
        out.push_back(c);
        c = rotate(c);
    } while (c != kNoCorner && c != start);
    return out;
}

std::uint32_t CornerTopology::boundaryPrevious(std::uint32_t v) const {
    std::uint32_t c = m_fanStart[v];
    for (std::uint32_t r = rotate(c); r != kNoCorner; r = rotate(r)) c = r;
    return vertex(prev(c));  // the fan's last face enters v by a boundary edge
}

Status checkSchemeInput(const PolygonMesh& mesh, const SubdivisionOptions& options, const std::string& scheme, bool needTriangles) {
    if (options.levels < 0 || options.levels > 12)
        return Status::failure("levels " + std::to_string(options.levels) + " is outside 0 to 12");
    const auto topology = checkPolygonMesh(mesh);
    if (!topology) return Status::failureFrom(topology);
    if (needTriangles)
        for (std::size_t f = 0; f < mesh.faceCount(); ++f)
            if (mesh.faceSize(f) != 3)
                return Status::failure(scheme + " subdivision needs a triangle mesh; face " + std::to_string(f) + " has " +
                                       std::to_string(mesh.faceSize(f)) + " vertices");
    Status ok = Ok{};
    if (!options.creases.empty() || !options.corners.empty())
        ok.addWarning(scheme + " subdivision ignores the " + std::to_string(options.creases.size()) + " creases and " +
                      std::to_string(options.corners.size()) + " corners (Catmull-Clark and Loop only)");
    return ok;
}

std::string mebibytes(std::size_t bytes) {
    char text[48];
    std::snprintf(text, sizeof text, "%.1f MiB", static_cast<double>(bytes) / (1024.0 * 1024.0));
    return text;
}

namespace {
std::size_t meshBytes(const LevelSize& s) {
    return s.vertices * sizeof(Point3) + (s.faces + 1) * sizeof(std::uint32_t) + s.corners * sizeof(std::uint32_t);
}
}  // namespace

Status checkMemoryBudget(const std::vector<LevelSize>& sizes, const SubdivisionOptions& options, const std::string& scheme) {
    if (options.memoryBudgetBytes == 0) return Ok{};
    std::size_t peak = 0;
    for (std::size_t l = 1; l < sizes.size(); ++l) {
        // The level read, its topology (face, opposite and a sort order per corner; a fan start
        // per vertex) and the level made.
        const LevelSize& from = sizes[l - 1];
        const std::size_t topology = 3 * from.corners * sizeof(std::uint32_t) + from.vertices * sizeof(std::uint32_t);
        peak = std::max(peak, meshBytes(from) + topology + meshBytes(sizes[l]));
    }
    if (peak <= options.memoryBudgetBytes) return Ok{};
    const LevelSize& last = sizes.back();
    return Status::failure(scheme + " subdivision to level " + std::to_string(sizes.size() - 1) + " (" + std::to_string(last.vertices) +
                           " vertices, " + std::to_string(last.faces) + " faces) needs " + mebibytes(peak) + ", over the budget of " +
                           mebibytes(options.memoryBudgetBytes));
}

bool reportProgress(const SubdivisionOptions& options, int done) {
    return !options.progress || options.progress(done, options.levels);
}

}  // namespace isolab::geom::detail::schemes
