// Writing a volume as a DICOM series with GDCM: one file per slice, exact positions (tilt and gaps
// kept), written into a temporary folder that is renamed into place.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <system_error>
#include <type_traits>
#include <vector>

#include <gdcmDataElement.h>
#include <gdcmDataSet.h>
#include <gdcmFile.h>
#include <gdcmMediaStorage.h>
#include <gdcmTag.h>
#include <gdcmTransferSyntax.h>
#include <gdcmUIDGenerator.h>
#include <gdcmVR.h>
#include <gdcmWriter.h>

#include "io/dicom/DicomObject.h"
#include "io/dicom/DicomText.h"
#include "isolab/volume/VolumeIO.h"

namespace isolab::volume {

namespace {
namespace fs = std::filesystem;
using dicom::formatDecimal;
using dicom::formatDecimals;
using dicom::initialiseGdcm;
using geom::cross;
using geom::dot;
using geom::normalized;
const gdcm::Tag kPixelData(0x7fe0, 0x0010);
}  // namespace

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
