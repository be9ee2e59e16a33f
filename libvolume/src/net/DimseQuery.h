#pragma once
// The C-FIND exchange the queries and the retrieves share (a retrieve without a study UID looks it
// up), behind forward declarations: DCMTK stays in the .cpp files.
#include <memory>
#include <string>
#include <vector>

#include "isolab/volume/DicomNetwork.h"

class DcmDataset;
class DcmItem;
class DcmTagKey;

namespace isolab::volume::net {

/// One C-FIND (Study Root) with @p keys: the matches, or the failure from the final DIMSE status.
Result<std::vector<std::unique_ptr<DcmDataset>>> runFind(const DicomNode& node, DcmDataset& keys, const NetworkOptions& options);

/// An element's value as text (all values, backslash-separated), empty when absent.
std::string stringOf(DcmItem& item, const DcmTagKey& tag);
/// "0xA700".
std::string statusHex(unsigned short status);

}  // namespace isolab::volume::net
