// The DICOM SEG export (DicomSeg.h) read back by a second reader, DCMTK's own dcmseg loader, frame
// by frame through each frame's ImagePositionPatient, and checked against the standard by
// dicom3tools' dciodvfy (PS3.3 IOD validation).
#include <catch2/catch.hpp>

#include <dcmtk/config/osconfig.h>

#include <dcmtk/dcmfg/fgplanpo.h>
#include <dcmtk/dcmfg/fgseg.h>
#include <dcmtk/dcmseg/segdoc.h>
#include <dcmtk/dcmseg/segment.h>
#include <dcmtk/dcmseg/segutils.h>

#include <cmath>
#include <memory>

#include "RunProcess.h"
#include "TempDir.h"
#include "TestSupport.h"
#include "isolab/volume/DicomSeg.h"

using namespace isolab;
using geom::Vec3d;
using volume::Label;

namespace {

constexpr double kPi = 3.14159265358979323846;

/// A 40 x 36 grid of 0.8 x 0.9 mm, slices 2 mm apart tilted by @p tilt degrees, slices @p gaps removed;
/// a ball of label 1 with a smaller ball of label 2 inside and one voxel of label 7.
std::pair<volume::Volume, volume::Volume> phantom(double tilt, const std::vector<int64_t>& gaps) {
    const int64_t full = 24;
    auto image = volume::Volume::allocate({40, 36, full - static_cast<int64_t>(gaps.size())}, volume::ScalarType::Int16);
    REQUIRE(image);
    auto& g = image->geometry;
    const double t = tilt * kPi / 180;
    g.spacingMm = {0.8, 0.9, 2.0 / std::cos(t)};
    g.direction = geom::Mat3d::fromColumns({1, 0, 0}, {0, 1, 0}, geom::normalized(Vec3d{0, std::sin(t), std::cos(t)}));
    g.originMm = {-15.6, -15.75 - 11.5 * 2 * std::tan(t), -23};
    if (!gaps.empty())
        for (int64_t k = 0; k < full; ++k)
            if (std::find(gaps.begin(), gaps.end(), k) == gaps.end()) g.slicePositionsMm.push_back(g.originMm + g.direction.column(2) * (g.spacingMm[2] * double(k)));
    image->metadata = {{"PatientName", "Test^Patient"}, {"PatientID", "P123"}, {"StudyInstanceUID", "1.2.826.0.1.3680043.9.7.99"},
                       {"FrameOfReferenceUID", "1.2.826.0.1.3680043.9.7.98"}};
    test::fillFromPatient<int16_t>(*image, [](const Vec3d& p) { return geom::norm(p) < 12 ? 100.0 : 0.0; });
    auto labels = volume::makeLabelMap(*image);
    REQUIRE(labels);
    volume::thresholdInto(*image, *labels, 50, 200, 1);
    volume::paint(*labels, {{2, 1, 0}, 5, std::nullopt}, 2);
    labels->dataAs<Label>()[labels->index(3, 3, 3)] = 7;
    return {std::move(*image), std::move(*labels)};
}

/// The label map DCMTK reads back from @p file, each frame put on the slice its position names.
volume::Volume readBack(const std::filesystem::path& file, const volume::Volume& image, std::vector<std::string>& names) {
    DcmSegmentation* raw = nullptr;
    REQUIRE(DcmSegmentation::loadFile(file.string().c_str(), raw).good());
    std::unique_ptr<DcmSegmentation> seg(raw);
    auto labels = volume::makeLabelMap(image);
    REQUIRE(labels);
    const auto& d = image.dims();
    const Vec3d n = image.geometry.sliceNormal();
    for (std::size_t s = 1; s <= seg->getNumberOfSegments(); ++s) {
        OFString label;
        REQUIRE(seg->getSegment(s));
        seg->getSegment(s)->getSegmentLabel(label);
        names.emplace_back(label.c_str());
    }
    for (std::size_t f = 0; f < seg->getNumberOfFrames(); ++f) {
        OFBool perFrame = OFFalse;
        auto* position = dynamic_cast<FGPlanePosPatient*>(seg->getFunctionalGroups().get(static_cast<Uint32>(f), DcmFGTypes::EFG_PLANEPOSPATIENT, perFrame));
        auto* segment = dynamic_cast<FGSegmentation*>(seg->getFunctionalGroups().get(static_cast<Uint32>(f), DcmFGTypes::EFG_SEGMENTATION, perFrame));
        REQUIRE(position);
        REQUIRE(segment);
        Float64 x = 0, y = 0, z = 0;
        REQUIRE(position->getImagePositionPatient(x, y, z).good());
        Uint16 number = 0;
        REQUIRE(segment->getReferencedSegmentNumber(number).good());
        // The segment's label is the number in its name ("Segment 7").
        const std::string& name = names.at(number - 1u);
        const auto label = static_cast<Label>(std::stoi(name.substr(name.rfind(' ') + 1)));
        // The slice whose position this is: exactly one matches (to 1e-3 mm).
        int64_t slice = -1;
        for (int64_t k = 0; k < d[2]; ++k)
            if (geom::norm(image.geometry.patientFromVoxel(0, 0, double(k)) - Vec3d{x, y, z}) < 1e-3) slice = k;
        REQUIRE(slice >= 0);
        (void)n;
        std::unique_ptr<DcmIODTypes::Frame> pixels(DcmSegUtils::unpackBinaryFrame(seg->getFrame(f), static_cast<Uint16>(d[1]), static_cast<Uint16>(d[0])));
        REQUIRE(pixels);
        for (int64_t j = 0; j < d[1]; ++j)
            for (int64_t i = 0; i < d[0]; ++i)
                if (pixels->pixData[j * d[0] + i]) labels->dataAs<Label>()[labels->index(i, j, slice)] = label;
    }
    return std::move(*labels);
}

}  // namespace

TEST_CASE("A label map written as DICOM SEG reads back voxel for voxel through each frame's position", "[segmentation][dicomseg]") {
    for (auto [name, tilt, gaps] : {std::tuple{"axial", 0.0, std::vector<int64_t>{}}, std::tuple{"tilted", 17.0, std::vector<int64_t>{}},
                                    std::tuple{"gapped", 0.0, std::vector<int64_t>{9, 10}}}) {
        SECTION(name) {
            auto [image, labels] = phantom(tilt, gaps);
            test::TempDir dir;
            const auto file = dir / "seg.dcm";
            volume::DicomSegOptions options;
            options.segments = {{1, "Segment 1", {1, 0, 0}}, {2, "Segment 2", {0, 1, 0}}, {7, "Segment 7", {0, 0, 1}}};
            REQUIRE(volume::writeDicomSeg(labels, image, file, options));
            std::vector<std::string> names;
            const auto back = readBack(file, image, names);
            CHECK(names == std::vector<std::string>{"Segment 1", "Segment 2", "Segment 7"});
            const Label* a = labels.dataAs<Label>();
            const Label* b = back.dataAs<Label>();
            CHECK(std::equal(a, a + labels.voxelCount(), b));
            // The standard's validator finds no error in it.
            const auto check = test::runProcess("dciodvfy", {file.string()});
            INFO(check.out << check.err);
            CHECK((check.out + check.err).find("Error") == std::string::npos);
        }
    }
}

TEST_CASE("DICOM SEG keeps the patient, or anonymises it, and refuses what it cannot hold", "[segmentation][dicomseg]") {
    auto [image, labels] = phantom(0, {});
    test::TempDir dir;
    const auto kept = dir / "kept.dcm", anonymous = dir / "anon.dcm";
    REQUIRE(volume::writeDicomSeg(labels, image, kept));
    volume::DicomSegOptions options;
    options.anonymise = true;
    REQUIRE(volume::writeDicomSeg(labels, image, anonymous, options));
    auto patientOf = [](const std::filesystem::path& file) {
        DcmSegmentation* raw = nullptr;
        REQUIRE(DcmSegmentation::loadFile(file.string().c_str(), raw).good());
        std::unique_ptr<DcmSegmentation> seg(raw);
        OFString name, id, study, frame;
        seg->getPatient().getPatientName(name);
        seg->getPatient().getPatientID(id);
        seg->getStudy().getStudyInstanceUID(study);
        seg->getFrameOfReference().getFrameOfReferenceUID(frame);
        return std::array<std::string, 4>{name.c_str(), id.c_str(), study.c_str(), frame.c_str()};
    };
    const auto a = patientOf(kept), b = patientOf(anonymous);
    CHECK(a[0] == "Test^Patient");
    CHECK(a[1] == "P123");
    CHECK(a[2] == "1.2.826.0.1.3680043.9.7.99");
    CHECK(b[0] == "Anonymous^");
    CHECK(b[1] != "P123");
    CHECK(b[2] != a[2]);
    CHECK(b[3] == a[3]);  // same patient coordinates

    auto empty = volume::makeLabelMap(image);
    REQUIRE(empty);
    auto refused = volume::writeDicomSeg(*empty, image, dir / "empty.dcm");
    REQUIRE_FALSE(refused);
    CHECK_THAT(refused.errorText(), Catch::Contains("no segment"));
    CHECK_FALSE(std::filesystem::exists(dir / "empty.dcm"));
    auto [other, otherLabels] = phantom(17, {});
    CHECK_FALSE(volume::writeDicomSeg(otherLabels, image, dir / "other.dcm"));
    // A folder that does not exist: a clear error, nothing left behind.
    auto missing = volume::writeDicomSeg(labels, image, dir / "no" / "such" / "seg.dcm");
    REQUIRE_FALSE(missing);
    CHECK_THAT(missing.errorText(), Catch::Contains("seg.dcm"));
}
