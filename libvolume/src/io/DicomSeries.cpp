// DICOM series from a folder, read and written with GDCM (DESIGN.md, "Coordinates and geometry").
//
// Reading is two passes over the files: headers only (up to PixelData) in parallel, then, once the
// series is chosen, checked, ordered along the slice normal and its buffer fits the budget, the pixel
// data in parallel straight into the volume buffer with the rescale applied.

#include "io/DicomSeries.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <string_view>
#include <system_error>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

#include <gdcmAttribute.h>
#include <gdcmDataElement.h>
#include <gdcmDataSet.h>
#include <gdcmFile.h>
#include <gdcmFileMetaInformation.h>
#include <gdcmGlobal.h>
#include <gdcmImage.h>
#include <gdcmImageReader.h>
#include <gdcmMediaStorage.h>
#include <gdcmReader.h>
#include <gdcmTag.h>
#include <gdcmTrace.h>
#include <gdcmTransferSyntax.h>
#include <gdcmUIDGenerator.h>
#include <gdcmVR.h>
#include <gdcmWriter.h>

#include "isolab/volume/GeometryReport.h"

namespace isolab::volume {

namespace {

namespace fs = std::filesystem;
using geom::cross;
using geom::dot;
using geom::norm;
using geom::normalized;

const gdcm::Tag kPixelData(0x7fe0, 0x0010);

// ---------------------------------------------------------------------------------------------
// Small text helpers (locale-independent: a GUI may have set LC_NUMERIC to a comma locale).

std::string trimmed(std::string_view s) {
    const auto isPad = [](char c) { return c == ' ' || c == '\0' || c == '\t' || c == '\r' || c == '\n'; };
    while (!s.empty() && isPad(s.front())) s.remove_prefix(1);
    while (!s.empty() && isPad(s.back())) s.remove_suffix(1);
    return std::string(s);
}

std::optional<double> parseNumber(std::string_view s) {
    std::string t = trimmed(s);
    std::string_view v = t;
    if (!v.empty() && v.front() == '+') v.remove_prefix(1);
    if (v.empty()) return std::nullopt;
    double value = 0;
    const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), value);
    if (ec != std::errc() || end != v.data() + v.size() || !std::isfinite(value)) return std::nullopt;
    return value;
}

/// A DS/IS value with backslash-separated parts; empty when any part does not parse.
std::vector<double> parseNumbers(std::string_view s) {
    std::vector<double> values;
    while (true) {
        const auto cut = s.find('\\');
        const auto value = parseNumber(s.substr(0, cut));
        if (!value) return {};
        values.push_back(*value);
        if (cut == std::string_view::npos) break;
        s.remove_prefix(cut + 1);
    }
    return values;
}

/// A DS value: at most 16 characters, the shortest text that reads back as the same double when
/// that fits, else as many significant digits as fit.
std::string formatDecimal(double value) {
    if (value == 0) return "0";  // also turns -0 into 0
    std::array<char, 64> buffer{};
    auto [end, ec] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
    if (ec == std::errc() && end - buffer.data() <= 16) return std::string(buffer.data(), end);
    for (int precision = 15; precision > 0; --precision) {
        auto [e, c] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value, std::chars_format::general, precision);
        if (c == std::errc() && e - buffer.data() <= 16) return std::string(buffer.data(), e);
    }
    return "0";
}

std::string formatDecimals(const std::vector<double>& values) {
    std::string text;
    for (std::size_t n = 0; n < values.size(); ++n) {
        if (n) text += '\\';
        text += formatDecimal(values[n]);
    }
    return text;
}

std::string formatDims(int64_t columns, int64_t rows) { return std::to_string(columns) + "x" + std::to_string(rows); }

// ---------------------------------------------------------------------------------------------
// Reading tags from a GDCM data set.

std::string stringValue(const gdcm::DataSet& ds, const gdcm::Tag& tag) {
    if (!ds.FindDataElement(tag)) return {};
    const gdcm::ByteValue* bv = ds.GetDataElement(tag).GetByteValue();
    if (!bv || !bv->GetPointer() || bv->GetLength() == 0) return {};
    return trimmed(std::string_view(bv->GetPointer(), bv->GetLength()));
}

std::vector<double> numbersValue(const gdcm::DataSet& ds, const gdcm::Tag& tag) {
    const std::string text = stringValue(ds, tag);
    return text.empty() ? std::vector<double>{} : parseNumbers(text);
}

std::optional<double> numberValue(const gdcm::DataSet& ds, const gdcm::Tag& tag) {
    const auto values = numbersValue(ds, tag);
    if (values.empty()) return std::nullopt;
    return values.front();
}

/// An unsigned short (US) element; GDCM handles the byte order and implicit VR.
template <uint16_t Group, uint16_t Element>
std::optional<int64_t> unsignedShortValue(const gdcm::DataSet& ds) {
    const gdcm::Tag tag(Group, Element);
    if (!ds.FindDataElement(tag) || ds.GetDataElement(tag).IsEmpty()) return std::nullopt;
    gdcm::Attribute<Group, Element> attribute;
    attribute.SetFromDataElement(ds.GetDataElement(tag));
    return static_cast<int64_t>(attribute.GetValue());
}

// The metadata reported for a series (the geometry never comes from these).
struct MetadataTag {
    const char* name;
    uint16_t group, element;
};
constexpr std::array<MetadataTag, 13> kMetadataTags{{
    {"PatientName", 0x0010, 0x0010},
    {"PatientID", 0x0010, 0x0020},
    {"PatientBirthDate", 0x0010, 0x0030},
    {"PatientSex", 0x0010, 0x0040},
    {"StudyDescription", 0x0008, 0x1030},
    {"StudyDate", 0x0008, 0x0020},
    {"StudyInstanceUID", 0x0020, 0x000d},
    {"SeriesDescription", 0x0008, 0x103e},
    {"SeriesInstanceUID", 0x0020, 0x000e},
    {"Modality", 0x0008, 0x0060},
    {"Manufacturer", 0x0008, 0x0070},
    {"SliceThickness", 0x0018, 0x0050},
    {"GantryDetectorTilt", 0x0018, 0x1120},
}};

/// What the header pass learns about one file.
struct SliceHeader {
    fs::path path;
    bool image = false;  ///< a DICOM file with Rows, Columns and pixel data
    std::string seriesUid;
    std::string seriesDescription;
    std::string modality;
    std::string photometric;
    int64_t rows = 0, columns = 0;
    int64_t bitsAllocated = 0, bitsStored = 0, pixelRepresentation = 0, samplesPerPixel = 1, frames = 1;
    bool hasPosition = false, hasOrientation = false, hasPixelSpacing = false;
    Vec3d position;
    Vec3d rowDirection, columnDirection;
    std::array<double, 2> pixelSpacing{1, 1};  ///< as stored: between rows, between columns
    double slope = 1, intercept = 0;
    std::optional<double> sliceThickness, gantryTilt;
    std::map<std::string, std::string> metadata;
};

/// Cheap test before GDCM sees a file: "DICM" at 128, or a preamble-less data set that starts with
/// group 0002 or 0008. Random bytes never reach GDCM's parser (which could try huge allocations).
bool looksLikeDicom(const fs::path& path, uint64_t fileSize) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return false;
    std::array<unsigned char, 132> head{};
    in.read(reinterpret_cast<char*>(head.data()), static_cast<std::streamsize>(head.size()));
    const auto got = static_cast<std::size_t>(in.gcount());
    if (got == head.size() && std::memcmp(head.data() + 128, "DICM", 4) == 0) return true;
    if (fileSize < 8 || got < 8) return false;
    const unsigned group = head[0] | (head[1] << 8);
    return group == 0x0002 || group == 0x0008;
}

SliceHeader readHeader(const fs::path& path) {
    SliceHeader h;
    h.path = path;
    std::error_code ec;
    const uint64_t fileSize = fs::file_size(path, ec);
    if (ec || !looksLikeDicom(path, fileSize)) return h;

    gdcm::Reader reader;
    reader.SetFileName(path.c_str());
    // Stops right after the PixelData element's header: its value is never read.
    if (!reader.ReadUpToTag(kPixelData, std::set<gdcm::Tag>{kPixelData})) return h;
    const std::size_t stoppedAt = reader.GetStreamCurrentPosition();
    const gdcm::DataSet& ds = reader.GetFile().GetDataSet();

    const auto rows = unsignedShortValue<0x0028, 0x0010>(ds);
    const auto columns = unsignedShortValue<0x0028, 0x0011>(ds);
    // Without pixel data the reader runs to the end of the file (the position is then invalid).
    const bool hasPixelData = stoppedAt < fileSize;
    if (!rows || !columns || *rows == 0 || *columns == 0 || !hasPixelData) return h;
    h.image = true;
    h.rows = *rows;
    h.columns = *columns;
    h.bitsAllocated = unsignedShortValue<0x0028, 0x0100>(ds).value_or(0);
    h.bitsStored = unsignedShortValue<0x0028, 0x0101>(ds).value_or(h.bitsAllocated);
    h.pixelRepresentation = unsignedShortValue<0x0028, 0x0103>(ds).value_or(0);
    h.samplesPerPixel = unsignedShortValue<0x0028, 0x0002>(ds).value_or(1);
    h.frames = static_cast<int64_t>(numberValue(ds, gdcm::Tag(0x0028, 0x0008)).value_or(1));
    h.photometric = stringValue(ds, gdcm::Tag(0x0028, 0x0004));
    h.seriesUid = stringValue(ds, gdcm::Tag(0x0020, 0x000e));
    h.seriesDescription = stringValue(ds, gdcm::Tag(0x0008, 0x103e));
    h.modality = stringValue(ds, gdcm::Tag(0x0008, 0x0060));

    const auto ipp = numbersValue(ds, gdcm::Tag(0x0020, 0x0032));
    if (ipp.size() == 3) {
        h.hasPosition = true;
        h.position = {ipp[0], ipp[1], ipp[2]};
    }
    const auto iop = numbersValue(ds, gdcm::Tag(0x0020, 0x0037));
    if (iop.size() == 6) {
        h.rowDirection = {iop[0], iop[1], iop[2]};
        h.columnDirection = {iop[3], iop[4], iop[5]};
        const double rowNorm = norm(h.rowDirection), columnNorm = norm(h.columnDirection);
        if (rowNorm > 0.5 && columnNorm > 0.5 && norm(cross(h.rowDirection, h.columnDirection)) > 1e-3 * rowNorm * columnNorm) {
            h.hasOrientation = true;
            h.rowDirection = h.rowDirection / rowNorm;
            h.columnDirection = h.columnDirection / columnNorm;
        }
    }
    auto spacing = numbersValue(ds, gdcm::Tag(0x0028, 0x0030));
    if (spacing.size() != 2) spacing = numbersValue(ds, gdcm::Tag(0x0018, 0x1164));  // ImagerPixelSpacing
    if (spacing.size() == 2 && spacing[0] > 0 && spacing[1] > 0) {
        h.hasPixelSpacing = true;
        h.pixelSpacing = {spacing[0], spacing[1]};
    }
    if (const auto slope = numberValue(ds, gdcm::Tag(0x0028, 0x1053)); slope && *slope != 0) h.slope = *slope;
    if (const auto intercept = numberValue(ds, gdcm::Tag(0x0028, 0x1052))) h.intercept = *intercept;
    h.sliceThickness = numberValue(ds, gdcm::Tag(0x0018, 0x0050));
    h.gantryTilt = numberValue(ds, gdcm::Tag(0x0018, 0x1120));
    for (const auto& t : kMetadataTags) {
        std::string value = stringValue(ds, gdcm::Tag(t.group, t.element));
        if (!value.empty()) h.metadata[t.name] = std::move(value);
    }
    return h;
}

// ---------------------------------------------------------------------------------------------
// Parallel loop: the calling thread works too and is the only one that reports progress, so a
// ProgressFn never needs to be thread-safe.

int threadCount(int requested, int64_t items) {
    int64_t n = requested > 0 ? requested : static_cast<int64_t>(std::thread::hardware_concurrency());
    n = std::clamp<int64_t>(n, 1, std::max<int64_t>(items, 1));
    return static_cast<int>(std::min<int64_t>(n, 256));
}

/// Runs work(i) for every i in [0, count); work returns false to stop all threads.
/// @return false when progress asked to cancel.
template <class Work>
bool parallelFor(int64_t count, int threads, Work&& work, const ProgressFn& progress, const char* stage,
                 double from, double to) {
    std::atomic<int64_t> next{0};
    std::atomic<int64_t> done{0};
    std::atomic<bool> stop{false};
    bool cancelled = false;
    const auto loop = [&](bool reporter) {
        while (!stop.load(std::memory_order_relaxed)) {
            const int64_t i = next.fetch_add(1);
            if (i >= count) break;
            if (!work(i)) stop = true;
            const int64_t finished = done.fetch_add(1) + 1;
            if (reporter && progress && !stop) {
                const double fraction = from + (to - from) * static_cast<double>(finished) / static_cast<double>(count);
                if (!progress(fraction, stage)) {
                    cancelled = true;
                    stop = true;
                }
            }
        }
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) {
        try {
            pool.emplace_back(loop, false);
        } catch (const std::system_error&) {
            break;  // fewer threads, same result
        }
    }
    loop(true);
    for (auto& thread : pool) thread.join();
    return !cancelled;
}

/// GDCM's dictionaries are a singleton built on first use: build them before any thread parses.
/// GDCM's own warnings and errors on stderr are turned off: every problem becomes a Result here, and
/// the CLI's contract is one line on stderr.
void initialiseGdcm() {
    static const bool initialised = [] {
        (void)gdcm::Global::GetInstance().GetDicts();
        gdcm::Trace::WarningOff();
        gdcm::Trace::ErrorOff();
        gdcm::Trace::DebugOff();
        return true;
    }();
    (void)initialised;
}

struct FolderScan {
    std::vector<SliceHeader> images;  ///< sorted by file name (for deterministic messages only)
    int64_t skipped = 0;              ///< regular files that are not DICOM images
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

    initialiseGdcm();
    std::vector<SliceHeader> headers(files.size());
    const auto count = static_cast<int64_t>(files.size());
    const bool finished = parallelFor(
        count, threadCount(options.threads, count),
        [&](int64_t i) {
            const auto n = static_cast<std::size_t>(i);
            try {
                headers[n] = readHeader(files[n]);
            } catch (...) {
                headers[n] = SliceHeader{};
                headers[n].path = files[n];
            }
            return true;
        },
        options.progress, "scanning", 0.0, progressTo);
    if (!finished) return Result<FolderScan>::failure("cancelled", folder.string());

    FolderScan scan;
    for (auto& h : headers) {
        if (h.image)
            scan.images.push_back(std::move(h));
        else
            ++scan.skipped;
    }
    if (scan.images.empty()) {
        std::string message = "no DICOM images found";
        if (scan.skipped) message += " (" + std::to_string(scan.skipped) + " files that are not DICOM images)";
        return Result<FolderScan>::failure(message, folder.string());
    }
    return scan;
}

/// The series in a scan, most slices first (ties by UID).
std::vector<DicomSeriesInfo> groupSeries(const FolderScan& scan) {
    std::map<std::string, DicomSeriesInfo> byUid;
    for (const auto& h : scan.images) {
        auto [it, inserted] = byUid.try_emplace(h.seriesUid);
        if (inserted) {
            it->second.uid = h.seriesUid;
            it->second.description = h.seriesDescription;
            it->second.modality = h.modality;
            it->second.rows = h.rows;
            it->second.columns = h.columns;
        }
        ++it->second.slices;
    }
    std::vector<DicomSeriesInfo> series;
    for (auto& [uid, info] : byUid) series.push_back(std::move(info));
    std::stable_sort(series.begin(), series.end(), [](const auto& a, const auto& b) { return a.slices > b.slices; });
    return series;
}

/// The value most slices share (Boyer-Moore vote; exact when there is a strict majority).
template <class T, class Get, class Same>
T majorityValue(const std::vector<SliceHeader>& slices, Get get, Same same) {
    T candidate = get(slices.front());
    int64_t votes = 0;
    for (const auto& s : slices) {
        const T value = get(s);
        if (votes == 0) {
            candidate = value;
            votes = 1;
        } else if (same(value, candidate)) {
            ++votes;
        } else {
            --votes;
        }
    }
    return candidate;
}

bool sameDirection(const Vec3d& a, const Vec3d& b) {
    return std::abs(a.x - b.x) <= 1e-4 && std::abs(a.y - b.y) <= 1e-4 && std::abs(a.z - b.z) <= 1e-4;
}

bool sameLength(double a, double b) { return std::abs(a - b) <= 1e-4 * std::max(1.0, std::abs(b)); }

/// How the stored values become the volume's values.
enum class StoredType { UInt8, Int8, UInt16, Int16, UInt32, Int32 };

std::optional<StoredType> storedTypeOf(int64_t bitsAllocated, int64_t pixelRepresentation) {
    const bool isSigned = pixelRepresentation == 1;
    switch (bitsAllocated) {
    case 8: return isSigned ? StoredType::Int8 : StoredType::UInt8;
    case 16: return isSigned ? StoredType::Int16 : StoredType::UInt16;
    case 32: return isSigned ? StoredType::Int32 : StoredType::UInt32;
    default: return std::nullopt;
    }
}

std::size_t storedBytes(StoredType t) {
    switch (t) {
    case StoredType::UInt8:
    case StoredType::Int8: return 1;
    case StoredType::UInt16:
    case StoredType::Int16: return 2;
    case StoredType::UInt32:
    case StoredType::Int32: return 4;
    }
    return 1;
}

bool isIntegerType(ScalarType t) { return t != ScalarType::Float32 && t != ScalarType::Float64; }

/// Converts one slice of stored values (possibly in place) into output values with the slice's
/// rescale. Integer outputs take integer slope 1 rescales only and report values that do not fit.
template <class S, class O>
bool convertSlice(const void* source, O* destination, std::size_t count, double slope, double intercept) {
    const auto* in = static_cast<const S*>(source);
    if constexpr (std::is_integral_v<O>) {
        const auto offset = static_cast<int64_t>(intercept);
        constexpr auto lo = static_cast<int64_t>(std::numeric_limits<O>::min());
        constexpr auto hi = static_cast<int64_t>(std::numeric_limits<O>::max());
        bool fits = true;
        for (std::size_t n = 0; n < count; ++n) {
            const int64_t v = static_cast<int64_t>(in[n]) + offset;
            fits &= (v >= lo) & (v <= hi);
            destination[n] = static_cast<O>(v);
        }
        return fits;
    } else {
        for (std::size_t n = 0; n < count; ++n)
            destination[n] = static_cast<O>(static_cast<double>(in[n]) * slope + intercept);
        return true;
    }
}

template <class O>
bool convertStored(StoredType stored, const void* source, O* destination, std::size_t count, double slope, double intercept) {
    switch (stored) {
    case StoredType::UInt8: return convertSlice<uint8_t>(source, destination, count, slope, intercept);
    case StoredType::Int8: return convertSlice<int8_t>(source, destination, count, slope, intercept);
    case StoredType::UInt16: return convertSlice<uint16_t>(source, destination, count, slope, intercept);
    case StoredType::Int16: return convertSlice<int16_t>(source, destination, count, slope, intercept);
    case StoredType::UInt32: return convertSlice<uint32_t>(source, destination, count, slope, intercept);
    case StoredType::Int32: return convertSlice<int32_t>(source, destination, count, slope, intercept);
    }
    return false;
}

/// The volume type for the stored type and the slices' rescales (DESIGN.md: nothing quantised).
ScalarType outputTypeFor(StoredType stored, const std::vector<SliceHeader>& slices) {
    bool anyRescale = false, integerRescale = true;
    for (const auto& s : slices) {
        anyRescale |= s.slope != 1.0 || s.intercept != 0.0;
        integerRescale &= s.slope == 1.0 && s.intercept == std::round(s.intercept) && std::abs(s.intercept) < 1e9;
    }
    const bool wide = stored == StoredType::UInt32 || stored == StoredType::Int32;
    if (!anyRescale) {
        switch (stored) {
        case StoredType::UInt8: return ScalarType::UInt8;
        case StoredType::Int8: return ScalarType::Int16;
        case StoredType::UInt16: return ScalarType::UInt16;
        case StoredType::Int16: return ScalarType::Int16;
        case StoredType::Int32: return ScalarType::Int32;
        case StoredType::UInt32: return ScalarType::Float64;
        }
    }
    if (integerRescale) return wide ? ScalarType::Int32 : ScalarType::Int16;  // checked per value, else float
    return wide ? ScalarType::Float64 : ScalarType::Float32;
}

ScalarType fallbackTypeFor(StoredType stored) {
    return (stored == StoredType::UInt32 || stored == StoredType::Int32) ? ScalarType::Float64 : ScalarType::Float32;
}

enum class SliceStatus { Ok, DoesNotFit, Failed };

/// Decodes one file's pixel data (any transfer syntax GDCM decodes) into slice k of the volume.
template <class O>
SliceStatus readSlicePixels(const SliceHeader& slice, StoredType stored, O* destination, std::size_t pixels,
                            std::string& error) {
    gdcm::ImageReader reader;
    reader.SetFileName(slice.path.c_str());
    if (!reader.Read()) {
        error = "cannot read the pixel data";
        return SliceStatus::Failed;
    }
    const gdcm::Image& image = reader.GetImage();
    const std::size_t expected = pixels * storedBytes(stored);
    const std::size_t length = image.GetBufferLength();
    if (length != expected) {
        error = "pixel data has " + std::to_string(length) + " bytes, " + std::to_string(expected) + " expected for " +
                formatDims(slice.columns, slice.rows) + " x " + std::to_string(slice.bitsAllocated) + " bits";
        return SliceStatus::Failed;
    }
    const bool identity = slice.slope == 1.0 && slice.intercept == 0.0;
    constexpr bool integerOut = std::is_integral_v<O>;
    if (integerOut && sizeof(O) == storedBytes(stored)) {
        // Same width: decode in place, then convert element by element where needed.
        if (!image.GetBuffer(reinterpret_cast<char*>(destination))) {
            error = "cannot decode the pixel data";
            return SliceStatus::Failed;
        }
        const bool sameType = (std::is_signed_v<O> == (slice.pixelRepresentation == 1));
        if (identity && sameType) return SliceStatus::Ok;
        return convertStored(stored, destination, destination, pixels, slice.slope, slice.intercept) ? SliceStatus::Ok
                                                                                                     : SliceStatus::DoesNotFit;
    }
    std::vector<char> scratch(expected);
    if (!image.GetBuffer(scratch.data())) {
        error = "cannot decode the pixel data";
        return SliceStatus::Failed;
    }
    return convertStored(stored, scratch.data(), destination, pixels, slice.slope, slice.intercept) ? SliceStatus::Ok
                                                                                                    : SliceStatus::DoesNotFit;
}

/// Reads every slice into the volume. Returns the failure, or Ok; sets doesNotFit when an integer
/// output type cannot hold some rescaled value (the caller then reads again as float).
Status readPixels(const fs::path& folder, const std::vector<SliceHeader>& slices, StoredType stored, Volume& volume,
                  const ReadOptions& options, bool& doesNotFit) {
    const auto pixels = static_cast<std::size_t>(volume.dims()[0] * volume.dims()[1]);
    const auto count = static_cast<int64_t>(slices.size());
    std::vector<std::string> errors(slices.size());
    std::atomic<bool> overflow{false};
    const bool finished = volume.visitMutable([&](auto* data) {
        return parallelFor(
            count, threadCount(options.threads, count),
            [&](int64_t k) {
                const auto n = static_cast<std::size_t>(k);
                SliceStatus status = SliceStatus::Failed;
                try {
                    status = readSlicePixels(slices[n], stored, data + n * pixels, pixels, errors[n]);
                } catch (const std::exception& e) {
                    errors[n] = std::string("cannot read the pixel data: ") + e.what();
                } catch (...) {
                    errors[n] = "cannot read the pixel data";
                }
                if (status == SliceStatus::DoesNotFit) {
                    overflow = true;
                    return false;
                }
                if (status == SliceStatus::Failed && errors[n].empty()) errors[n] = "cannot read the pixel data";
                return status == SliceStatus::Ok;
            },
            options.progress, "reading", 0.3, 1.0);
    });
    for (std::size_t n = 0; n < errors.size(); ++n)
        if (!errors[n].empty()) return Status::failure(errors[n], slices[n].path.string());
    doesNotFit = overflow;
    if (!finished) return Status::failure("cancelled", folder.string());
    return Ok{};
}

/// Checks that the slices of one series make one volume, and sorts them along the slice normal.
Status checkAndSortSlices(std::vector<SliceHeader>& slices, Vec3d& normal) {
    for (const auto& s : slices) {
        if (!s.hasPosition || !s.hasOrientation)
            return Status::failure(std::string("no valid ") + (!s.hasPosition ? "ImagePositionPatient" : "ImageOrientationPatient") +
                                       "; the slice cannot be placed",
                                   s.path.string());
        if (s.samplesPerPixel != 1)
            return Status::failure(std::to_string(s.samplesPerPixel) + " samples per pixel (colour images are not supported)",
                                   s.path.string());
        if (s.frames > 1)
            return Status::failure(std::to_string(s.frames) + " frames in one file (multi-frame images are not supported)",
                                   s.path.string());
        if (!storedTypeOf(s.bitsAllocated, s.pixelRepresentation))
            return Status::failure("BitsAllocated " + std::to_string(s.bitsAllocated) + " is not supported (8, 16 or 32)",
                                   s.path.string());
    }
    const auto rowDirection = majorityValue<Vec3d>(slices, [](const SliceHeader& s) { return s.rowDirection; }, sameDirection);
    const auto columnDirection =
        majorityValue<Vec3d>(slices, [](const SliceHeader& s) { return s.columnDirection; }, sameDirection);
    using Size = std::pair<int64_t, int64_t>;
    const auto size = majorityValue<Size>(slices, [](const SliceHeader& s) { return Size{s.columns, s.rows}; }, std::equal_to<>());
    const auto spacing = majorityValue<std::array<double, 2>>(
        slices, [](const SliceHeader& s) { return s.pixelSpacing; },
        [](const auto& a, const auto& b) { return sameLength(a[0], b[0]) && sameLength(a[1], b[1]); });
    const auto bits = majorityValue<int64_t>(slices, [](const SliceHeader& s) { return s.bitsAllocated; }, std::equal_to<>());
    const auto representation =
        majorityValue<int64_t>(slices, [](const SliceHeader& s) { return s.pixelRepresentation; }, std::equal_to<>());

    for (const auto& s : slices) {
        const std::string file = s.path.string();
        if (s.columns != size.first || s.rows != size.second)
            return Status::failure(formatDims(s.columns, s.rows) + " differs from the series' " + formatDims(size.first, size.second),
                                   file);
        if (!sameDirection(s.rowDirection, rowDirection) || !sameDirection(s.columnDirection, columnDirection))
            return Status::failure("ImageOrientationPatient differs from the rest of the series", file);
        if (!sameLength(s.pixelSpacing[0], spacing[0]) || !sameLength(s.pixelSpacing[1], spacing[1]))
            return Status::failure("PixelSpacing " + formatDecimals({s.pixelSpacing[0], s.pixelSpacing[1]}) + " differs from the series' " +
                                       formatDecimals({spacing[0], spacing[1]}),
                                   file);
        if (s.bitsAllocated != bits)
            return Status::failure("BitsAllocated " + std::to_string(s.bitsAllocated) + " differs from the series' " + std::to_string(bits),
                                   file);
        if (s.pixelRepresentation != representation)
            return Status::failure("PixelRepresentation " + std::to_string(s.pixelRepresentation) + " differs from the series' " +
                                       std::to_string(representation),
                                   file);
    }

    // Order along the slice normal (never by file name or InstanceNumber).
    normal = normalized(cross(rowDirection, columnDirection));
    std::vector<std::pair<double, std::size_t>> order;
    order.reserve(slices.size());
    for (std::size_t n = 0; n < slices.size(); ++n) order.emplace_back(dot(slices[n].position, normal), n);
    std::sort(order.begin(), order.end());
    std::vector<SliceHeader> sorted;
    sorted.reserve(slices.size());
    for (const auto& [distance, n] : order) sorted.push_back(std::move(slices[n]));
    slices = std::move(sorted);
    for (std::size_t k = 1; k < slices.size(); ++k) {
        const Vec3d step = slices[k].position - slices[k - 1].position;
        if (std::abs(dot(step, normal)) < 1e-4)
            return Status::failure("same slice position as " + slices[k - 1].path.filename().string() + " (duplicate slice)",
                                   slices[k].path.string());
    }
    return Ok{};
}

/// Patient geometry from the sorted slices (VolumeGeometry.h): affine when the steps are equal
/// (tilted or not), else the exact per-slice positions.
void setGeometry(Volume& volume, const std::vector<SliceHeader>& slices, const Vec3d& normal) {
    const SliceHeader& first = slices.front();
    VolumeGeometry& g = volume.geometry;
    // PixelSpacing is [between rows (along the column direction), between columns (along the row direction)].
    g.spacingMm[0] = first.pixelSpacing[1];
    g.spacingMm[1] = first.pixelSpacing[0];
    g.originMm = first.position;
    g.slicePositionsMm.clear();

    std::vector<Vec3d> positions;
    positions.reserve(slices.size());
    for (const auto& s : slices) positions.push_back(s.position);
    volume.report = analyseSlicePositions(positions, normal);

    const std::size_t n = slices.size();
    if (n == 1) {
        g.spacingMm[2] = first.sliceThickness && *first.sliceThickness > 0 ? *first.sliceThickness : 1.0;
        g.direction = Mat3d::fromColumns(first.rowDirection, first.columnDirection, normal);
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
        const double cosine = dot(sliceDirection, normal);
        const double nominal = volume.report.nominalSliceSpacingMm;
        g.spacingMm[2] = (nominal > 0 && cosine > 1e-6) ? nominal / cosine : length / static_cast<double>(n - 1);
    }
}

void setMetadataAndWarnings(Volume& volume, const std::vector<SliceHeader>& slices, int64_t skipped) {
    const SliceHeader& first = slices.front();
    volume.metadata = first.metadata;
    auto& warnings = volume.report.warnings;
    if (skipped > 0)
        warnings.push_back(std::to_string(skipped) + (skipped == 1 ? " file" : " files") +
                           " in the folder skipped (not DICOM images)");
    if (first.gantryTilt && std::abs(std::abs(*first.gantryTilt) - std::abs(volume.report.tiltDegrees)) > 0.5)
        warnings.push_back("GantryDetectorTilt says " + formatDecimal(*first.gantryTilt) + " degrees, the slice positions show " +
                           formatDecimal(std::round(volume.report.tiltDegrees * 1000) / 1000) + " degrees (the positions are used)");
    if (!first.hasPixelSpacing) warnings.push_back("no PixelSpacing: 1 mm assumed in the slice plane");
    if (first.photometric == "MONOCHROME1") warnings.push_back("MONOCHROME1: higher values are displayed darker");
}

}  // namespace

// -------------------------------------------------------------------------------------------------
// Reading

Result<std::vector<DicomSeriesInfo>> listDicomSeries(const std::filesystem::path& folder, const ReadOptions& options) {
    auto scan = scanFolder(folder, options, 1.0);
    if (!scan) return Result<std::vector<DicomSeriesInfo>>::failureFrom(scan);
    return groupSeries(*scan);
}

namespace detail {

Result<LoadedVolume> readDicomSeries(const std::filesystem::path& folder, const ReadOptions& options) {
    using R = Result<LoadedVolume>;
    auto scan = scanFolder(folder, options, 0.3);
    if (!scan) return R::failureFrom(scan);

    LoadedVolume loaded;
    loaded.format = VolumeFormat::DicomSeries;
    loaded.series = groupSeries(*scan);
    loaded.selectedSeries = options.seriesUid.empty() ? loaded.series.front().uid : options.seriesUid;
    const bool known = std::any_of(loaded.series.begin(), loaded.series.end(),
                                   [&](const DicomSeriesInfo& s) { return s.uid == loaded.selectedSeries; });
    if (!known) {
        std::string message = "no series with SeriesInstanceUID " + options.seriesUid + "; the folder has";
        for (std::size_t n = 0; n < loaded.series.size(); ++n)
            message += (n ? ", " : " ") + loaded.series[n].uid + " (" + std::to_string(loaded.series[n].slices) + " slices)";
        return R::failure(message, folder.string());
    }

    std::vector<SliceHeader> slices;
    for (auto& h : scan->images)
        if (h.seriesUid == loaded.selectedSeries) slices.push_back(std::move(h));

    Vec3d normal;
    if (auto checked = checkAndSortSlices(slices, normal); !checked) return R::failureFrom(checked);

    const StoredType stored = *storedTypeOf(slices.front().bitsAllocated, slices.front().pixelRepresentation);
    const Dims dims{slices.front().columns, slices.front().rows, static_cast<int64_t>(slices.size())};
    ScalarType type = outputTypeFor(stored, slices);

    for (int attempt = 0; attempt < 2; ++attempt) {
        const std::string what = "dims " + std::to_string(dims[0]) + "x" + std::to_string(dims[1]) + "x" +
                                 std::to_string(dims[2]) + " " + scalarTypeName(type);
        const auto voxels = static_cast<uint64_t>(dims[0]) * static_cast<uint64_t>(dims[1]) * static_cast<uint64_t>(dims[2]);
        if (auto fits = options.budget.check(voxels, bytesPerVoxel(type), what); !fits)
            return R::failure(fits.errorText(), folder.string());
        auto allocated = Volume::allocate(dims, type, options.budget);
        if (!allocated) return R::failure(allocated.errorText(), folder.string());
        Volume volume = std::move(*allocated);

        bool doesNotFit = false;
        if (auto read = readPixels(folder, slices, stored, volume, options, doesNotFit); !read) return R::failureFrom(read);
        if (doesNotFit && isIntegerType(type)) {
            // A rescaled value is outside the integer type: read again, exactly, as float.
            type = fallbackTypeFor(stored);
            continue;
        }
        setGeometry(volume, slices, normal);
        setMetadataAndWarnings(volume, slices, scan->skipped);
        loaded.volume = std::move(volume);
        return loaded;
    }
    return R::failure("rescaled values fit no supported type", folder.string());
}

}  // namespace detail

// -------------------------------------------------------------------------------------------------
// Writing

namespace {

void putString(gdcm::DataSet& ds, uint16_t group, uint16_t element, const gdcm::VR& vr, std::string value) {
    if (value.size() % 2) value.push_back(vr == gdcm::VR::UI ? '\0' : ' ');
    gdcm::DataElement de(gdcm::Tag(group, element));
    de.SetVR(vr);
    de.SetByteValue(value.data(), static_cast<uint32_t>(value.size()));
    ds.Replace(de);
}

void putUnsignedShort(gdcm::DataSet& ds, uint16_t group, uint16_t element, uint16_t value) {
    const std::array<char, 2> bytes{static_cast<char>(value & 0xff), static_cast<char>(value >> 8)};  // little endian
    gdcm::DataElement de(gdcm::Tag(group, element));
    de.SetVR(gdcm::VR::US);
    de.SetByteValue(bytes.data(), 2);
    ds.Replace(de);
}

std::string generateUid(gdcm::UIDGenerator& generator) {
    const char* uid = generator.Generate();
    return uid ? std::string(uid) : std::string();
}

/// Removes a temporary folder unless it was committed.
class TemporaryFolder {
public:
    explicit TemporaryFolder(fs::path path) : m_path(std::move(path)) {}
    ~TemporaryFolder() {
        if (!m_committed) {
            std::error_code ec;
            fs::remove_all(m_path, ec);
        }
    }
    TemporaryFolder(const TemporaryFolder&) = delete;
    TemporaryFolder& operator=(const TemporaryFolder&) = delete;
    const fs::path& path() const { return m_path; }
    void commit() { m_committed = true; }

private:
    fs::path m_path;
    bool m_committed = false;
};

/// Stored values of slice k: round((value - intercept) / slope), checked against the stored type.
template <class T>
Status storedSlice(const T* values, std::size_t count, double slope, double intercept, std::vector<char>& out, int64_t slice) {
    out.resize(count * sizeof(T));
    T* stored = reinterpret_cast<T*>(out.data());
    if (slope == 1.0 && intercept == 0.0) {
        std::memcpy(stored, values, count * sizeof(T));
        return Ok{};
    }
    constexpr auto lo = static_cast<double>(std::numeric_limits<T>::min());
    constexpr auto hi = static_cast<double>(std::numeric_limits<T>::max());
    for (std::size_t n = 0; n < count; ++n) {
        const double s = std::round((static_cast<double>(values[n]) - intercept) / slope);
        if (!(s >= lo && s <= hi))
            return Status::failure("value " + formatDecimal(static_cast<double>(values[n])) + " in slice " + std::to_string(slice) +
                                   " does not fit the stored type with slope " + formatDecimal(slope) + " and intercept " +
                                   formatDecimal(intercept));
        stored[n] = static_cast<T>(s);
    }
    return Ok{};
}

std::string randomHex(std::mt19937_64& random, int digits) {
    static constexpr char kHex[] = "0123456789abcdef";
    std::string text;
    for (int n = 0; n < digits; ++n) text += kHex[random() % 16];
    return text;
}

}  // namespace

Status writeDicomSeries(const Volume& volume, const std::filesystem::path& folder, const DicomWriteOptions& options) {
    fs::path target = folder;
    if (target.filename().empty()) target = target.parent_path();
    const std::string where = target.string();

    if (volume.empty()) return Status::failure("the volume is empty", where);
    const ScalarType type = volume.scalarType();
    if (type != ScalarType::UInt8 && type != ScalarType::Int16 && type != ScalarType::UInt16)
        return Status::failure(std::string("DICOM series are written from uint8, int16 or uint16 volumes, not ") + scalarTypeName(type),
                               where);
    const Dims& dims = volume.dims();
    if (dims[0] < 1 || dims[1] < 1 || dims[2] < 1 || dims[0] > 65535 || dims[1] > 65535)
        return Status::failure("dims " + std::to_string(dims[0]) + "x" + std::to_string(dims[1]) + "x" + std::to_string(dims[2]) +
                                   " cannot be written as DICOM slices",
                               where);
    if (!(options.rescaleSlope != 0.0) || !std::isfinite(options.rescaleSlope) || !std::isfinite(options.rescaleIntercept))
        return Status::failure("rescale slope must be finite and non-zero", where);

    std::error_code ec;
    if (fs::exists(target, ec)) {
        if (!fs::is_directory(target, ec)) return Status::failure("exists and is not a folder", where);
        if (!fs::is_empty(target, ec)) return Status::failure("exists and is not empty", where);
    }
    const fs::path parent = target.has_parent_path() ? target.parent_path() : fs::path(".");
    fs::create_directories(parent, ec);
    if (ec) return Status::failure("cannot create the parent folder: " + ec.message(), where);

    std::mt19937_64 random(options.shuffleSeed);
    std::random_device device;
    std::mt19937_64 tempRandom((static_cast<uint64_t>(device()) << 32) ^ device());
    TemporaryFolder temporary(parent / ("." + target.filename().string() + ".tmp-" + randomHex(tempRandom, 12)));
    if (!fs::create_directory(temporary.path(), ec) || ec)
        return Status::failure("cannot create a temporary folder: " + (ec ? ec.message() : std::string("it exists")), where);

    initialiseGdcm();
    gdcm::UIDGenerator uids;
    const std::string studyUid = options.studyUid.empty() ? generateUid(uids) : options.studyUid;
    const std::string seriesUid = options.seriesUid.empty() ? generateUid(uids) : options.seriesUid;
    const std::string frameUid = generateUid(uids);

    const VolumeGeometry& g = volume.geometry;
    const Vec3d rowDirection = normalized(g.direction.column(0));
    const Vec3d columnDirection = normalized(g.direction.column(1));
    const Vec3d normal = normalized(cross(rowDirection, columnDirection));
    const double tiltCosine = std::abs(dot(normalized(g.direction.column(2)), normal));
    const double sliceThickness = g.spacingMm[2] * (tiltCosine > 0 ? tiltCosine : 1.0);
    const double tiltDegrees = geom::degreesFromRadians(std::acos(std::clamp(tiltCosine, 0.0, 1.0)));

    const int bits = type == ScalarType::UInt8 ? 8 : 16;
    const bool isSigned = type == ScalarType::Int16;
    const int64_t nz = dims[2];

    std::vector<int64_t> instanceNumbers(static_cast<std::size_t>(nz));
    for (int64_t k = 0; k < nz; ++k) instanceNumbers[static_cast<std::size_t>(k)] = k + 1;
    std::vector<std::string> fileNames(static_cast<std::size_t>(nz));
    if (options.shuffleFileNames) {
        std::shuffle(instanceNumbers.begin(), instanceNumbers.end(), random);
        std::set<std::string> used;
        for (auto& name : fileNames) {
            do name = "slice-" + randomHex(random, 12) + ".dcm";
            while (!used.insert(name).second);
        }
    } else {
        for (int64_t k = 0; k < nz; ++k) {
            std::string number = std::to_string(k + 1);
            if (number.size() < 4) number.insert(0, 4 - number.size(), '0');
            fileNames[static_cast<std::size_t>(k)] = "slice-" + number + ".dcm";
        }
    }

    const auto pixels = static_cast<std::size_t>(dims[0] * dims[1]);
    std::vector<char> stored;
    for (int64_t k = 0; k < nz; ++k) {
        gdcm::Writer writer;
        gdcm::File& file = writer.GetFile();
        file.GetHeader().SetDataSetTransferSyntax(gdcm::TransferSyntax::ExplicitVRLittleEndian);
        gdcm::DataSet& ds = file.GetDataSet();

        putString(ds, 0x0008, 0x0008, gdcm::VR::CS, "DERIVED\\SECONDARY\\AXIAL");
        putString(ds, 0x0008, 0x0016, gdcm::VR::UI, gdcm::MediaStorage::GetMSString(gdcm::MediaStorage::CTImageStorage));
        putString(ds, 0x0008, 0x0018, gdcm::VR::UI, generateUid(uids));
        putString(ds, 0x0008, 0x0020, gdcm::VR::DA, "");
        putString(ds, 0x0008, 0x0030, gdcm::VR::TM, "");
        putString(ds, 0x0008, 0x0050, gdcm::VR::SH, "");
        putString(ds, 0x0008, 0x0060, gdcm::VR::CS, options.modality);
        putString(ds, 0x0008, 0x0070, gdcm::VR::LO, "Isolab");
        putString(ds, 0x0008, 0x0090, gdcm::VR::PN, "");
        putString(ds, 0x0008, 0x1030, gdcm::VR::LO, options.studyDescription);
        putString(ds, 0x0008, 0x103e, gdcm::VR::LO, options.seriesDescription);
        putString(ds, 0x0010, 0x0010, gdcm::VR::PN, options.patientName);
        putString(ds, 0x0010, 0x0020, gdcm::VR::LO, options.patientId);
        putString(ds, 0x0010, 0x0030, gdcm::VR::DA, "");
        putString(ds, 0x0010, 0x0040, gdcm::VR::CS, "");
        putString(ds, 0x0018, 0x0050, gdcm::VR::DS, formatDecimal(sliceThickness));
        putString(ds, 0x0018, 0x1120, gdcm::VR::DS, formatDecimal(std::round(tiltDegrees * 1e6) / 1e6));
        putString(ds, 0x0020, 0x000d, gdcm::VR::UI, studyUid);
        putString(ds, 0x0020, 0x000e, gdcm::VR::UI, seriesUid);
        putString(ds, 0x0020, 0x0010, gdcm::VR::SH, "1");
        putString(ds, 0x0020, 0x0011, gdcm::VR::IS, std::to_string(options.seriesNumber));
        putString(ds, 0x0020, 0x0013, gdcm::VR::IS, std::to_string(instanceNumbers[static_cast<std::size_t>(k)]));
        const Vec3d position = g.slicePosition(k, nz);
        putString(ds, 0x0020, 0x0032, gdcm::VR::DS, formatDecimals({position.x, position.y, position.z}));
        putString(ds, 0x0020, 0x0037, gdcm::VR::DS,
                  formatDecimals({rowDirection.x, rowDirection.y, rowDirection.z, columnDirection.x, columnDirection.y, columnDirection.z}));
        putString(ds, 0x0020, 0x0052, gdcm::VR::UI, frameUid);
        putString(ds, 0x0020, 0x1040, gdcm::VR::LO, "");
        putUnsignedShort(ds, 0x0028, 0x0002, 1);
        putString(ds, 0x0028, 0x0004, gdcm::VR::CS, "MONOCHROME2");
        putUnsignedShort(ds, 0x0028, 0x0010, static_cast<uint16_t>(dims[1]));
        putUnsignedShort(ds, 0x0028, 0x0011, static_cast<uint16_t>(dims[0]));
        // PixelSpacing: between rows (along the column direction, j), then between columns (i).
        putString(ds, 0x0028, 0x0030, gdcm::VR::DS, formatDecimals({g.spacingMm[1], g.spacingMm[0]}));
        putUnsignedShort(ds, 0x0028, 0x0100, static_cast<uint16_t>(bits));
        putUnsignedShort(ds, 0x0028, 0x0101, static_cast<uint16_t>(bits));
        putUnsignedShort(ds, 0x0028, 0x0102, static_cast<uint16_t>(bits - 1));
        putUnsignedShort(ds, 0x0028, 0x0103, isSigned ? 1 : 0);
        putString(ds, 0x0028, 0x1052, gdcm::VR::DS, formatDecimal(options.rescaleIntercept));
        putString(ds, 0x0028, 0x1053, gdcm::VR::DS, formatDecimal(options.rescaleSlope));

        Status converted = volume.visit([&](const auto* data) -> Status {
            using T = std::remove_cv_t<std::remove_pointer_t<decltype(data)>>;
            if constexpr (std::is_same_v<T, uint8_t> || std::is_same_v<T, int16_t> || std::is_same_v<T, uint16_t>) {
                return storedSlice(data + static_cast<std::size_t>(k) * pixels, pixels, options.rescaleSlope,
                                   options.rescaleIntercept, stored, k);
            } else {
                return Status::failure("unsupported type");
            }
        });
        if (!converted) return Status::failure(converted.errorText(), where);
        gdcm::DataElement pixelData(kPixelData);
        pixelData.SetVR(bits == 8 ? gdcm::VR::OB : gdcm::VR::OW);
        if (stored.size() % 2) stored.push_back(0);
        pixelData.SetByteValue(stored.data(), static_cast<uint32_t>(stored.size()));
        ds.Replace(pixelData);

        const fs::path path = temporary.path() / fileNames[static_cast<std::size_t>(k)];
        writer.SetFileName(path.c_str());
        bool written = false;
        try {
            written = writer.Write();
        } catch (const std::exception& e) {
            return Status::failure(std::string("cannot write ") + path.filename().string() + ": " + e.what(), where);
        }
        if (!written) return Status::failure("cannot write " + path.filename().string(), where);
    }

    if (fs::exists(target, ec)) fs::remove(target, ec);  // an empty folder, checked above
    fs::rename(temporary.path(), target, ec);
    if (ec) return Status::failure("cannot move the series into place: " + ec.message(), where);
    temporary.commit();
    return Ok{};
}

}  // namespace isolab::volume
