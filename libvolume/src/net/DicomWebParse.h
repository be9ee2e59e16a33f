#pragma once
// The pure parsing half of DICOMweb (DicomWeb.cpp), bytes in, records out, no network: the QIDO-RS
// answer (application/dicom+json, the DICOM JSON model of PS3.18 F.2) mapped to study and series
// records, as qidoStudies/qidoSeries do after the GET. The WADO-RS multipart/related split is
// parseMultipart (isolab/volume/DicomNetwork.h). Internal: for the tests and the fuzz target.
#include <string>
#include <vector>

#include "isolab/volume/DicomNetwork.h"

namespace isolab::volume::net {

/// A QIDO-RS answer body as study records (sorted by UID): an empty body is no match; a body that
/// is not a JSON array fails ("the answer is not a JSON array"); entries that are not objects are
/// skipped; absent or unreadable attributes are empty (counts -1).
Result<std::vector<RemoteStudy>> studiesFromQidoJson(const std::string& body);
/// The same at the series level; @p studyUid is the study of a series without StudyInstanceUID.
Result<std::vector<RemoteSeries>> seriesFromQidoJson(const std::string& body, const std::string& studyUid = {});

}  // namespace isolab::volume::net
