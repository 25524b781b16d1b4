#pragma once
/// \file DicomStructure.h
/// Structural check of a DICOM file before GDCM sees it (internal to the DICOM reader).
///
/// Debian's GDCM is built with assertions: a file truncated inside its data set aborts the
/// process in gdcm::Reader. So every file is first walked element by element here, each length
/// checked against the file size, and GDCM only ever parses bytes that passed. mayBeDicom() is
/// the cheap look (one read of 132 bytes) that lets a folder scan skip other files quickly.

#include <cstdint>
#include <string>

namespace viren::io::dicom {

/// What the walk found in one file.
struct StructureCheck {
  bool dicom = false;         ///< looks like DICOM (preamble, or a plausible first element)
  bool ok = false;            ///< well formed and complete
  bool hasPixelData = false;  ///< a top-level pixel data element
  bool hasRows = false;       ///< a top-level Rows (0028,0010): an image, with or without pixels
  bool directory = false;     ///< a DICOMDIR (Media Storage Directory Storage)
  bool bigEndian = false;
  bool pixelDataTruncated = false;   ///< everything before the pixel data is intact
  std::int64_t pixelDataBytes = -1;  ///< length of native pixel data, -1 when encapsulated
  std::uint64_t pixelDataStart = 0;  ///< file offset of the top-level pixel data element
  bool deflated = false;             ///< deflated data set (not checked)
  std::string transferSyntax;
  std::string error;
};

/// Walks the file's elements (file meta, then the data set with its sequences and encapsulated
/// items) and checks every length against the file size; never throws.
StructureCheck checkStructure(const std::string& path);

/// A cheap first look at a file (one read of its first 132 bytes): false when it cannot be
/// DICOM. It may be when it has the "DICM" magic at byte 128, or when it starts without preamble
/// with a plausible first element of group 0002 (file meta) or 0008 (a valid explicit VR, or an
/// implicit-VR length that fits the file). Every file checkStructure accepts passes; almost no
/// other file does, so a folder of thousands of other files costs one small read per file.
bool mayBeDicom(const std::string& path);

}  // namespace viren::io::dicom
