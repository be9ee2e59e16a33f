// The isosurface in pieces for farms (volume/IsoPieces.h): `isolab-cli iso PATH --level L --piece I/N
// -o piece-I.ply` writes piece I of N (I from 0, an MPI rank or array task id), and volume.merge
// (`isolab-cli merge PIECES -o OUT`) stitches the piece files into the mesh one `iso` run makes.
#include "VolumeParameters.h"
#include "isolab/plugin/IO.h"
#include "isolab/volume/IsoPieces.h"

namespace isolab::builtin {

using nlohmann::json;
using namespace isolab::plugin;
namespace fs = std::filesystem;

namespace {
const char* kMergeId = "volume.merge";
}  // namespace

ParameterSpec pieceParameter() {
    return param::text("piece")
        .withLabel("Piece I/N")
        .withHelp("extract only piece I of N (I from 0: an MPI rank or array task id), a slab of cube layers, and write it as a piece "
                  "file (-o .ply) for 'merge'")
        .makeOptional();
}

/// volume.iso with --piece: the piece file of piece I of N (no post-processing: it would not
/// commute with the split).
Result<RunOutput> runIsoPiece(const ParameterValues& values, Context& context, const std::string& owner) {
    using R = Result<RunOutput>;
    auto spec = volume::parsePieceSpec(values.getString("piece"));
    if (!spec) return R::failure({parameterError("piece", spec.errorText(), owner)});
    if (values.getString("method") != "mc33")
        return R::failure({parameterError("piece", "pieces are extracted with --method mc33 (the reference marching cubes is not split)", owner)});
    if (values.getInt("smooth") != 0 || values.getDouble("decimate") != 1.0 || values.getBool("largest"))
        return R::failure({parameterError("piece", "--smooth, --decimate and --largest act on the whole surface: run them after 'merge'", owner)});
    if (values.getBool("add-to-scene")) return R::failure({parameterError("piece", "a piece is not added to the scene: merge the pieces", owner)});
    if (!values.has("output")) return R::failure({parameterError("output", "a piece needs -o PIECE.ply", owner)});
    const fs::path out = values.getString("output");
    if (lowerExtension(out) != ".ply") return R::failure({parameterError("output", "a piece file is a .ply file, not '" + out.filename().string() + "'", owner)});
    auto read = readOptionsOf(values, context, owner);
    if (!read) return R::failureFrom(read);
    volume::IsoOptions iso;
    iso.level = values.getDouble("level");
    iso.normals = values.getBool("normals");
    iso.threads = read->threads;
    iso.budget = read->budget;
    auto progress = progressOf(context);
    iso.progress = [progress](double f) { return progress(f, "extracting"); };
    const auto start = Clock::now();
    auto piece = volume::extractPiece(values.getString("input"), *read, iso, spec->first, spec->second);
    if (!piece) return failed(piece);
    const double extractSeconds = secondsSince(start);
    const auto writeStart = Clock::now();
    if (auto ok = volume::writePieceFile(*piece, out); !ok) return failed(ok);
    std::size_t shared = 0;
    for (uint64_t key : piece->keys) shared += key != volume::kUnsharedVertex;
    const auto& info = piece->info;
    json j{{"piece", {{"index", info.index}, {"count", info.count}}},
           {"layers", {info.extent.firstLayer, info.extent.endLayer}},
           {"dims", {info.dims[0], info.dims[1], info.dims[2]}},
           {"level", info.level},
           {"method", "mc33"},
           {"triangles", piece->mesh.triangleCount()},
           {"vertices", piece->mesh.vertexCount()},
           {"shared_vertices", shared},
           {"output", out.string()},
           {"seconds", {{"extract", extractSeconds}, {"write", secondsSince(writeStart)}}}};
    return reportOutput(context, j);
}

namespace {

Result<RunOutput> runMerge(const ParameterValues& values, Context& context) {
    const fs::path input = values.getString("pieces");
    const auto start = Clock::now();
    auto files = volume::pieceFilesOf({input});
    if (!files) return failed(files);
    context.progress(0.0, "merging");
    auto mesh = volume::mergePieceFiles(*files);
    if (!mesh) return failed(mesh);
    const double mergeSeconds = secondsSince(start);
    auto writeSeconds = writeMeshOutput(*mesh, values, kMergeId);
    if (!writeSeconds) return Result<RunOutput>::failureFrom(writeSeconds);
    json j = meshReportJson(*mesh);
    j["pieces"] = files->size();
    j["seconds"] = {{"merge", mergeSeconds}, {"write", *writeSeconds}};
    if (values.has("output")) j["output"] = values.getString("output");
    return meshOutput(context, j, values, std::move(*mesh), "merged " + input.filename().string(), kMergeId);
}

}  // namespace

std::unique_ptr<Algorithm> mergeAlgorithm() {
    AlgorithmInfo info{kMergeId, "Merge Isosurface Pieces",
                       "Stitches the piece files of 'iso --piece I/N' into the mesh one 'iso' run makes (the same triangles, watertight).",
                       "Volume", "merge", {"pieces"},
                       "PIECES is a folder of piece files (every .ply in it), one piece file, or a quoted pattern such as\n"
                       "'pieces/piece-*.ply'. The pieces must be every piece 0 to N-1 of one extraction: the same volume\n"
                       "(dims and geometry), level and method; a missing, repeated or foreign piece is refused, naming it.\n"
                       "JSON keys: triangles, vertices, area_mm2, volume_mm3, watertight, manifold, components, boundary_edges,\n"
                       "euler_characteristic, centroid_mm, pieces, seconds {merge, write}, output."};
    std::vector<ParameterSpec> parameters{
        // Not "input": the application fills that in with the open volume's file.
        param::path("pieces", PathRole::Input).withLabel("Pieces").withHelp("a folder of piece files, a piece file, or a quoted pattern ('piece-*.ply')"),
        meshOutputParameter(), addToSceneParameter()};
    return makeAlgorithm(std::move(info), std::move(parameters), &runMerge);
}

std::vector<std::string> pieceVerbs() { return {"merge"}; }

}  // namespace isolab::builtin
