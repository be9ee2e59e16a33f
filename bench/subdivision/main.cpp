// bench_subdivision: what uniform subdivision costs, ours against OpenSubdiv 3.5 Far and OpenMesh.
//   - Catmull-Clark of the cube to level 7 (98 304 quads),
//   - Catmull-Clark of a marching-cubes sphere of about 10^5 triangles to level 3,
//   - Loop of the same sphere to level 3,
//   - adaptive Catmull-Clark (subdivideAdaptive) of the cube refined twice (96 quads, 8
//     extraordinary vertices) to level 6 with regular regions at level 2, against our uniform
//     refinement to level 6: faces and time of each.
// Each run is topology and positions from the cage: subdivide() for us; for Far
// TopologyRefinerFactory<TopologyDescriptor>::Create, RefineUniform (no full topology in the last
// level, Far's default) and PrimvarRefinerReal<double>::Interpolate level by level (double
// positions, as ours); for OpenMesh CatmullClarkT / LoopT on a fresh copy of the PolyMesh /
// TriMesh (the copy is not timed). One thread everywhere. Medians of several runs, alternating;
// JSON on stdout. "far_over_ours" > 1: we are faster. "bytes_per_face": heap held by the result
// (ours: the PolygonMesh; Far: the refiner and the last level's positions) per output face.
#include <malloc.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "BenchTiming.h"
#include "isolab/geom/Subdivision.h"  // OpenMesh's mesh types before its subdividers

#include <OpenMesh/Tools/Subdivider/Uniform/CatmullClarkT.hh>
#include <OpenMesh/Tools/Subdivider/Uniform/LoopT.hh>
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include "isolab/synth/Phantom.h"
#include "isolab/volume/MarchingCubes.h"

using namespace isolab;
using namespace isolab::geom;

namespace {

namespace far = OpenSubdiv::Far;

struct FarPoint {
    double x = 0, y = 0, z = 0;
    void Clear(void* = nullptr) { x = y = z = 0; }
    void AddWithWeight(const FarPoint& p, double w) {
        x += w * p.x;
        y += w * p.y;
        z += w * p.z;
    }
};

struct FarResult {
    std::unique_ptr<far::TopologyRefiner> refiner;
    std::vector<FarPoint> points;
};

FarResult farSubdivide(const PolygonMesh& mesh, SubdivisionScheme scheme, int levels) {
    using Factory = far::TopologyRefinerFactory<far::TopologyDescriptor>;
    std::vector<int> sizes(mesh.faceCount());
    for (std::size_t f = 0; f < mesh.faceCount(); ++f) sizes[f] = int(mesh.faceSize(f));
    far::TopologyDescriptor desc;
    desc.numVertices = int(mesh.vertexCount());
    desc.numFaces = int(mesh.faceCount());
    desc.numVertsPerFace = sizes.data();
    desc.vertIndicesPerFace = reinterpret_cast<const far::Index*>(mesh.faceVertices.data());
    OpenSubdiv::Sdc::Options sdc;
    sdc.SetVtxBoundaryInterpolation(OpenSubdiv::Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
    const auto type = scheme == SubdivisionScheme::Loop ? OpenSubdiv::Sdc::SCHEME_LOOP : OpenSubdiv::Sdc::SCHEME_CATMARK;
    FarResult r;
    r.refiner.reset(Factory::Create(desc, Factory::Options(type, sdc)));
    r.refiner->RefineUniform(far::TopologyRefiner::UniformOptions(levels));
    std::vector<FarPoint> src(mesh.vertexCount());
    for (std::size_t v = 0; v < mesh.vertexCount(); ++v) src[v] = {mesh.points[v].x, mesh.points[v].y, mesh.points[v].z};
    far::PrimvarRefinerReal<double> primvar(*r.refiner);
    for (int level = 1; level <= levels; ++level) {
        std::vector<FarPoint> dst(r.refiner->GetLevel(level).GetNumVertices());
        primvar.Interpolate(level, src, dst);
        src.swap(dst);
    }
    r.points = std::move(src);
    return r;
}

PolygonMesh cube() {
    PolygonMesh m;
    for (int i = 0; i < 8; ++i) m.points.emplace_back(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1);
    m.addFace({0, 2, 3, 1});
    m.addFace({4, 5, 7, 6});
    m.addFace({0, 1, 5, 4});
    m.addFace({2, 6, 7, 3});
    m.addFace({0, 4, 6, 2});
    m.addFace({1, 3, 7, 5});
    return m;
}

TriangleMesh isoSphere() {
    synth::PhantomOptions options;
    options.dims = {120, 120, 120};
    options.radiusMm = 51;
    auto phantom = synth::sphere(options);
    if (!phantom) {
        std::fprintf(stderr, "bench_subdivision: %s\n", phantom.errorText().c_str());
        std::exit(1);
    }
    volume::IsoOptions iso;
    iso.level = phantom->suggestedLevel;
    iso.normals = false;
    auto mesh = volume::extractIsosurface(phantom->volume, iso);
    if (!mesh) {
        std::fprintf(stderr, "bench_subdivision: %s\n", mesh.errorText().c_str());
        std::exit(1);
    }
    return std::move(*mesh);
}

std::size_t heapInUse() {
    const auto info = mallinfo2();
    return info.uordblks + info.hblkhd;  // small blocks and mmap-ed ones
}

/// The median of @p runs timings of @p work, each after an untimed @p setup.
template <class Setup, class Work>
double medianWithSetup(int runs, Setup setup, Work work) {
    std::vector<double> ms;
    for (int r = 0; r < runs; ++r) {
        auto state = setup();
        const auto t0 = std::chrono::steady_clock::now();
        work(state);
        ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    return bench::median(std::move(ms));
}

void runCase(const char* name, const PolygonMesh& cage, const TriangleMesh* triangles, SubdivisionScheme scheme, int levels, int runs, bool last) {
    SubdivisionOptions options;
    options.levels = levels;
    // Warm up and measure what each result holds.
    std::size_t before = heapInUse();
    auto ours = subdivide(cage, scheme, options);
    if (!ours) {
        std::fprintf(stderr, "bench_subdivision: %s\n", ours.errorText().c_str());
        std::exit(1);
    }
    const std::size_t oursBytes = heapInUse() - before;
    const std::size_t faces = ours->faceCount();
    before = heapInUse();
    FarResult farResult = farSubdivide(cage, scheme, levels);
    const std::size_t farBytes = heapInUse() - before;
    if (std::size_t(farResult.refiner->GetLevel(levels).GetNumFaces()) != faces || farResult.points.size() != ours->vertexCount()) {
        std::fprintf(stderr, "bench_subdivision: %s: Far and ours disagree on the counts\n", name);
        std::exit(1);
    }
    ours = Result<PolygonMesh>(PolygonMesh{});
    farResult = {};

    std::vector<double> oursMs, farMs;
    for (int r = 0; r < runs; ++r) {
        oursMs.push_back(bench::medianMs(1, [&] { auto m = subdivide(cage, scheme, options); }));
        farMs.push_back(bench::medianMs(1, [&] { auto f = farSubdivide(cage, scheme, levels); }));
    }
    const double oursMedian = bench::median(oursMs), farMedian = bench::median(farMs);

    double openMeshMs = 0;
    if (scheme == SubdivisionScheme::CatmullClark) {
        const auto poly = toPolyMesh(cage);
        openMeshMs = medianWithSetup(std::max(1, runs / 2), [&] { return *poly; }, [&](PolyMesh& m) {
            OpenMesh::Subdivider::Uniform::CatmullClarkT<PolyMesh> cc;
            cc.attach(m);
            cc(static_cast<std::size_t>(levels));
            cc.detach();
        });
    } else {
        const Mesh tri = toOpenMesh(*triangles);
        openMeshMs = medianWithSetup(std::max(1, runs / 2), [&] { return tri; }, [&](Mesh& m) {
            OpenMesh::Subdivider::Uniform::LoopT<Mesh> loop;
            loop.attach(m);
            loop(static_cast<std::size_t>(levels));
            loop.detach();
        });
    }
    std::printf("    {\"case\": \"%s\", \"cage_faces\": %zu, \"levels\": %d, \"faces\": %zu,\n", name, cage.faceCount(), levels, faces);
    std::printf("     \"ours_ms\": %.2f, \"far_ms\": %.2f, \"openmesh_ms\": %.2f, \"far_over_ours\": %.2f, \"openmesh_over_ours\": %.2f,\n", oursMedian,
                farMedian, openMeshMs, farMedian / oursMedian, openMeshMs / oursMedian);
    std::printf("     \"ours_bytes_per_face\": %.1f, \"far_bytes_per_face\": %.1f}%s\n", double(oursBytes) / double(faces), double(farBytes) / double(faces),
                last ? "" : ",");
}

void runAdaptiveCase(const char* name, const PolygonMesh& cage, int levels, int regularLevels, int runs) {
    SubdivisionOptions options;
    options.levels = levels;
    const auto adaptive = subdivideAdaptive(cage, options, regularLevels);
    const auto uniform = subdivide(cage, SubdivisionScheme::CatmullClark, options);
    if (!adaptive || !uniform) {
        std::fprintf(stderr, "bench_subdivision: %s: %s\n", name, (adaptive ? uniform : adaptive).errorText().c_str());
        std::exit(1);
    }
    std::vector<double> adaptiveMs, uniformMs;
    for (int r = 0; r < runs; ++r) {
        adaptiveMs.push_back(bench::medianMs(1, [&] { auto m = subdivideAdaptive(cage, options, regularLevels); }));
        uniformMs.push_back(bench::medianMs(1, [&] { auto m = subdivide(cage, SubdivisionScheme::CatmullClark, options); }));
    }
    const double adaptiveMedian = bench::median(adaptiveMs), uniformMedian = bench::median(uniformMs);
    std::printf("    {\"case\": \"%s\", \"cage_faces\": %zu, \"levels\": %d, \"regular_levels\": %d,\n", name, cage.faceCount(), levels, regularLevels);
    std::printf("     \"adaptive_faces\": %zu, \"uniform_faces\": %zu, \"adaptive_ms\": %.2f, \"uniform_ms\": %.2f, \"uniform_over_adaptive\": %.2f}\n",
                adaptive->faceCount(), uniform->faceCount(), adaptiveMedian, uniformMedian, uniformMedian / adaptiveMedian);
}

}  // namespace

int main(int argc, char** argv) {
    const int runs = argc > 1 ? std::max(1, std::atoi(argv[1])) : 7;
    const TriangleMesh sphere = isoSphere();
    const PolygonMesh sphereCage = polygonMeshFromTriangles(sphere);
    std::printf("{\n  \"bench\": \"subdivision\", \"threads\": 1, \"runs\": %d,\n  \"cases\": [\n", runs);
    runCase("cube catmull-clark", cube(), nullptr, SubdivisionScheme::CatmullClark, 7, runs, false);
    runCase("iso sphere catmull-clark", sphereCage, &sphere, SubdivisionScheme::CatmullClark, 3, runs, false);
    runCase("iso sphere loop", sphereCage, &sphere, SubdivisionScheme::Loop, 3, runs, false);
    SubdivisionOptions twice;
    twice.levels = 2;
    runAdaptiveCase("rounded cube adaptive catmull-clark", *subdivide(cube(), SubdivisionScheme::CatmullClark, twice), 6, 2, runs);
    std::printf("  ]\n}\n");
    return 0;
}
