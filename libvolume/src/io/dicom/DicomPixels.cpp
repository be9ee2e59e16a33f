#include "io/dicom/DicomPixels.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <optional>
#include <type_traits>

#include <gdcmDataElement.h>
#include <gdcmDataSet.h>
#include <gdcmFile.h>
#include <gdcmImage.h>
#include <gdcmPhotometricInterpretation.h>
#include <gdcmPixelFormat.h>
#include <gdcmReader.h>
#include <gdcmSequenceOfFragments.h>
#include <gdcmTransferSyntax.h>
#include <zlib.h>

#include <fcntl.h>
#include <unistd.h>

#include <mutex>

namespace isolab::volume::dicom {
namespace {

const gdcm::Tag kPixelData(0x7fe0, 0x0010);

std::string bytesText(uint64_t n) { return std::to_string(n) + (n == 1 ? " byte" : " bytes"); }

void swapBytes(char* data, std::size_t bytes, int width) {
    if (width == 2)
        for (std::size_t n = 0; n + 1 < bytes; n += 2) std::swap(data[n], data[n + 1]);
    else if (width == 4)
        for (std::size_t n = 0; n + 3 < bytes; n += 4) {
            std::swap(data[n], data[n + 3]);
            std::swap(data[n + 1], data[n + 2]);
        }
}

/// Keeps BitsStored bits ending at HighBit and sign-extends them for signed data.
template <class T>
void fixBits(T* values, std::size_t count, int bitsStored, int highBit, bool isSigned) {
    using U = std::make_unsigned_t<T>;
    constexpr int width = 8 * sizeof(T);
    const int shift = highBit + 1 - bitsStored;
    if (bitsStored == width && shift == 0) return;
    const uint64_t mask = bitsStored >= 64 ? ~uint64_t{0} : (uint64_t{1} << bitsStored) - 1;
    const uint64_t signBit = uint64_t{1} << (bitsStored - 1);
    for (std::size_t n = 0; n < count; ++n) {
        uint64_t v = (static_cast<uint64_t>(static_cast<U>(values[n])) >> shift) & mask;
        if (isSigned && (v & signBit)) v |= ~mask;  // two's complement of bitsStored bits
        values[n] = static_cast<T>(static_cast<U>(v));
    }
}

void fixAllBits(const DicomObject& o, char* data, std::size_t bytes, int bitsStored, int highBit) {
    const bool isSigned = o.pixelRepresentation == 1;
    switch (o.bitsAllocated) {
    case 8: fixBits(reinterpret_cast<uint8_t*>(data), bytes, bitsStored, highBit, isSigned); break;
    case 16: fixBits(reinterpret_cast<uint16_t*>(data), bytes / 2, bitsStored, highBit, isSigned); break;
    case 32: fixBits(reinterpret_cast<uint32_t*>(data), bytes / 4, bitsStored, highBit, isSigned); break;
    default: break;
    }
}

/// GDCM's JPEG codec first tries libjpeg's 8-bit decoder on 12-bit streams, and libjpeg prints
/// "Unsupported JPEG data precision 12" on stderr before GDCM switches to the 12-bit one. The CLI's
/// contract is one line on stderr, so while a JPEG stream is decoded file descriptor 2 points at
/// /dev/null (shared by the decoding threads, restored by the last one out).
class SilencedStderr {
public:
    SilencedStderr() {
        std::lock_guard lock(mutex());
        if (count()++ == 0) {
            std::fflush(stderr);
            saved() = ::dup(2);
            const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
            if (null >= 0) {
                ::dup2(null, 2);
                ::close(null);
            }
        }
    }
    ~SilencedStderr() {
        std::lock_guard lock(mutex());
        if (--count() == 0 && saved() >= 0) {
            ::dup2(saved(), 2);
            ::close(saved());
            saved() = -1;
        }
    }
    SilencedStderr(const SilencedStderr&) = delete;
    SilencedStderr& operator=(const SilencedStderr&) = delete;

private:
    static std::mutex& mutex() { static std::mutex m; return m; }
    static int& count() { static int n = 0; return n; }
    static int& saved() { static int fd = -1; return fd; }
};

bool isJpeg(const std::string& ts) {
    return ts == "1.2.840.10008.1.2.4.50" || ts == "1.2.840.10008.1.2.4.51" || ts == "1.2.840.10008.1.2.4.57" ||
           ts == "1.2.840.10008.1.2.4.70";
}

bool isJpeg2000(const std::string& ts) {
    return ts == "1.2.840.10008.1.2.4.90" || ts == "1.2.840.10008.1.2.4.91" || ts == "1.2.840.10008.1.2.4.92" ||
           ts == "1.2.840.10008.1.2.4.93";
}

struct CodestreamInfo {
    bool isSigned = false;
    int precision = 0;
};

/// The first component's signedness and precision from a JPEG 2000 codestream's SIZ marker
/// (ISO 15444-1 A.5.1): Ssiz bit 7 is the sign, bits 0-6 the precision minus one.
std::optional<CodestreamInfo> jpeg2000Info(const gdcm::DataElement& pixelData) {
    const gdcm::SequenceOfFragments* fragments = pixelData.GetSequenceOfFragments();
    if (!fragments || fragments->GetNumberOfFragments() == 0) return std::nullopt;
    const gdcm::ByteValue* bv = fragments->GetFragment(0).GetByteValue();
    if (!bv || !bv->GetPointer()) return std::nullopt;
    const auto* p = reinterpret_cast<const unsigned char*>(bv->GetPointer());
    const std::size_t n = bv->GetLength();
    const std::size_t searchEnd = std::min<std::size_t>(n, 4096);
    for (std::size_t i = 0; i + 4 <= searchEnd; ++i) {
        if (p[i] == 0xff && p[i + 1] == 0x4f && p[i + 2] == 0xff && p[i + 3] == 0x51) {
            // SOC, SIZ: marker(2) Lsiz(2) Rsiz(2) 8 x 4 bytes, Csiz(2), then Ssiz of component 0.
            const std::size_t ssiz = i + 2 + 2 + 2 + 2 + 32 + 2;
            if (ssiz >= n) return std::nullopt;
            return CodestreamInfo{(p[ssiz] & 0x80) != 0, (p[ssiz] & 0x7f) + 1};
        }
    }
    return std::nullopt;
}

bool isJpegLs(const std::string& ts) { return ts == "1.2.840.10008.1.2.4.80" || ts == "1.2.840.10008.1.2.4.81"; }

/// GDCM's JPEG and JPEG-LS paths assert (end the process) on some damaged streams: one whose
/// header stops before its scan, or whose frame decodes to more bytes than the header's frame
/// holds. So each frame's markers are walked first (ISO 10918-1 B.1, ISO 14495-1 C.2): SOI, marker
/// segments up to the start of scan, whose frame header (SOFn, or SOF55 for JPEG-LS: Lf, P, Y, X,
/// Nf) must agree with Columns, Rows and SamplesPerPixel, its precision fitting BitsAllocated.
Status checkJpegFrames(const DicomObject& o, const gdcm::SequenceOfFragments& fragments, bool jpegLs) {
    const std::string where = o.path.string();
    const auto damaged = [&](const std::string& what) { return Status::failure(std::string(jpegLs ? "JPEG-LS" : "JPEG") + " stream damaged: " + what, where); };
    for (unsigned n = 0; n < fragments.GetNumberOfFragments(); ++n) {
        const gdcm::ByteValue* bv = fragments.GetFragment(n).GetByteValue();
        if (!bv || !bv->GetPointer() || bv->GetLength() < 2) continue;
        const auto* p = reinterpret_cast<const unsigned char*>(bv->GetPointer());
        const std::size_t size = bv->GetLength();
        if (p[0] != 0xff || p[1] != 0xd8) continue;  // a continuation fragment
        bool frameHeader = false;
        // A header split over fragments (legal, rare) is left to the decoder.
        const bool continued = n + 1 < fragments.GetNumberOfFragments();
        std::size_t i = 2;
        while (true) {
            while (i < size && p[i] == 0xff && i + 1 < size && p[i + 1] == 0xff) ++i;  // fill bytes
            if (i + 4 > size) {
                if (continued) break;
                return damaged("the header ends before the start of scan");
            }
            if (p[i] != 0xff) return damaged("a marker was expected at byte " + std::to_string(i));
            const int marker = p[i + 1];
            const std::size_t length = static_cast<std::size_t>(p[i + 2] << 8 | p[i + 3]);
            if (length < 2) return damaged("marker segment " + std::to_string(marker) + " has length " + std::to_string(length));
            if (i + 2 + length > size) {
                if (continued) break;
                return damaged("marker segment " + std::to_string(marker) + " runs past the fragment");
            }
            const bool sof = jpegLs ? marker == 0xf7 : (marker >= 0xc0 && marker <= 0xcf && marker != 0xc4 && marker != 0xc8 && marker != 0xcc);
            if (sof) {
                if (length < 8) return damaged("a frame header too short");
                const int precision = p[i + 4];
                const int64_t rows = p[i + 5] << 8 | p[i + 6], columns = p[i + 7] << 8 | p[i + 8], components = p[i + 9];
                if (rows != o.rows || columns != o.columns || components != o.samplesPerPixel || precision < 2 || precision > 16 ||
                    (precision > 8 && o.bitsAllocated < 16))
                    return Status::failure(std::string(jpegLs ? "the JPEG-LS" : "the JPEG") + " stream holds " + std::to_string(columns) + " x " +
                                               std::to_string(rows) + " x " + std::to_string(components) + " samples of " +
                                               std::to_string(precision) + " bits; the header says " + std::to_string(o.columns) + " x " +
                                               std::to_string(o.rows) + " x " + std::to_string(o.samplesPerPixel) + " of " +
                                               std::to_string(o.bitsAllocated) + " bits allocated",
                                           where);
                frameHeader = true;
            }
            if (marker == 0xda) {  // start of scan: the entropy-coded data follows
                if (!frameHeader) return damaged("a scan without a frame header");
                break;
            }
            i += 2 + length;
        }
    }
    return Ok{};
}

Status readNative(const DicomObject& o, char* destination, std::size_t bytes) {
    const std::string where = o.path.string();
    if (o.pixelDataLength < bytes)
        return Status::failure("pixel data truncated: " + bytesText(bytes) + " needed, " + bytesText(o.pixelDataLength) + " present (" +
                                   bytesText(bytes - o.pixelDataLength) + " missing)",
                               where);
    std::ifstream in(o.path, std::ios::binary);
    if (!in) return Status::failure("cannot open the file", where);
    in.seekg(static_cast<std::streamoff>(o.pixelDataOffset));
    in.read(destination, static_cast<std::streamsize>(bytes));
    const auto got = static_cast<std::size_t>(std::max<std::streamsize>(in.gcount(), 0));
    if (got != bytes)
        return Status::failure("pixel data truncated: " + bytesText(bytes) + " needed, the file holds " + bytesText(got) + " (" +
                                   bytesText(bytes - got) + " missing)",
                               where);
    if (o.bigEndian && o.bitsAllocated > 8) swapBytes(destination, bytes, static_cast<int>(o.bitsAllocated / 8));
    return Ok{};
}

/// Reads the items of encapsulated pixel data (PS3.5 A.4) from the file, from the value's first
/// byte: the Basic Offset Table, then the fragments, up to the sequence delimiter. GDCM's full
/// reader is not used: on a truncated file its recovery path asserts (and ends the process).
Result<gdcm::DataElement> readEncapsulated(const DicomObject& o) {
    using R = Result<gdcm::DataElement>;
    const std::string where = o.path.string();
    std::ifstream in(o.path, std::ios::binary);
    if (!in) return R::failure("cannot open the file", where);
    std::error_code ec;
    const uint64_t fileSize = std::filesystem::file_size(o.path, ec);
    uint64_t at = o.pixelDataOffset;
    gdcm::SmartPointer<gdcm::SequenceOfFragments> fragments = new gdcm::SequenceOfFragments;
    std::vector<char> bytes;
    for (int item = 0;; ++item) {
        if (at + 8 > fileSize)
            return R::failure("pixel data truncated: the file ends inside the compressed pixel data (no sequence delimiter)", where);
        unsigned char head[8];
        in.seekg(static_cast<std::streamoff>(at));
        in.read(reinterpret_cast<char*>(head), 8);
        if (in.gcount() != 8) return R::failure("pixel data truncated: the file ends inside the compressed pixel data", where);
        const unsigned group = head[0] | (head[1] << 8), element = head[2] | (head[3] << 8);
        const uint32_t length = uint32_t(head[4]) | uint32_t(head[5]) << 8 | uint32_t(head[6]) << 16 | uint32_t(head[7]) << 24;
        at += 8;
        if (group == 0xfffe && element == 0xe0dd) break;
        if (group != 0xfffe || element != 0xe000)
            return R::failure("malformed compressed pixel data: an item was expected at byte " + std::to_string(at - 8), where);
        if (length == 0xffffffffu) return R::failure("malformed compressed pixel data: a fragment of undefined length", where);
        if (at + length > fileSize)
            return R::failure("pixel data truncated: fragment " + std::to_string(item) + " needs " + bytesText(length) + ", the file holds " +
                                  bytesText(fileSize - at) + " (" + bytesText(at + length - fileSize) + " missing)",
                              where);
        bytes.resize(length);
        in.read(bytes.data(), static_cast<std::streamsize>(length));
        if (static_cast<uint64_t>(in.gcount()) != length) return R::failure("pixel data truncated: cannot read fragment " + std::to_string(item), where);
        if (item == 0) {
            fragments->GetTable().SetByteValue(bytes.data(), length);  // the Basic Offset Table
        } else {
            gdcm::Fragment fragment;
            fragment.SetByteValue(bytes.data(), length);
            fragments->AddFragment(fragment);
        }
        at += length;
    }
    if (fragments->GetNumberOfFragments() == 0) return R::failure("compressed pixel data holds no fragments", where);
    gdcm::DataElement pixelData(kPixelData);
    pixelData.SetValue(*fragments);
    pixelData.SetVLToUndefined();  // asserts unless the VR is still unset: set OB afterwards
    pixelData.SetVR(gdcm::VR::OB);
    return pixelData;
}

/// A deflated data set (PS3.5 A.5) must inflate to its end before GDCM parses it: a truncated
/// stream would send GDCM's reader into its asserting recovery path.
Status checkDeflateStream(const DicomObject& o) {
    const std::string where = o.path.string();
    std::ifstream in(o.path, std::ios::binary);
    std::vector<char> all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    // The deflated data starts after the file meta group (explicit VR little endian, group 0002).
    std::size_t at = (all.size() >= 132 && std::memcmp(all.data() + 128, "DICM", 4) == 0) ? 132 : 0;
    while (at + 8 <= all.size()) {
        const auto* p = reinterpret_cast<const unsigned char*>(all.data() + at);
        if ((p[0] | (p[1] << 8)) != 0x0002) break;
        const std::string vr(all.data() + at + 4, 2);
        const bool longForm = vr == "OB" || vr == "OW" || vr == "OF" || vr == "SQ" || vr == "UT" || vr == "UN";
        const uint64_t length = longForm ? (at + 12 <= all.size() ? (uint64_t(p[8]) | uint64_t(p[9]) << 8 | uint64_t(p[10]) << 16 | uint64_t(p[11]) << 24) : 0)
                                         : (uint64_t(p[6]) | uint64_t(p[7]) << 8);
        at += (longForm ? 12 : 8) + length;
    }
    if (at >= all.size()) return Status::failure("deflated data set is empty or truncated", where);
    z_stream z{};
    if (inflateInit2(&z, -MAX_WBITS) != Z_OK) return Status::failure("cannot inflate the data set", where);
    z.next_in = reinterpret_cast<Bytef*>(all.data() + at);
    z.avail_in = static_cast<uInt>(all.size() - at);
    std::vector<Bytef> sink(1 << 16);
    int status = Z_OK;
    while (status == Z_OK) {
        z.next_out = sink.data();
        z.avail_out = static_cast<uInt>(sink.size());
        status = inflate(&z, Z_NO_FLUSH);
        if (status == Z_BUF_ERROR && z.avail_in == 0) break;
    }
    inflateEnd(&z);
    if (status != Z_STREAM_END) return Status::failure("pixel data truncated: the deflated data set ends early or is damaged", where);
    return Ok{};
}

Status readThroughGdcm(const DicomObject& o, char* destination, std::size_t bytes, std::vector<std::string>& warnings,
                       int& bitsStored, int& highBit) {
    const std::string where = o.path.string();
    if (o.deflated) {
        // Deflated (inflated by GDCM's reader) native data.
        if (auto ok = checkDeflateStream(o); !ok) return ok;
        gdcm::Reader reader;
        reader.SetFileName(o.path.c_str());
        if (!reader.Read()) return Status::failure("cannot read the pixel data (damaged file)", where);
        const gdcm::DataSet& ds = reader.GetFile().GetDataSet();
        if (!ds.FindDataElement(kPixelData)) return Status::failure("no pixel data", where);
        const gdcm::ByteValue* bv = ds.GetDataElement(kPixelData).GetByteValue();
        const std::size_t have = bv ? static_cast<std::size_t>(bv->GetLength()) : 0;
        if (have < bytes)
            return Status::failure("pixel data truncated: " + bytesText(bytes) + " needed, " + bytesText(have) + " present (" +
                                       bytesText(bytes - have) + " missing)",
                                   where);
        std::memcpy(destination, bv->GetPointer(), bytes);
        return Ok{};
    }
    auto element = readEncapsulated(o);
    if (!element) return Status::failureFrom(element);
    const gdcm::DataElement& pixelData = *element;
    const gdcm::TransferSyntax ts = gdcm::TransferSyntax::GetTSType(o.transferSyntax.c_str());
    if (o.planarConfiguration != 0 && o.planarConfiguration != 1)
        return Status::failure("PlanarConfiguration " + std::to_string(o.planarConfiguration) + " is neither 0 nor 1", where);
    if (isJpegLs(o.transferSyntax) || isJpeg(o.transferSyntax))
        if (const gdcm::SequenceOfFragments* fragments = pixelData.GetSequenceOfFragments())
            if (auto ok = checkJpegFrames(o, *fragments, isJpegLs(o.transferSyntax)); !ok) return ok;

    gdcm::Image image;
    image.SetNumberOfDimensions(o.frames > 1 ? 3 : 2);
    image.SetDimension(0, static_cast<unsigned>(o.columns));
    image.SetDimension(1, static_cast<unsigned>(o.rows));
    if (o.frames > 1) image.SetDimension(2, static_cast<unsigned>(o.frames));
    image.SetPixelFormat(gdcm::PixelFormat(static_cast<unsigned short>(o.samplesPerPixel), static_cast<unsigned short>(o.bitsAllocated),
                                           static_cast<unsigned short>(o.bitsStored), static_cast<unsigned short>(o.highBit),
                                           static_cast<unsigned short>(o.pixelRepresentation)));
    gdcm::PhotometricInterpretation::PIType pi = gdcm::PhotometricInterpretation::GetPIType(o.photometric.c_str());
    if (pi == gdcm::PhotometricInterpretation::UNKNOWN || pi == gdcm::PhotometricInterpretation::PI_END)
        pi = gdcm::PhotometricInterpretation::MONOCHROME2;
    image.SetPhotometricInterpretation(pi);
    image.SetPlanarConfiguration(static_cast<unsigned>(o.planarConfiguration));
    image.SetTransferSyntax(ts);
    image.SetDataElement(pixelData);
    if (image.GetBufferLength() != bytes)
        return Status::failure("the decoder expects " + bytesText(image.GetBufferLength()) + " for " + bytesText(bytes) + " of frames", where);
    bool decoded = false;
    if (isJpeg(o.transferSyntax)) {
        SilencedStderr quiet;
        decoded = image.GetBuffer(destination);
    } else {
        decoded = image.GetBuffer(destination);
    }
    if (!decoded)
        return Status::failure(std::string("cannot decode the ") + (gdcm::TransferSyntax::GetTSString(ts) ? gdcm::TransferSyntax::GetTSString(ts) : "compressed") +
                                   " pixel data (damaged or truncated)",
                               where);

    if (isJpeg2000(o.transferSyntax)) {
        if (const auto info = jpeg2000Info(pixelData)) {
            // PS3.5 8.2.4: Pixel Representation governs. A codestream that stored signed values as
            // unsigned p-bit numbers holds their two's complement: sign-extend from p bits.
            const int bits = std::min(info->precision, static_cast<int>(o.bitsStored));
            if (o.pixelRepresentation == 1 && !info->isSigned && bits >= 2) {
                warnings.push_back("JPEG 2000 codestream is unsigned (" + std::to_string(info->precision) +
                                   " bits) but PixelRepresentation is 1: values read as " + std::to_string(bits) +
                                   "-bit two's complement");
                bitsStored = bits;
                highBit = bits - 1;
            } else if (o.pixelRepresentation == 0 && info->isSigned) {
                return Status::failure("JPEG 2000 codestream holds signed values but PixelRepresentation is 0 (unsigned)", where);
            }
        }
    }
    return Ok{};
}

}  // namespace

Status decodeStoredFrames(const DicomObject& o, char* destination, std::size_t bytes, std::vector<std::string>& warnings) {
    const std::string where = o.path.string();
    if (o.frames < 1 || o.frameBytes() <= 0 || bytes != static_cast<std::size_t>(o.frames) * static_cast<std::size_t>(o.frameBytes()))
        return Status::failure("internal: pixel buffer size does not match the frames", where);
    int bitsStored = static_cast<int>(o.bitsStored), highBit = static_cast<int>(o.highBit);
    try {
        if (!o.encapsulated && !o.deflated) {
            if (auto ok = readNative(o, destination, bytes); !ok) return ok;
        } else if (auto ok = readThroughGdcm(o, destination, bytes, warnings, bitsStored, highBit); !ok) {
            return ok;
        }
    } catch (const std::exception& e) {
        return Status::failure(std::string("cannot decode the pixel data: ") + e.what(), where);
    } catch (...) {
        return Status::failure("cannot decode the pixel data", where);
    }
    fixAllBits(o, destination, bytes, bitsStored, highBit);
    return Ok{};
}

}  // namespace isolab::volume::dicom
