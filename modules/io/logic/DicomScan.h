#pragma once
/// \file DicomScan.h
/// The folder scan of the DICOM reader (internal to it): every file of a folder is looked at,
/// the DICOM images among them are parsed up to their pixel data and grouped into series; and
/// the attribute access on a gdcm::DataSet that the scan and the decoding share.
///
/// String values are returned trimmed of their padding (spaces, and the NUL that pads UIDs);
/// numbers are parsed locale-independently (HeaderText.h).

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "viren/core/Progress.h"
#include "viren/io/DicomSeriesReader.h"

namespace gdcm {
class DataSet;
}

namespace viren::io::dicom {

/// The value of a string attribute trimmed of padding; "" when absent or empty.
std::string getString(const gdcm::DataSet& ds, std::uint16_t group, std::uint16_t element);
/// An unsigned short (US) attribute in the data set's byte order.
std::optional<int> getUS(const gdcm::DataSet& ds, std::uint16_t group, std::uint16_t element,
                         bool bigEndian);
/// The first value of a decimal string (DS) attribute; nullopt when absent, not a number or not
/// finite.
std::optional<double> getDS(const gdcm::DataSet& ds, std::uint16_t group, std::uint16_t element);
/// The values of a multi-valued DS attribute ("a\b\c"); nullopt when absent, when a value is
/// not a finite number, or when there are fewer than `count`.
std::optional<std::vector<double>> getDSs(const gdcm::DataSet& ds, std::uint16_t group,
                                          std::uint16_t element, std::size_t count);
/// Rescale slope/intercept of a data set (1/0 when absent; slope 0 is taken as 1).
std::pair<double, double> rescaleOf(const gdcm::DataSet& ds);

/// True for a file named DICOMDIR (any case): the media directory, never a slice.
bool isDicomdirName(const std::string& path);

/// Lists the series of `dir` (with its sub-folders when `recursive`), largest first, as
/// DicomSeriesReader::scanFolder documents. Throws IoError or Canceled.
std::vector<DicomSeriesInfo> scanFolder(const std::string& dir, bool recursive,
                                        const Progress::Range& progress);

}  // namespace viren::io::dicom
