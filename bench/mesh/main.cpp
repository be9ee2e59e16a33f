// bench_mesh: what the geometry core costs the view (course notes 2.2).
//   - triangulation of a 1M-face polygon mesh by the three methods of Figure 16,
//   - triangle strips and Tipsify vertex-cache ordering of a 1M-triangle mesh,
//   - the TriangleMesh → vtkPolyData adaptation the 3D view performs,
//   - vertices transformed per triangle through a 20-entry FIFO vertex cache (2.2.3) for plain,
//     stripped and cache-ordered index buffers, against 3 for unindexed triangles.
// Medians of several runs; JSON on stdout (DESIGN.md, "Performance").
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include <vtkCellArray.h>
#include <vtkFloatArray.h>
#include <vtkIdTypeArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include "isolab/geom/PolygonTriangulation.h"
#include "isolab/geom/Primitives.h"
#include "isolab/geom/TriangleStrips.h"
#include "BenchTiming.h"
#include "isolab/geom/VertexCache.h"

using namespace isolab::geom;

namespace {

using isolab::bench::medianMs;

/// A torus of n × m quads as a polygon mesh (n·m faces).
PolyMesh quadTorus(int n, int m) {
    PolyMesh poly;
    const TriangleMesh t = torus({.majorRadius = 3, .minorRadius = 1, .majorSegments = n, .minorSegments = m});
    for (const auto& p : t.positions) poly.add_vertex(PolyMesh::Point(p[0], p[1], p[2]));
    const auto v = [&](int i, int j) { return PolyMesh::VertexHandle((i % n) * m + (j % m)); };
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < m; ++j) poly.add_face({v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1)});
    return poly;
}

/// The adaptor the view needs: float points, triangle cells, normals (a copy, as VTK owns its arrays).
vtkSmartPointer<vtkPolyData> polyDataFromMesh(const TriangleMesh& mesh) {
    auto coords = vtkSmartPointer<vtkFloatArray>::New();
    coords->SetNumberOfComponents(3);
    coords->SetNumberOfTuples(static_cast<vtkIdType>(mesh.positions.size()));
    std::memcpy(coords->GetPointer(0), mesh.positions.data(), mesh.positions.size() * sizeof(mesh.positions[0]));
    auto points = vtkSmartPointer<vtkPoints>::New();
    points->SetData(coords);
    auto offsets = vtkSmartPointer<vtkIdTypeArray>::New();
    auto connectivity = vtkSmartPointer<vtkIdTypeArray>::New();
    offsets->SetNumberOfTuples(static_cast<vtkIdType>(mesh.triangles.size() + 1));
    connectivity->SetNumberOfTuples(static_cast<vtkIdType>(3 * mesh.triangles.size()));
    vtkIdType* o = offsets->GetPointer(0);
    vtkIdType* c = connectivity->GetPointer(0);
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        o[t] = static_cast<vtkIdType>(3 * t);
        c[3 * t] = mesh.triangles[t][0];
        c[3 * t + 1] = mesh.triangles[t][1];
        c[3 * t + 2] = mesh.triangles[t][2];
    }
    o[mesh.triangles.size()] = static_cast<vtkIdType>(3 * mesh.triangles.size());
    auto cells = vtkSmartPointer<vtkCellArray>::New();
    cells->SetData(offsets, connectivity);
    auto poly = vtkSmartPointer<vtkPolyData>::New();
    poly->SetPoints(points);
    poly->SetPolys(cells);
    if (mesh.hasNormals()) {
        auto normals = vtkSmartPointer<vtkFloatArray>::New();
        normals->SetName("Normals");
        normals->SetNumberOfComponents(3);
        normals->SetNumberOfTuples(static_cast<vtkIdType>(mesh.normals.size()));
        std::memcpy(normals->GetPointer(0), mesh.normals.data(), mesh.normals.size() * sizeof(mesh.normals[0]));
        poly->GetPointData()->SetNormals(normals);
    }
    return poly;
}

}  // namespace

int main(int argc, char** argv) {
    int runs = 5, n = 1000, m = 1000;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--runs" && i + 1 < argc) runs = std::max(1, std::atoi(argv[++i]));
        else if (a == "--size" && i + 1 < argc) n = m = std::max(8, std::atoi(argv[++i]));
        else {
            std::fprintf(stderr, "usage: bench_mesh [--runs N] [--size N (an N x N quad torus, N² faces)]\n");
            return 2;
        }
    }
    // --- Triangulation of n·m quads (Figure 16).
    const PolyMesh poly = quadTorus(n, m);
    double triMs[3];
    std::size_t triFaces[3];
    const PolygonSplit methods[3] = {PolygonSplit::CentreVertex, PolygonSplit::Fan, PolygonSplit::Strip};
    for (int k = 0; k < 3; ++k) {
        std::size_t faces = 0;
        triMs[k] = medianMs(runs, [&] { faces = triangulate(poly, methods[k]).n_faces(); });
        triFaces[k] = faces;
    }
    // --- A 1M-triangle mesh (n × m/2 quads, rows in order: the "plain" buffer).
    const TriangleMesh mesh = torus({.majorRadius = 3, .minorRadius = 1, .majorSegments = n, .minorSegments = m / 2});
    std::vector<TriangleStrip> strips;
    const double stripMs = medianMs(runs, [&] { strips = buildTriangleStrips(mesh.triangles); });
    std::vector<std::array<std::uint32_t, 3>> ordered;
    const double orderMs = medianMs(runs, [&] { ordered = optimiseVertexCache(mesh.triangles, mesh.vertexCount()); });
    vtkIdType cells = 0;
    const double vtkMs = medianMs(runs, [&] { cells = polyDataFromMesh(mesh)->GetNumberOfCells(); });
    const double measureMs = medianMs(runs, [&] { (void)verticesPerTriangle(mesh.triangles, mesh.vertexCount()); });
    std::vector<std::array<std::uint32_t, 3>> shuffled(mesh.triangles.begin(), mesh.triangles.end());
    std::shuffle(shuffled.begin(), shuffled.end(), std::mt19937(7));

    const std::size_t V = mesh.vertexCount(), F = mesh.triangleCount();
    const double plain = verticesPerTriangle(mesh.triangles, V);
    const double stripStream = verticesPerTriangle(strips, V);
    const double stripList = verticesPerTriangle(trianglesFromStrips(strips), V);
    const double cacheOrdered = verticesPerTriangle(ordered, V);
    const double random = verticesPerTriangle(shuffled, V);
    std::printf("{\n");
    std::printf("  \"runs\": %d,\n", runs);
    std::printf("  \"triangulation\": {\"polygon_faces\": %zu, \"centre_vertex_ms\": %.1f, \"fan_ms\": %.1f, \"strip_ms\": %.1f, "
                "\"triangles\": [%zu, %zu, %zu]},\n",
                poly.n_faces(), triMs[0], triMs[1], triMs[2], triFaces[0], triFaces[1], triFaces[2]);
    std::printf("  \"strips\": {\"triangles\": %zu, \"ms\": %.1f, \"count\": %zu, \"indices_per_triangle\": %.3f},\n", F, stripMs,
                strips.size(), static_cast<double>(stripIndexCount(strips)) / static_cast<double>(F));
    std::printf("  \"cache_ordering\": {\"ms\": %.1f, \"method\": \"tipsify\"},\n", orderMs);
    std::printf("  \"vtk_polydata\": {\"vertices\": %zu, \"cells\": %lld, \"ms\": %.1f},\n", V, static_cast<long long>(cells), vtkMs);
    std::printf("  \"fifo_measure_ms\": %.1f,\n", measureMs);
    std::printf("  \"vertices_per_triangle_fifo20\": {\"unindexed\": 3.0, \"random_order\": %.3f, \"plain\": %.3f, "
                "\"strips_stream\": %.3f, \"strips_as_list\": %.3f, \"cache_ordered\": %.3f, \"target_cache_ordered\": 0.75}\n",
                random, plain, stripStream, stripList, cacheOrdered);
    std::printf("}\n");
    return 0;
}
