#pragma once
/// @file DicomElements.h
/// @brief Internal: reading element values from a GDCM data set without GDCM's typed Attribute API.
///
/// gdcm::Attribute asserts (and so aborts the process in Debian's build) when an element's VR is not
/// the dictionary's, e.g. NumberOfFrames written as US instead of IS. These readers look at the VR
/// the file actually has and decode text and binary encodings alike, in the file's byte order; an
/// encoding that does not fit is reported, never asserted.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <gdcmDataSet.h>
#include <gdcmTag.h>
#include <gdcmVR.h>

namespace isolab::volume::dicom {

/// How the data set was encoded (the reader needs it for binary values).
struct Encoding {
    bool bigEndian = false;
};

/// A text element's value, trimmed; empty when absent, empty or not text.
std::string stringValue(const gdcm::DataSet& ds, const gdcm::Tag& tag);

/// The numbers of an element whose dictionary VR is `expected` (DS, IS, US, SS, UL, SL, FL, FD):
/// text VRs are parsed, binary VRs decoded in the file's byte order. An element present but
/// unreadable gives nullopt and a reason in `problem` (when given); an absent or empty one gives an
/// empty vector. A VR other than the dictionary's is decoded when it is a numeric VR, with a note
/// in `problem` ("encoded as US, not IS").
std::optional<std::vector<double>> numericValues(const gdcm::DataSet& ds, const gdcm::Tag& tag, gdcm::VR::VRType expected,
                                                 const Encoding& encoding, std::string* problem = nullptr);

/// The first value of numericValues, when there is one and it reads.
std::optional<double> numericValue(const gdcm::DataSet& ds, const gdcm::Tag& tag, gdcm::VR::VRType expected,
                                   const Encoding& encoding, std::string* problem = nullptr);

/// The items of a sequence element (empty when absent or not a sequence). The data sets are copies.
std::vector<gdcm::DataSet> sequenceItems(const gdcm::DataSet& ds, const gdcm::Tag& tag);

/// The first item of a sequence, when there is one.
std::optional<gdcm::DataSet> firstItem(const gdcm::DataSet& ds, const gdcm::Tag& tag);

}  // namespace isolab::volume::dicom
