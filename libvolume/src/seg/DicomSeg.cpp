// A label map as a binary DICOM Segmentation through DCMTK's dcmseg (DicomSeg.h). Frames are
// organised by two dimensions, ReferencedSegmentNumber then ImagePositionPatient, as PS3.3
// C.8.20.2 suggests; each frame carries its own plane position (exact per slice).
#include "isolab/volume/DicomSeg.h"

#include <dcmtk/config/osconfig.h>  // first

#include <dcmtk/dcmdata/dcdeftag.h>
#include <dcmtk/dcmdata/dcuid.h>
#include <dcmtk/dcmfg/fgfracon.h>
#include <dcmtk/dcmfg/fgpixmsr.h>
#include <dcmtk/dcmfg/fgplanor.h>
#include <dcmtk/dcmfg/fgplanpo.h>
#include <dcmtk/dcmfg/fgseg.h>
#include <dcmtk/dcmiod/cielabutil.h>
#include <dcmtk/dcmiod/iodmacro.h>
#include <dcmtk/dcmseg/segdoc.h>
#include <dcmtk/dcmseg/segment.h>

#include <dcmtk/oflog/oflog.h>

#include <cmath>
#include <memory>
#include <mutex>
#include <random>
#include <sstream>


namespace isolab::volume {

namespace {

std::string decimal(double x) {
    // DS: at most 16 characters.
    std::ostringstream s;
    s.precision(10);
    s << (std::abs(x) < 1e-9 ? 0.0 : x);
    return s.str();
}

std::string metadataOr(const Volume& image, const char* key, const std::string& fallback) {
    auto it = image.metadata.find(key);
    return it != image.metadata.end() && !it->second.empty() ? it->second : fallback;
}

std::string newUid() {
    char buffer[100];
    return dcmGenerateUniqueIdentifier(buffer, SITE_INSTANCE_UID_ROOT);
}

Status failure(const OFCondition& c, const std::string& what) { return Status::failure("DICOM SEG: " + what + ": " + c.text()); }

}  // namespace

Status writeDicomSeg(const Volume& labels, const Volume& image, const std::filesystem::path& file, const DicomSegOptions& options) {
    // DCMTK logs to stderr; its conditions come back to the caller instead.
    static std::once_flag quiet;
    std::call_once(quiet, [] { OFLog::configure(OFLogger::FATAL_LOG_LEVEL); });
    if (auto ok = checkLabelMap(image, labels); !ok) return ok;
    const auto& d = labels.dims();
    if (d[0] > 65535 || d[1] > 65535) return Status::failure("DICOM SEG: slices larger than 65535 pixels");
    const std::vector<Label> present = labelsPresent(labels);
    if (present.empty()) return Status::failure("DICOM SEG: the label map has no segment");
    if (present.size() > 65535) return Status::failure("DICOM SEG: more than 65535 segments");

    IODGeneralEquipmentModule::EquipmentInfo equipment("Isolab", "Isolab", "0", "Isolab");
    ContentIdentificationMacro content("1", "SEGMENTATION", options.seriesDescription.substr(0, 64).c_str(), "Isolab^");
    DcmSegmentation* raw = nullptr;
    if (auto c = DcmSegmentation::createBinarySegmentation(raw, static_cast<Uint16>(d[1]), static_cast<Uint16>(d[0]), equipment, content);
        c.bad())
        return failure(c, "cannot create the object");
    std::unique_ptr<DcmSegmentation> seg(raw);

    // Patient, study, frame of reference: the image's (or anonymised ones).
    const std::string patientId = options.anonymise ? "ANON" + std::to_string(std::random_device{}() % 1000000) : metadataOr(image, "PatientID", "ISOLAB");
    seg->getPatient().setPatientName(options.anonymise ? "Anonymous^" : metadataOr(image, "PatientName", "Anonymous^").c_str());
    seg->getPatient().setPatientID(patientId.c_str());
    if (!options.anonymise) {
        seg->getPatient().setPatientBirthDate(metadataOr(image, "PatientBirthDate", "").c_str(), OFFalse);
        seg->getPatient().setPatientSex(metadataOr(image, "PatientSex", "").c_str(), OFFalse);
        seg->getStudy().setStudyDescription(metadataOr(image, "StudyDescription", "").substr(0, 64).c_str(), OFFalse);
        seg->getStudy().setStudyDate(metadataOr(image, "StudyDate", "").c_str(), OFFalse);
        seg->getStudy().setStudyTime(metadataOr(image, "StudyTime", "").c_str(), OFFalse);
    }
    seg->getStudy().setStudyID(options.anonymise ? "1" : metadataOr(image, "StudyID", "1").substr(0, 16).c_str(), OFFalse);
    const std::string study = options.anonymise ? newUid() : metadataOr(image, "StudyInstanceUID", newUid());
    seg->getStudy().setStudyInstanceUID(study.c_str());
    seg->getFrameOfReference().setFrameOfReferenceUID(metadataOr(image, "FrameOfReferenceUID", newUid()).c_str());
    seg->getSeries().setSeriesDescription(options.seriesDescription.substr(0, 64).c_str());
    seg->getSeries().setSeriesNumber(std::to_string(options.seriesNumber).c_str());
    seg->getSeries().setSeriesInstanceUID(newUid().c_str());

    // Shared groups: pixel spacing (rows, columns), slice thickness, orientation.
    const auto& g = labels.geometry;
    FGPixelMeasures measures;
    measures.setPixelSpacing((decimal(g.spacingMm[1]) + "\\" + decimal(g.spacingMm[0])).c_str());
    const double step = d[2] > 1 ? std::abs(dot(g.jacobian(0, d[2]).column(2), g.sliceNormal())) : g.spacingMm[2];
    measures.setSliceThickness(decimal(step).c_str());
    FGPlaneOrientationPatient orientation;
    const Vec3d r = g.direction.column(0), c = g.direction.column(1);
    orientation.setImageOrientationPatient(decimal(r.x).c_str(), decimal(r.y).c_str(), decimal(r.z).c_str(), decimal(c.x).c_str(),
                                           decimal(c.y).c_str(), decimal(c.z).c_str());
    if (auto cond = seg->addForAllFrames(measures); cond.bad()) return failure(cond, "pixel measures");
    if (auto cond = seg->addForAllFrames(orientation); cond.bad()) return failure(cond, "plane orientation");

    // Segments.
    std::vector<Uint16> numberOf(65536, 0);
    for (Label l : present) {
        DicomSegSegment info{l, "Segment " + std::to_string(l), {1, 0, 0}};
        for (const auto& s : options.segments)
            if (s.label == l) info = s;
        if (info.name.empty()) info.name = "Segment " + std::to_string(l);
        CodeSequenceMacro category("85756007", "SCT", "Tissue");
        CodeSequenceMacro type("85756007", "SCT", "Tissue");
        DcmSegment* segment = nullptr;
        if (auto cond = DcmSegment::create(segment, info.name.substr(0, 64).c_str(), category, type, DcmSegTypes::SAT_SEMIAUTOMATIC, "Isolab");
            cond.bad())
            return failure(cond, "segment " + std::to_string(l));
        double L = 0, A = 0, B = 0;
        IODCIELabUtil::rgb2DicomLab(L, A, B, info.colour[0], info.colour[1], info.colour[2]);
        segment->setRecommendedDisplayCIELabValue(static_cast<Uint16>(std::lround(L)), static_cast<Uint16>(std::lround(A)),
                                                  static_cast<Uint16>(std::lround(B)));
        Uint16 number = 0;
        if (auto cond = seg->addSegment(segment, number); cond.bad()) {
            delete segment;
            return failure(cond, "segment " + std::to_string(l));
        }
        numberOf[l] = number;
    }

    // Frames: for each segment, each slice that holds it.
    const int64_t plane = d[0] * d[1];
    const Label* v = labels.dataAs<Label>();
    std::vector<Uint8> pixels(static_cast<std::size_t>(plane));
    FGPlanePosPatient position;
    FGFrameContent frameContent;
    FGSegmentation segmentation;
    int64_t frames = 0;
    for (Label l : present) {
        for (int64_t k = 0; k < d[2]; ++k) {
            const Label* s = v + k * plane;
            bool any = false;
            for (int64_t i = 0; i < plane; ++i) {
                pixels[static_cast<std::size_t>(i)] = s[i] == l ? 1 : 0;
                any |= s[i] == l;
            }
            if (!any) continue;
            const Vec3d p = g.patientFromVoxel(0, 0, static_cast<double>(k));
            position.setImagePositionPatient(decimal(p.x).c_str(), decimal(p.y).c_str(), decimal(p.z).c_str());
            frameContent.setDimensionIndexValues(numberOf[l], 0);
            frameContent.setDimensionIndexValues(static_cast<Uint32>(k + 1), 1);
            segmentation.setReferencedSegmentNumber(numberOf[l]);
            OFVector<FGBase*> perFrame;
            perFrame.push_back(&position);
            perFrame.push_back(&frameContent);
            perFrame.push_back(&segmentation);
            if (auto cond = seg->addFrame(pixels.data(), numberOf[l], perFrame); cond.bad())
                return failure(cond, "frame of segment " + std::to_string(l) + " at slice " + std::to_string(k));
            ++frames;
        }
    }
    const std::string organisation = newUid();
    IODMultiframeDimensionModule& dims = seg->getDimensions();
    dims.addDimensionIndex(DCM_ReferencedSegmentNumber, organisation.c_str(), DCM_SegmentIdentificationSequence, "Segment");
    dims.addDimensionIndex(DCM_ImagePositionPatient, organisation.c_str(), DCM_PlanePositionSequence, "Position");

    // Atomically: to a temporary name beside the file, then renamed.
    const std::filesystem::path folder = file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
    const std::filesystem::path temporary = folder / ("." + file.filename().string() + ".tmp-" + std::to_string(std::random_device{}()));
    std::error_code ec;
    if (auto cond = seg->saveFile(temporary.string().c_str(), EXS_LittleEndianExplicit); cond.bad()) {
        std::filesystem::remove(temporary, ec);
        return failure(cond, "cannot write " + file.string());
    }
    std::filesystem::rename(temporary, file, ec);
    if (ec) {
        std::filesystem::remove(temporary, ec);
        return Status::failure("DICOM SEG: cannot write " + file.string() + ": " + ec.message());
    }
    (void)frames;
    return Ok{};
}

}  // namespace isolab::volume
