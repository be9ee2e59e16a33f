// DICOM series from a folder (DESIGN.md, "Coordinates and geometry").
//
// Reading is two passes over the files: headers only (up to PixelData) in parallel
// (dicom/DicomObject.cpp), then, once the series is chosen, its frames checked, ordered along the
// slice normal and the buffer fits the budget, the pixel data in parallel straight into the volume
// buffer with the rescale applied (dicom/DicomPixels.cpp; colour: dicom/DicomColour.cpp). Which
// frames make the volume, and in which order, is dicom/DicomSeriesPlan.cpp. A series is the frames of all its files:
// one frame per file for classic series, many for enhanced CT/MR and RT dose. Objects without a
// position in the patient open as 2-D images, marked as such in the geometry report.

#include "io/DicomSeries.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <system_error>
#include <type_traits>
#include <utility>
#include <vector>

#include "io/dicom/DicomColour.h"
#include "io/dicom/DicomObject.h"
#include "io/dicom/DicomPixelValues.h"
#include "io/dicom/DicomPixels.h"
#include "io/dicom/DicomSeriesPlan.h"
#include "io/dicom/DicomText.h"
#include "isolab/geom/Parallel.h"
#include "isolab/volume/GeometryReport.h"

namespace isolab::volume {

namespace {

namespace fs = std::filesystem;
using namespace dicom_pixels;  // StoredType, outputTypeFor, convertStored (io/dicom/DicomPixelValues.h)
using dicom::DicomObject;
using dicom::fileName;
using dicom::Frame;
using dicom::kNoSlice;
using dicom::planSeries;
using dicom::SeriesPlan;
using dicom::FrameGeometry;
using dicom::formatDecimal;
using dicom::formatDecimals;
using dicom::formatDims;
using dicom::ObjectKind;
using geom::cross;
using geom::dot;
using geom::norm;
using geom::normalized;

// ---------------------------------------------------------------------------------------------
// Parallel loop (geom::parallelFor, oneTBB): the calling thread works too and is the only one
// that reports progress, so a ProgressFn never needs to be thread-safe.

int threadCount(int requested, int64_t items) {
    const int64_t n = std::clamp<int64_t>(geom::workerCount(requested), 1, std::max<int64_t>(items, 1));
    return static_cast<int>(std::min<int64_t>(n, 256));
}

/// Runs work(i) for every i in [0, count), an object a task; work returns false to stop the loop.
/// @return false when work or progress stopped it.
template <class Work>
bool parallelFor(int64_t count, int threads, Work&& work, const ProgressFn& progress, const char* stage, double from, double to) {
    geom::ParallelOptions parallel;
    parallel.threads = threads;
    if (progress) parallel.progress = [&](double f) { return progress(from + (to - from) * f, stage); };
    return geom::parallelFor(count, [&](int64_t begin, int64_t end) {
        for (int64_t i = begin; i < end; ++i)
            if (!work(i)) return false;
        return true;
    }, parallel);
}

// ---------------------------------------------------------------------------------------------
// The folder: every file's header, grouped into series.

struct FolderScan {
    std::vector<DicomObject> objects;  ///< every DICOM file, sorted by file name
    int64_t notDicom = 0;              ///< regular files that are not DICOM
};

Result<FolderScan> scanFolder(const fs::path& folder, const ReadOptions& options, double progressTo) {
    std::error_code ec;
    if (!fs::is_directory(folder, ec)) return Result<FolderScan>::failure("not a folder", folder.string());
    std::vector<fs::path> files;
    for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
        std::error_code typeError;
        if (it->is_regular_file(typeError)) files.push_back(it->path());
    }
    if (ec) return Result<FolderScan>::failure("cannot list the folder: " + ec.message(), folder.string());
    std::sort(files.begin(), files.end());

    dicom::initialiseGdcm();
    std::vector<DicomObject> objects(files.size());
    const auto count = static_cast<int64_t>(files.size());
    const bool finished = parallelFor(
        count, threadCount(options.threads, count),
        [&](int64_t i) {
            const auto n = static_cast<std::size_t>(i);
            objects[n] = dicom::readDicomObject(files[n]);  // never throws
            return true;
        },
        options.progress, "scanning", 0.0, progressTo);
    if (!finished) return Result<FolderScan>::failure("cancelled", folder.string());

    FolderScan scan;
    for (auto& o : objects) {
        if (o.kind == ObjectKind::NotDicom)
            ++scan.notDicom;
        else
            scan.objects.push_back(std::move(o));
    }
    if (scan.objects.empty()) {
        std::string message = "no DICOM images found";
        if (scan.notDicom) message += " (" + std::to_string(scan.notDicom) + (scan.notDicom == 1 ? " file that is" : " files that are") + " not DICOM)";
        return Result<FolderScan>::failure(message, folder.string());
    }
    return scan;
}

/// Groups a scan into series (images by SeriesInstanceUID; other objects by kind and UID), checks
/// each, most slices first among those that open.
struct FolderContents {
    std::vector<DicomSeriesInfo> series;
    std::map<std::string, std::vector<const DicomObject*>> imagesByUid;
};

FolderContents describeFolder(const FolderScan& scan) {
    FolderContents contents;
    std::map<std::pair<std::string, std::string>, DicomSeriesInfo> others;  // (kind, uid)
    for (const auto& o : scan.objects) {
        if (o.isImage()) {
            contents.imagesByUid[o.seriesUid].push_back(&o);
            continue;
        }
        auto [it, inserted] = others.try_emplace({dicom::objectKindName(o.kind), o.seriesUid});
        DicomSeriesInfo& info = it->second;
        if (inserted) {
            info.uid = o.seriesUid;
            info.description = o.seriesDescription;
            info.modality = o.modality;
            info.kind = dicom::objectKindName(o.kind);
            info.openable = false;
            info.reason = fileName(o) + ": " + o.unusable;
            info.placed = false;
        }
        ++info.files;
    }
    for (const auto& [uid, objects] : contents.imagesByUid) {
        DicomSeriesInfo info;
        const DicomObject& first = *objects.front();
        info.uid = uid;
        info.description = first.seriesDescription;
        info.modality = first.modality;
        info.rows = first.rows;
        info.columns = first.columns;
        info.files = static_cast<int64_t>(objects.size());
        info.kind = dicom::objectKindName(first.kind);
        for (const DicomObject* o : objects) info.slices += o->frames;
        auto plan = planSeries(objects);
        info.openable = plan.ok();
        if (!plan) {
            const auto& d = plan.diagnostics().front();
            info.reason = (d.location.empty() ? std::string() : fs::path(d.location).filename().string() + ": ") + d.message;
        } else {
            info.placed = plan->placed;
            info.volumes = plan->phases;
        }
        contents.series.push_back(std::move(info));
    }
    std::stable_sort(contents.series.begin(), contents.series.end(), [](const auto& a, const auto& b) {
        if (a.openable != b.openable) return a.openable;
        return a.slices > b.slices;
    });
    for (auto& [key, info] : others) contents.series.push_back(std::move(info));
    return contents;
}

/// Which slice each (object, frame) of the plan goes to (kNoSlice: another phase's frame).
std::vector<std::vector<std::size_t>> slicesOfFrames(const SeriesPlan& plan) {
    std::vector<std::vector<std::size_t>> sliceOf(plan.objects.size());
    for (std::size_t n = 0; n < plan.objects.size(); ++n) sliceOf[n].assign(static_cast<std::size_t>(plan.objects[n]->frames), kNoSlice);
    for (std::size_t k = 0; k < plan.frames.size(); ++k) sliceOf[plan.frames[k].object][static_cast<std::size_t>(plan.frames[k].index)] = k;
    return sliceOf;
}

/// The decoders' notes of every object, each once, in order.
void appendDistinct(const std::vector<std::vector<std::string>>& notes, std::vector<std::string>& out) {
    std::set<std::string> seen;
    for (const auto& list : notes)
        for (const auto& note : list)
            if (seen.insert(note).second) out.push_back(note);
}

/// Reads every object's frames into their slices of the volume. Sets doesNotFit when an integer
/// output type cannot hold some rescaled value (the caller then reads again as float).
Status readPixels(const fs::path& folder, const SeriesPlan& plan, StoredType stored, Volume& volume, const ReadOptions& options,
                  bool& doesNotFit, std::vector<std::string>& warnings) {
    const auto pixels = static_cast<std::size_t>(volume.dims()[0] * volume.dims()[1]);
    const auto sliceOf = slicesOfFrames(plan);

    const auto count = static_cast<int64_t>(plan.objects.size());
    std::vector<std::string> errors(plan.objects.size());
    std::vector<std::vector<std::string>> notes(plan.objects.size());
    std::atomic<bool> overflow{false};
    const bool finished = volume.visitMutable([&](auto* data) {
        using O = std::remove_pointer_t<decltype(data)>;
        return parallelFor(
            count, threadCount(options.threads, count),
            [&](int64_t i) {
                const auto n = static_cast<std::size_t>(i);
                const DicomObject& o = *plan.objects[n];
                const std::size_t frameBytes = pixels * storedBytes(stored);
                const std::size_t bytes = frameBytes * static_cast<std::size_t>(o.frames);
                // One frame of the same width decodes straight into its slice.
                const bool inPlace = o.frames == 1 && std::is_integral_v<O> && sizeof(O) == storedBytes(stored);
                std::vector<char> scratch;
                char* target = nullptr;
                try {
                    if (inPlace) {
                        target = reinterpret_cast<char*>(data + sliceOf[n][0] * pixels);
                    } else {
                        scratch.resize(bytes);
                        target = scratch.data();
                    }
                    if (auto ok = dicom::decodeStoredFrames(o, target, bytes, notes[n]); !ok) {
                        errors[n] = ok.errorText();
                        return false;
                    }
                } catch (const std::exception& e) {
                    errors[n] = o.path.string() + ": cannot read the pixel data: " + e.what();
                    return false;
                }
                for (int64_t k = 0; k < o.frames; ++k) {
                    const std::size_t slice = sliceOf[n][static_cast<std::size_t>(k)];
                    if (slice == kNoSlice) continue;  // another phase's frame
                    const FrameGeometry& g = plan.frames[slice].geometry;
                    O* destination = data + slice * pixels;
                    const char* source = target + static_cast<std::size_t>(k) * frameBytes;
                    const bool sameType = inPlace && (std::is_signed_v<O> == (o.pixelRepresentation == 1)) && g.slope == 1.0 && g.intercept == 0.0;
                    if (sameType) continue;
                    if (!convertStored(stored, source, destination, pixels, g.slope, g.intercept)) {
                        overflow = true;
                        return false;
                    }
                }
                return true;
            },
            options.progress, "reading", 0.3, 1.0);
    });
    for (std::size_t n = 0; n < errors.size(); ++n) {
        if (!errors[n].empty()) {
            // errorText() already names the file ("path: message").
            Status failed = Status::failure(errors[n]);
            return failed;
        }
    }
    doesNotFit = overflow;
    if (!finished && !overflow) return Status::failure("cancelled", folder.string());
    appendDistinct(notes, warnings);
    return Ok{};
}

/// A colour series: red, green and blue planes and the luminance as the scalar volume (all
/// uint8), checked against the budget first.
Result<Volume> readColourSeries(const fs::path& folder, const SeriesPlan& plan, const ReadOptions& options) {
    using R = Result<Volume>;
    const DicomObject& first = *plan.objects.front();
    const Dims dims{first.columns, first.rows, static_cast<int64_t>(plan.frames.size())};
    const auto voxels = static_cast<uint64_t>(dims[0]) * static_cast<uint64_t>(dims[1]) * static_cast<uint64_t>(dims[2]);
    uint64_t scratch = 0;
    for (const DicomObject* o : plan.objects) scratch = std::max(scratch, static_cast<uint64_t>(o->frames) * static_cast<uint64_t>(o->frameBytes()));
    const std::string what = "colour image " + std::to_string(dims[0]) + "x" + std::to_string(dims[1]) + "x" + std::to_string(dims[2]) +
                             " (R, G, B and luminance, + a decoding buffer)";
    const int threads = threadCount(options.threads, static_cast<int64_t>(plan.objects.size()));
    if (auto fits = options.budget.check(4 * voxels + scratch * static_cast<uint64_t>(threads), 1, what); !fits)
        return R::failure(fits.errorText(), folder.string());
    auto luminance = Volume::allocate(dims, ScalarType::UInt8, options.budget);
    if (!luminance) return R::failure(luminance.errorText(), folder.string());
    auto channels = std::make_shared<ColourChannels>();
    for (auto& channel : channels->rgb) {
        auto allocated = Volume::allocate(dims, ScalarType::UInt8, options.budget);
        if (!allocated) return R::failure(allocated.errorText(), folder.string());
        channel = std::move(*allocated);
    }
    channels->photometric = first.photometric;
    channels->storedBits = static_cast<int>(first.photometric == "PALETTE COLOR" && first.palette ? first.palette->bits : first.bitsStored);
    const dicom::ColourPlanes planes{channels->rgb[0].dataAs<uint8_t>(), channels->rgb[1].dataAs<uint8_t>(), channels->rgb[2].dataAs<uint8_t>(),
                                     luminance->dataAs<uint8_t>()};

    const auto sliceOf = slicesOfFrames(plan);
    std::vector<std::string> errors(plan.objects.size());
    std::vector<std::vector<std::string>> notes(plan.objects.size());
    const auto pixels = static_cast<std::size_t>(dims[0] * dims[1]);
    const bool finished = parallelFor(
        static_cast<int64_t>(plan.objects.size()), threads,
        [&](int64_t i) {
            const auto n = static_cast<std::size_t>(i);
            try {
                if (auto ok = dicom::readColourObject(*plan.objects[n], sliceOf[n], planes, pixels, notes[n]); !ok) {
                    errors[n] = ok.errorText();
                    return false;
                }
            } catch (const std::exception& e) {
                errors[n] = plan.objects[n]->path.string() + ": cannot read the pixel data: " + e.what();
                return false;
            }
            return true;
        },
        options.progress, "reading", 0.3, 1.0);
    for (const auto& e : errors)
        if (!e.empty()) return R::failure(e);
    if (!finished) return R::failure("cancelled", folder.string());
    Volume volume = std::move(*luminance);
    appendDistinct(notes, volume.report.warnings);
    volume.report.warnings.push_back("colour image (" + first.photometric +
                                     (channels->storedBits > 8 ? ", " + std::to_string(channels->storedBits) + "-bit samples shown by their top 8 bits" : "") +
                                     "): shown in colour; the scalar values are its luminance 0.299 R + 0.587 G + 0.114 B (0-255)");
    volume.colour = std::move(channels);
    return volume;
}

/// Patient geometry from the sorted frames (VolumeGeometry.h): affine when the steps are equal
/// (tilted or not), else the exact per-slice positions. Unplaced images keep their pixel grid.
void setGeometry(Volume& volume, const SeriesPlan& plan) {
    const FrameGeometry& first = plan.frames.front().geometry;
    VolumeGeometry& g = volume.geometry;
    // PixelSpacing is [between rows (along the column direction), between columns (along the row direction)].
    g.spacingMm[0] = first.pixelSpacing[1];
    g.spacingMm[1] = first.pixelSpacing[0];
    g.slicePositionsMm.clear();
    if (!plan.placed) {
        g.spacingMm[2] = 1.0;
        g.originMm = {0, 0, 0};
        g.direction = Mat3d::fromColumns({1, 0, 0}, {0, 1, 0}, {0, 0, 1});
        volume.report = GeometryReport{};
        volume.report.placedInPatientSpace = false;
        volume.report.nominalSliceSpacingMm = 1.0;
        volume.report.orientationSource = "none (not placed in patient space)";
        return;
    }
    g.originMm = first.position;

    std::vector<Vec3d> positions;
    positions.reserve(plan.frames.size());
    for (const auto& f : plan.frames) positions.push_back(f.geometry.position);
    volume.report = analyseSlicePositions(positions, plan.normal);
    volume.report.orientationSource = "ImageOrientationPatient";

    const std::size_t n = plan.frames.size();
    if (n == 1) {
        g.spacingMm[2] = first.sliceThickness && *first.sliceThickness > 0 ? *first.sliceThickness : 1.0;
        g.direction = Mat3d::fromColumns(first.rowDirection, first.columnDirection, plan.normal);
        return;
    }
    const Vec3d span = positions.back() - positions.front();
    const double length = norm(span);
    const Vec3d sliceDirection = span / length;
    const Vec3d meanStep = span / static_cast<double>(n - 1);
    const double tolerance = 1e-3 * norm(meanStep);
    bool equalSteps = true;
    for (std::size_t k = 0; k + 1 < n && equalSteps; ++k) equalSteps = norm((positions[k + 1] - positions[k]) - meanStep) <= tolerance;

    g.direction = Mat3d::fromColumns(first.rowDirection, first.columnDirection, sliceDirection);
    if (equalSteps) {
        g.spacingMm[2] = length / static_cast<double>(n - 1);
    } else {
        g.slicePositionsMm = positions;
        const double cosine = dot(sliceDirection, plan.normal);
        const double nominal = volume.report.nominalSliceSpacingMm;
        g.spacingMm[2] = (nominal > 0 && cosine > 1e-6) ? nominal / cosine : length / static_cast<double>(n - 1);
    }
}

void setMetadataAndWarnings(Volume& volume, const SeriesPlan& plan, const FolderScan& scan, const std::string& selected,
                            const std::vector<std::string>& decodeNotes) {
    const DicomObject& first = *plan.objects.front();
    const FrameGeometry& geometry = plan.frames.front().geometry;
    volume.metadata = first.metadata;
    if (first.kind == ObjectKind::RtDose) {
        volume.metadata["DoseUnits"] = first.doseUnits.empty() ? "GY" : first.doseUnits;
        volume.metadata["ObjectKind"] = "RT dose";
    } else if (first.kind == ObjectKind::MultiFrameImage) {
        volume.metadata["ObjectKind"] = "multi-frame image";
    }
    if (!first.sopClassName.empty()) volume.metadata["SOPClass"] = first.sopClassName;
    auto& warnings = volume.report.warnings;
    if (!plan.placed)
        warnings.push_back("not placed in patient space: " + std::string(first.frames > 1 ? "the frames have" : "the image has") +
                           " no ImagePositionPatient/ImageOrientationPatient (" +
                           (first.modality.empty() ? std::string("2-D image") : first.modality + " image") +
                           "); shown as a 2-D image, 3-D operations are unavailable");
    for (const auto& w : plan.warnings) warnings.push_back(w);
    std::set<std::string> seen;
    for (const DicomObject* o : plan.objects)
        for (const auto& w : o->warnings)
            if (seen.insert(w).second) warnings.push_back(plan.objects.size() > 1 ? fileName(*o) + ": " + w : w);
    for (const auto& w : decodeNotes) warnings.push_back(w);

    // What else the folder holds (so nothing is hidden behind the series that opened).
    int64_t otherSeries = 0, brokenFiles = 0, otherObjects = 0;
    std::set<std::string> uids;
    for (const auto& o : scan.objects) {
        if (o.isImage() && o.seriesUid != selected) uids.insert(o.seriesUid);
        if (o.kind == ObjectKind::Unreadable) ++brokenFiles;
        else if (!o.isImage()) ++otherObjects;
    }
    otherSeries = static_cast<int64_t>(uids.size());
    if (scan.notDicom > 0)
        warnings.push_back(std::to_string(scan.notDicom) + (scan.notDicom == 1 ? " file" : " files") + " in the folder skipped (not DICOM)");
    if (brokenFiles > 0)
        warnings.push_back(std::to_string(brokenFiles) + (brokenFiles == 1 ? " DICOM file" : " DICOM files") + " in the folder cannot be read");
    if (otherObjects > 0)
        warnings.push_back(std::to_string(otherObjects) + (otherObjects == 1 ? " object" : " objects") +
                           " without images in the folder (RT structures, reports...) not shown");
    if (otherSeries > 0)
        warnings.push_back("the folder holds " + std::to_string(otherSeries) + " other image series (pick one with --series or in the series picker)");
    if (plan.placed && first.gantryTilt && std::abs(std::abs(*first.gantryTilt) - std::abs(volume.report.tiltDegrees)) > 0.5)
        warnings.push_back("GantryDetectorTilt says " + formatDecimal(*first.gantryTilt) + " degrees, the slice positions show " +
                           formatDecimal(std::round(volume.report.tiltDegrees * 1000) / 1000) + " degrees (the positions are used)");
    if (!geometry.hasPixelSpacing) warnings.push_back("no PixelSpacing: 1 mm assumed in the image plane");
    if (first.photometric == "MONOCHROME1") warnings.push_back("MONOCHROME1: higher values are displayed darker");
}

}  // namespace

// -------------------------------------------------------------------------------------------------
// Reading

Result<std::vector<DicomSeriesInfo>> listDicomSeries(const std::filesystem::path& folder, const ReadOptions& options) {
    auto scan = scanFolder(folder, options, 1.0);
    if (!scan) return Result<std::vector<DicomSeriesInfo>>::failureFrom(scan);
    return describeFolder(*scan).series;
}

namespace detail {

Result<LoadedVolume> readDicomSeries(const std::filesystem::path& folder, const ReadOptions& options) {
    using R = Result<LoadedVolume>;
    auto scan = scanFolder(folder, options, 0.3);
    if (!scan) return R::failureFrom(scan);

    LoadedVolume loaded;
    loaded.format = VolumeFormat::DicomSeries;
    FolderContents contents = describeFolder(*scan);
    loaded.series = contents.series;
    if (options.seriesUid.empty()) {
        const auto openable = std::find_if(loaded.series.begin(), loaded.series.end(), [](const auto& s) { return s.openable; });
        if (openable == loaded.series.end()) {
            // Nothing opens: say why, for each thing the folder holds.
            const bool anyImage = !contents.imagesByUid.empty();
            std::string message = anyImage ? std::string() : "no DICOM images found: ";
            if (loaded.series.size() == 1) {
                message += loaded.series.front().reason;
            } else {
                message += anyImage ? "no series in the folder can be opened:" : "the folder holds";
                for (std::size_t n = 0; n < loaded.series.size() && n < 4; ++n)
                    message += (n ? "; " : " ") + loaded.series[n].kind + " " + (loaded.series[n].uid.empty() ? "" : loaded.series[n].uid + " ") +
                               "(" + loaded.series[n].reason + ")";
                if (loaded.series.size() > 4) message += "; and " + std::to_string(loaded.series.size() - 4) + " more";
            }
            return R::failure(message, folder.string());
        }
        loaded.selectedSeries = openable->uid;
    } else {
        loaded.selectedSeries = options.seriesUid;
        const auto it = std::find_if(loaded.series.begin(), loaded.series.end(),
                                     [&](const auto& s) { return s.uid == options.seriesUid && contents.imagesByUid.count(s.uid); });
        if (it == loaded.series.end()) {
            std::string message = "no image series with SeriesInstanceUID " + options.seriesUid + "; the folder has";
            for (std::size_t n = 0; n < loaded.series.size(); ++n)
                message += (n ? ", " : " ") + loaded.series[n].uid + " (" + loaded.series[n].kind + ", " + std::to_string(loaded.series[n].slices) + " slices)";
            return R::failure(message, folder.string());
        }
    }

    auto plan = planSeries(contents.imagesByUid.at(loaded.selectedSeries), options.volumeIndex);
    if (!plan) return R::failureFrom(plan);
    if (plan->phases == 1 && options.volumeIndex > 0)
        return R::failure("volume " + std::to_string(options.volumeIndex) + " does not exist: the series is one 3-D volume", folder.string());
    const auto setPhase = [&](Volume& v) {
        v.report.volumeCount = plan->phases;
        v.report.volumeIndex = plan->phase;
    };

    const DicomObject& first = *plan->objects.front();
    if (dicom::isColourObject(first)) {
        auto volume = readColourSeries(folder, *plan, options);
        if (!volume) return R::failureFrom(volume);
        const std::vector<std::string> notes = std::move(volume->report.warnings);
        setGeometry(*volume, *plan);
        setPhase(*volume);
        setMetadataAndWarnings(*volume, *plan, *scan, loaded.selectedSeries, notes);
        loaded.volume = std::move(*volume);
        return loaded;
    }
    const StoredType stored = *storedTypeOf(first.bitsAllocated, first.pixelRepresentation);
    const Dims dims{first.columns, first.rows, static_cast<int64_t>(plan->frames.size())};
    ScalarType type = outputTypeFor(stored, plan->frames);

    for (int attempt = 0; attempt < 2; ++attempt) {
        const std::string what = "dims " + std::to_string(dims[0]) + "x" + std::to_string(dims[1]) + "x" + std::to_string(dims[2]) + " " +
                                 scalarTypeName(type);
        const auto voxels = static_cast<uint64_t>(dims[0]) * static_cast<uint64_t>(dims[1]) * static_cast<uint64_t>(dims[2]);
        // Multi-frame files decode whole into a buffer of stored values before they are converted:
        // the budget holds the volume and the largest such buffer.
        uint64_t scratch = 0;
        for (const DicomObject* o : plan->objects)
            if (o->frames > 1) scratch = std::max(scratch, static_cast<uint64_t>(o->frames) * static_cast<uint64_t>(o->frameBytes()));
        const uint64_t volumeBytes = voxels * bytesPerVoxel(type);
        if (auto fits = options.budget.check(volumeBytes + scratch, 1, what + (scratch ? " (+ a decoding buffer)" : "")); !fits)
            return R::failure(fits.errorText(), folder.string());
        auto allocated = Volume::allocate(dims, type, options.budget);
        if (!allocated) return R::failure(allocated.errorText(), folder.string());
        Volume volume = std::move(*allocated);

        bool doesNotFit = false;
        std::vector<std::string> notes;
        if (auto read = readPixels(folder, *plan, stored, volume, options, doesNotFit, notes); !read) return R::failureFrom(read);
        if (doesNotFit && isIntegerType(type)) {
            // A rescaled value is outside the integer type: read again, exactly, as float.
            type = fallbackTypeFor(stored);
            continue;
        }
        setGeometry(volume, *plan);
        setPhase(volume);
        setMetadataAndWarnings(volume, *plan, *scan, loaded.selectedSeries, notes);
        loaded.volume = std::move(volume);
        return loaded;
    }
    return R::failure("rescaled values fit no supported type", folder.string());
}

}  // namespace detail

}  // namespace isolab::volume
