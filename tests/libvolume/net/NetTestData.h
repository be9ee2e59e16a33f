#pragma once
// The PACS the network tests share: one Orthanc started once per test run and filled with three
// data-synth series in two studies of two patients, and what the tests compare against.
#include <filesystem>
#include <string>

#include "OrthancServer.h"
#include "isolab/volume/DicomNetwork.h"
#include "isolab/volume/VolumeIO.h"

namespace isolab::test {

struct SeriesTruth {
    std::string patientId, patientName, studyUid, studyDescription, seriesUid, seriesDescription, modality;
    int seriesNumber = 0;
    int slices = 0;
    std::filesystem::path folder;  ///< the files as written (and uploaded)
    std::string studyDate = {};    ///< YYYYMMDD, added to the files when set
};

struct SharedPacs {
    OrthancServer server;
    TempDir data;
    SeriesTruth ct, mr, other;  ///< ct and mr: one study of ISOLAB0001; other: ISOLAB0002
    std::string error;          ///< why it is not ready (empty: ready)
};

/// The shared, filled Orthanc (started on first use); REQUIREs it is ready.
SharedPacs& sharedPacs();

/// Writes a data-synth series (sphere, int16, anisotropic) as DICOM into @p truth.folder.
void writeSeries(SeriesTruth& truth, int slices, double radiusMm);

/// REQUIREs that @p folder reads back to the same voxels and geometry as @p truth.folder.
void requireSameVolume(const std::filesystem::path& folder, const SeriesTruth& truth);

/// Waits long enough never to be hit in a passing run, so that a failing one never hangs.
volume::NetworkOptions generous();

/// REQUIREs that @p server started (its log's tail otherwise).
void requireRunning(const OrthancServer& server);

/// REQUIREs that @p series are the CT and MR series of the shared study, with every field right.
void requireSharedStudySeries(const std::vector<volume::RemoteSeries>& series, const SharedPacs& pacs);

/// Whether @p folder is absent or empty (a failed retrieve left nothing).
bool emptyFolder(const std::filesystem::path& folder);

}  // namespace isolab::test
