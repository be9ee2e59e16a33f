// volume.segment, volume.segment_stats and volume.segment_surfaces: isolab-cli's segment,
// segment-stats and segment-surfaces verbs (and the app's generated panels of them). A label map is
// a uint16 volume of the image's geometry (Segmentation.h); each call applies one tool and writes
// the whole map atomically, so tools compose through files as the app's undo stack composes them.
#include <cmath>
#include <sstream>

#include "VolumeParameters.h"
#include "isolab/builtin/BuiltinAlgorithms.h"
#include "isolab/geom/AtomicFile.h"
#include "isolab/geom/MeshIO.h"
#include "isolab/plugin/Command.h"
#include "isolab/spec/MeshOutput.h"
#include "isolab/volume/DicomSeg.h"
#include "isolab/volume/LabelSurfaces.h"
#include "isolab/volume/Segmentation.h"

namespace isolab::builtin {

using nlohmann::json;
using namespace isolab::plugin;
namespace fs = std::filesystem;

namespace {

const char* kSegmentId = "volume.segment";
const char* kStatsId = "volume.segment_stats";
const char* kSurfacesId = "volume.segment_surfaces";

const std::vector<std::string> kTools{"threshold", "grow",  "confidence", "brush", "erase", "keep-largest",
                                      "remove-small", "open", "close", "fill-between"};

ParameterSpec labelsParameter(bool required) {
    auto p = param::path("labels", PathRole::Input)
                 .withLabel("Label map")
                 .withExtensions({".nii", ".nii.gz", ".nrrd", ".nhdr", ".mha", ".mhd"})
                 .withHelp(required ? "the label map (uint16 or any integer type, the image's geometry)"
                                    : "the label map to edit (default: a new, empty one of the image's geometry)");
    return required ? p : p.makeOptional();
}

ParameterSpec labelParameter() {
    return param::integer("label", 1).withRange(1, 65535).withHelp("the segment's label (1 to 65535)");
}

json statisticsJson(const volume::SegmentStatistics& s) {
    auto number = [](double x) { return std::isfinite(x) ? json(x) : json(nullptr); };
    return {{"label", s.label},
            {"voxels", s.voxels},
            {"volume_mm3", s.volumeMm3},
            {"volume_ml", s.volumeMl()},
            {"mean", number(s.mean)},
            {"min", number(s.min)},
            {"max", number(s.max)},
            {"stddev", number(s.stddev)},
            {"centroid_mm", {s.centroidMm.x, s.centroidMm.y, s.centroidMm.z}},
            {"first_voxel", s.firstVoxel},
            {"last_voxel", s.lastVoxel}};
}

/// The image and its label map (read, or a new one), under the run's budget.
struct Loaded {
    volume::Volume image, labels;
};

Result<Loaded> loadImageAndLabels(const ParameterValues& values, Context& context, const std::string& owner) {
    auto options = readOptionsOf(values, context, owner);
    if (!options) return Result<Loaded>::failureFrom(options);
    auto image = volume::readVolume(values.getString("input"), *options);
    if (!image) return Result<Loaded>::failureFrom(image);
    Loaded out{std::move(image->volume), {}};
    if (values.has("labels")) {
        const fs::path path = values.getString("labels");
        auto labels = volume::readLabelMap(path, out.image, options->budget);
        if (!labels) return Result<Loaded>::failureFrom(labels);
        out.labels = std::move(*labels);
    } else {
        auto labels = volume::makeLabelMap(out.image, options->budget);
        if (!labels) return Result<Loaded>::failureFrom(labels);
        out.labels = std::move(*labels);
    }
    return out;
}

Diagnostic missing(const std::string& name, const std::string& tool) {
    return parameterError(name, "is needed by --tool " + tool, kSegmentId);
}

/// The seed voxel of --seed (patient mm).
Result<volume::Voxel> seedOf(const ParameterValues& values, const volume::Volume& image, const std::string& tool) {
    if (!values.has("seed")) return Result<volume::Voxel>::failure({missing("seed", tool)});
    const Vec3 s = values.getVec3("seed");
    auto voxel = volume::nearestVoxel(image, {s[0], s[1], s[2]});
    if (!voxel) {
        std::ostringstream text;
        text << "the seed (" << s[0] << ", " << s[1] << ", " << s[2] << ") mm lies outside the volume";
        return Result<volume::Voxel>::failure({parameterError("seed", text.str(), kSegmentId)});
    }
    return *voxel;
}

Result<RunOutput> runSegment(const ParameterValues& values, Context& context) {
    const std::string tool = values.getString("tool");
    const auto label = static_cast<volume::Label>(values.getInt("label"));
    const auto overwrite = values.getString("overwrite") == "background" ? volume::Overwrite::Background : volume::Overwrite::All;
    const bool needsRange = tool == "threshold" || tool == "grow";
    for (const char* name : {"lower", "upper"})
        if (needsRange && !values.has(name)) return Result<RunOutput>::failure({missing(name, tool)});
    auto loaded = loadImageAndLabels(values, context, kSegmentId);
    if (!loaded) return failed(loaded);
    volume::Volume& labels = loaded->labels;
    const volume::Volume& image = loaded->image;
    context.progress(0.3, tool.c_str());
    int64_t changed = 0;
    if (tool == "threshold") {
        changed = volume::thresholdInto(image, labels, values.getDouble("lower"), values.getDouble("upper"), label, overwrite);
    } else if (tool == "grow" || tool == "confidence") {
        auto seed = seedOf(values, image, tool);
        if (!seed) return Result<RunOutput>::failureFrom(seed);
        Result<int64_t> grown =
            tool == "grow"
                ? volume::growConnectedThreshold(image, labels, {*seed}, values.getDouble("lower"), values.getDouble("upper"), label, overwrite)
                : volume::growConfidenceConnected(image, labels, {*seed},
                                                  {values.getDouble("multiplier"), static_cast<int>(values.getInt("iterations")),
                                                   static_cast<int>(values.getInt("neighbourhood"))},
                                                  label, overwrite);
        if (!grown) return failed(grown);
        changed = *grown;
    } else if (tool == "brush" || tool == "erase") {
        if (!values.has("centre")) return Result<RunOutput>::failure({missing("centre", tool)});
        const Vec3 c = values.getVec3("centre");
        volume::Brush brush{{c[0], c[1], c[2]}, values.getDouble("radius"), std::nullopt};
        if (values.has("plane-normal")) {
            const Vec3 n = values.getVec3("plane-normal");
            const geom::Vec3d normal{n[0], n[1], n[2]};
            if (geom::norm(normal) < 1e-9)
                return Result<RunOutput>::failure({parameterError("plane-normal", "the plane's normal is zero", kSegmentId)});
            brush.planeNormal = geom::normalized(normal);
        }
        changed = tool == "brush" ? volume::paint(labels, brush, label, overwrite) : volume::paint(labels, brush, 0, overwrite, label);
    } else if (tool == "keep-largest") {
        changed = volume::keepLargestIsland(labels, label);
    } else if (tool == "remove-small") {
        changed = volume::removeSmallIslands(labels, label, values.getInt("min-voxels"));
    } else if (tool == "open") {
        changed = volume::openLabel(labels, label, values.getDouble("radius"));
    } else if (tool == "close") {
        changed = volume::closeLabel(labels, label, values.getDouble("radius"));
    } else if (tool == "fill-between") {
        changed = volume::fillBetweenSlices(labels, label);
    }
    context.progress(0.8, "writing");
    const fs::path out = values.getString("output");
    bool unitGrid = false;
    if (auto ok = volume::writeLabelMap(labels, out, &unitGrid); !ok) return failed(ok);
    const auto stats = volume::segmentStatistics(image, labels, label);
    json present = json::array();
    for (auto l : volume::labelsPresent(labels)) present.push_back(l);
    json j{{"tool", tool},
           {"label", label},
           {"changed_voxels", changed},
           {"segment", stats.empty() ? json(nullptr) : statisticsJson(stats[0])},
           {"labels_present", present},
           {"output", out.string()},
           {"warnings", json::array()}};
    if (unitGrid)
        j["warnings"].push_back("the image's slices are uneven (gaps), which " + out.extension().string() +
                                " cannot hold: the label map is written on the voxel grid (unit spacing) and takes the image's "
                                "geometry when read with it (--labels); segment-export writes a DICOM SEG with every slice's position");
    return reportOutput(context, j);
}

std::unique_ptr<Algorithm> segmentAlgorithm() {
    AlgorithmInfo info{kSegmentId, "Segment", "Applies one segmentation tool to a label map of a volume and writes the label map.",
                       "Segmentation", "segment", {"input"},
                       "Tools: threshold (--lower, --upper), grow (connected threshold from --seed within --lower..--upper),\n"
                       "confidence (confidence connected from --seed: --multiplier, --iterations, --neighbourhood), brush and\n"
                       "erase (a ball of --radius mm at --centre; with --plane-normal a disc of one slice), keep-largest,\n"
                       "remove-small (--min-voxels), open and close (a ball of --radius mm), fill-between (shape-based\n"
                       "interpolation of the slices between drawn ones). Positions are patient LPS mm. The label map is the\n"
                       "image's geometry, uint16, written as NIfTI, NRRD or MetaImage by extension (a gapped series' map on the\n"
                       "voxel grid, with a warning: it takes the image's geometry when read with it).\n"
                       "JSON keys: tool, label, changed_voxels, segment {label, voxels, volume_mm3, volume_ml, mean, min, max,\n"
                       "stddev, centroid_mm, first_voxel, last_voxel}, labels_present, output, warnings."};
    std::vector<ParameterSpec> own{
        labelsParameter(false),
        param::path("output", PathRole::Output)
            .withShortName('o')
            .withExtensions({".nii", ".nii.gz", ".nrrd", ".nhdr", ".mha", ".mhd"})
            .withHelp("the label map to write"),
        param::choice("tool", kTools, "threshold").withHelp("the segmentation tool"),
        labelParameter(),
        param::real("lower").withHelp("threshold and grow: the lowest intensity included").makeOptional(),
        param::real("upper").withHelp("threshold and grow: the highest intensity included").makeOptional(),
        param::vec3("seed").withUnits("mm").withHelp("grow and confidence: the seed point, LPS mm").makeOptional(),
        param::vec3("centre").withUnits("mm").withHelp("brush and erase: the brush's centre, LPS mm").makeOptional(),
        param::real("radius", 5.0).withRange(0, 1000).withUnits("mm").withHelp("brush, erase, open and close: the ball's radius"),
        param::vec3("plane-normal").withHelp("brush and erase: paint a disc of one slice with this normal (a slice view's)").makeOptional(),
        param::integer("min-voxels", 100).withRange(1, std::numeric_limits<int32_t>::max()).withHelp("remove-small: the smallest island kept"),
        param::real("multiplier", 2.5).withRange(0.01, 100).withHelp("confidence: the interval's half-width in standard deviations"),
        param::integer("iterations", 4).withRange(0, 100).withHelp("confidence: re-estimations of the interval"),
        param::integer("neighbourhood", 2).withRange(0, 10).withHelp("confidence: the seed's neighbourhood radius, voxels"),
        param::choice("overwrite", {"all", "background"}, "all").withHelp("all: the tool relabels other segments too; background: only unlabelled voxels")};
    return makeAlgorithm(std::move(info), concat({{volumeInputParameter()}, own, volumeChoiceParameters(), resourceParameters()}),
                         &runSegment);
}

// --- statistics ------------------------------------------------------------------------------------

Result<RunOutput> runStats(const ParameterValues& values, Context& context) {
    auto loaded = loadImageAndLabels(values, context, kStatsId);
    if (!loaded) return failed(loaded);
    std::optional<volume::Label> only;
    if (values.has("label")) only = static_cast<volume::Label>(values.getInt("label"));
    json segments = json::array();
    for (const auto& s : volume::segmentStatistics(loaded->image, loaded->labels, only)) segments.push_back(statisticsJson(s));
    json j{{"segments", segments}};
    if (values.has("output")) {
        if (auto ok = writeJsonFile(j, values.getString("output")); !ok) return Result<RunOutput>::failureFrom(ok);
    }
    return reportOutput(context, j);
}

std::unique_ptr<Algorithm> statsAlgorithm() {
    AlgorithmInfo info{kStatsId, "Segment Statistics",
                       "Measures every segment of a label map: voxels, volume (ml, from the true geometry) and intensities.",
                       "Segmentation", "segment-stats", {"input"},
                       "Each voxel's volume is that of its cell in the true geometry (tilted and gapped series measure right).\n"
                       "JSON keys: segments [{label, voxels, volume_mm3, volume_ml, mean, min, max, stddev, centroid_mm,\n"
                       "first_voxel, last_voxel}]."};
    std::vector<ParameterSpec> own{labelsParameter(true),
                                   param::integer("label").withRange(1, 65535).withHelp("only this segment (default: all)").makeOptional(),
                                   param::path("output", PathRole::Output)
                                       .withShortName('o')
                                       .withExtensions({".json"})
                                       .withHelp("also write the report to this file")
                                       .makeOptional()};
    return makeAlgorithm(std::move(info), concat({{volumeInputParameter()}, own, volumeChoiceParameters(), resourceParameters()}),
                         &runStats);
}

// --- surfaces --------------------------------------------------------------------------------------

/// "out.ply" for label 3 of several: "out-3.ply" (the extension kept, ".nii.gz"-style double ones too).
fs::path labelPath(const fs::path& output, volume::Label label) {
    const std::string name = output.filename().string();
    const auto dot = name.find('.');
    const std::string stem = dot == std::string::npos ? name : name.substr(0, dot);
    const std::string ext = dot == std::string::npos ? "" : name.substr(dot);
    return output.parent_path() / (stem + "-" + std::to_string(label) + ext);
}

Result<RunOutput> runSurfaces(const ParameterValues& values, Context& context) {
    auto options = readOptionsOf(values, context, kSurfacesId);
    if (!options) return Result<RunOutput>::failureFrom(options);
    const fs::path labelsPath = values.getString("input");
    auto read = volume::readVolume(labelsPath, *options);
    if (!read) return failed(read);
    Result<volume::Volume> labels = Result<volume::Volume>::failure("no label map");
    if (values.has("image")) {
        // The image's geometry (a gapped series' map is stored on the voxel grid).
        auto image = volume::readVolume(values.getString("image"), *options);
        if (!image) return failed(image);
        labels = volume::readLabelMap(labelsPath, image->volume, options->budget);
        if (!labels) return failed(labels);
    } else {
        labels = volume::asLabelMap(read->volume, read->volume, options->budget);
        if (!labels) return Result<RunOutput>::failure(labelsPath.string() + ": " + labels.errorText());
    }
    volume::LabelSurfaceOptions surfaceOptions;
    if (values.has("label")) surfaceOptions.labels = {static_cast<volume::Label>(values.getInt("label"))};
    surfaceOptions.smoothingIterations = static_cast<int>(values.getInt("smooth"));
    surfaceOptions.progress = [&context](double f) { return context.progress(f, "segment surfaces"); };
    auto surfaces = volume::labelSurfaces(*labels, surfaceOptions, options->budget);
    if (!surfaces) return failed(surfaces);
    if (surfaces->empty()) return Result<RunOutput>::failure(labelsPath.string() + ": no segment to mesh (the label map is empty)");
    if (values.has("output")) {
        const fs::path out = values.getString("output");
        if (auto format = geom::meshFormatFromPath(out); !format)
            return Result<RunOutput>::failure({parameterError("output", format.errorText(), kSurfacesId)});
    }
    json segments = json::array();
    auto macro = std::make_unique<MacroCommand>("Add segment surfaces");
    const bool one = surfaces->size() == 1;
    for (auto& s : *surfaces) {
        json j = meshReportJson(s.mesh);
        j["label"] = s.label;
        if (values.has("output")) {
            const fs::path out = values.getString("output");
            const fs::path path = one ? out : labelPath(out, s.label);
            if (auto ok = geom::writeMesh(s.mesh, path); !ok) return Result<RunOutput>::failure(ok.errorText());
            j["output"] = path.string();
        }
        segments.push_back(j);
        if (values.getBool("add-to-scene"))
            macro->add(spec::addMeshNode(std::move(s.mesh), "segment " + std::to_string(s.label), kSurfacesId));
    }
    context.setReportJson(json{{"segments", segments}, {"smooth", surfaceOptions.smoothingIterations}}.dump());
    RunOutput out;
    if (values.getBool("add-to-scene")) out.command = std::move(macro);
    return out;
}

std::unique_ptr<Algorithm> surfacesAlgorithm() {
    AlgorithmInfo info{kSurfacesId, "Segment Surfaces",
                       "Meshes the segments of a label map so that neighbouring segments share their boundary exactly.",
                       "Segmentation", "segment-surfaces", {"input"},
                       "Multi-label surface nets (the dual of marching cubes): each segment's mesh is closed and oriented\n"
                       "outward, and the faces between two segments are the same triangles in both. --smooth 0 gives the\n"
                       "exact voxel boundaries (each encloses its segment's volume); smoothing (Taubin) moves no vertex more\n"
                       "than half a voxel. With several segments, -o out.ply writes out-LABEL.ply for each.\n"
                       "JSON keys: segments [{label, output, triangles, vertices, area_mm2, volume_mm3, watertight, manifold,\n"
                       "components, boundary_edges, euler_characteristic, centroid_mm}], smooth."};
    std::vector<ParameterSpec> own{
        param::integer("label").withRange(1, 65535).withHelp("only this segment (default: every segment)").makeOptional(),
        param::path("output", PathRole::Output)
            .withShortName('o')
            .withExtensions({".ply", ".stl", ".obj", ".off"})
            .withHelp("the mesh file (several segments: one file each, the label appended to the name)")
            .makeOptional(),
        param::integer("smooth", 10).withRange(0, 1000).withHelp("smoothing iterations (0: the voxel boundaries)"),
        param::path("image", PathRole::Input)
            .withHelp("the image the map belongs to: its geometry is used (needed for a gapped series' map)")
            .makeOptional(),
        addToSceneParameter()};
    ParameterSpec input = param::path("input", PathRole::Input)
                              .withLabel("Label map")
                              .withHelp("the label map: .nii, .nii.gz, .nrrd, .nhdr, .mha, .mhd (integer labels)");
    return makeAlgorithm(std::move(info), concat({{input}, own, volumeChoiceParameters(), resourceParameters()}), &runSurfaces);
}

// --- DICOM SEG -------------------------------------------------------------------------------------

const char* kExportId = "volume.segment_export";

Result<RunOutput> runExport(const ParameterValues& values, Context& context) {
    auto loaded = loadImageAndLabels(values, context, kExportId);
    if (!loaded) return failed(loaded);
    volume::DicomSegOptions options;
    options.anonymise = values.getBool("anonymise");
    options.seriesDescription = values.getString("description");
    const fs::path out = values.getString("output");
    context.progress(0.5, "DICOM SEG");
    if (auto ok = volume::writeDicomSeg(loaded->labels, loaded->image, out, options); !ok) return failed(ok);
    json segments = json::array();
    for (const auto& s : volume::segmentStatistics(loaded->image, loaded->labels)) segments.push_back(statisticsJson(s));
    return reportOutput(context, json{{"output", out.string()}, {"anonymised", options.anonymise}, {"segments", segments}});
}

std::unique_ptr<Algorithm> exportAlgorithm() {
    AlgorithmInfo info{kExportId, "Export DICOM SEG", "Writes a label map as a DICOM Segmentation of its image (binary SEG, one segment per label).",
                       "Segmentation", "segment-export", {"input"},
                       "Each frame carries its own ImagePositionPatient, so tilted and gapped series keep their geometry. The\n"
                       "image's patient, study and frame of reference are kept, or with --anonymise replaced (patient name\n"
                       "\"Anonymous\", a new ID and study; the frame of reference kept).\n"
                       "JSON keys: output, anonymised, segments [{label, voxels, volume_mm3, volume_ml, ...}]."};
    std::vector<ParameterSpec> own{
        labelsParameter(true),
        param::path("output", PathRole::Output).withShortName('o').withExtensions({".dcm"}).withHelp("the DICOM SEG file to write"),
        param::boolean("anonymise", false).withHelp("replace the patient's name and ID and the study (derived series for sharing)"),
        param::text("description", std::string("Segmentation")).withHelp("the SeriesDescription")};
    return makeAlgorithm(std::move(info), concat({{volumeInputParameter()}, own, volumeChoiceParameters(), resourceParameters()}),
                         &runExport);
}

}  // namespace

void registerSegmentationAlgorithms(Registrar& registrar) {
    registrar.addAlgorithm(segmentAlgorithm());
    registrar.addAlgorithm(statsAlgorithm());
    registrar.addAlgorithm(surfacesAlgorithm());
    registrar.addAlgorithm(exportAlgorithm());
}

std::vector<std::string> segmentationVerbs() { return {"segment", "segment-stats", "segment-surfaces", "segment-export"}; }

}  // namespace isolab::builtin
