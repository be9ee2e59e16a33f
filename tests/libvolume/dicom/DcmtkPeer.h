#pragma once
// DCMTK as the second reader of the DICOM tests: one DicomImage, with every decoder DCMTK has
// (JPEG, JPEG-LS, RLE) registered and colour support (dcmimage) linked in.

#include <catch2/catch.hpp>

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dcrledrg.h>
#include <dcmtk/dcmimage/diregist.h>
#include <dcmtk/dcmimgle/dcmimage.h>
#include <dcmtk/dcmjpeg/djdecode.h>
#include <dcmtk/dcmjpls/djdecode.h>

#include <filesystem>
#include <memory>

namespace isolab::test {

/// DCMTK's image of a file; the test fails when DCMTK cannot read it.
inline std::unique_ptr<DicomImage> dcmtkImage(const std::filesystem::path& file) {
    static const bool registered = [] {
        DJDecoderRegistration::registerCodecs();
        DJLSDecoderRegistration::registerCodecs();
        DcmRLEDecoderRegistration::registerCodecs();
        return true;
    }();
    (void)registered;
    auto image = std::make_unique<DicomImage>(file.c_str());
    INFO("DCMTK: " << file << " status " << DicomImage::getString(image->getStatus()));
    REQUIRE(image->getStatus() == EIS_Normal);
    return image;
}

}  // namespace isolab::test
