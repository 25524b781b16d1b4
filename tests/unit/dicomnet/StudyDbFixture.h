#pragma once
// Synthetic DICOM instances for the study database's tests: small CT/MR slices with the study,
// series and instance UIDs and the patient and study attributes the database keeps, written
// with GDCM (tests/common/DicomSeriesWriter.h).
#include <gdcmReader.h>
#include <gdcmUIDGenerator.h>
#include <gdcmWriter.h>

#include <QCoreApplication>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "DicomSeriesWriter.h"

namespace viren::test {

struct InstanceSpec {
  std::string studyUid, seriesUid, sopUid;  ///< written as given; empty values stay empty
  std::string modality = "CT";
  std::string seriesDescription = "axial";
  std::string accessionNumber, studyTime;
  int instanceNumber = 1;
  int size = 8;  ///< columns = rows
  DicomIdentity identity;
};

/// Writes one instance; false when GDCM cannot.
inline bool writeInstance(const std::string& file, const InstanceSpec& s) {
  std::vector<std::int16_t> pixels(static_cast<std::size_t>(s.size) * s.size,
                                   static_cast<std::int16_t>(s.instanceNumber));
  DicomSlice slice;
  slice.cols = slice.rows = static_cast<unsigned>(s.size);
  slice.position = {0, 0, 2.0 * s.instanceNumber};
  slice.pixels = {reinterpret_cast<const char*>(pixels.data()), pixels.size() * 2};
  gdcm::ImageWriter writer;
  setDicomImage(writer.GetImage(), slice);
  gdcm::DataSet& ds = writer.GetFile().GetDataSet();
  setDicomString(ds, 0x0008, 0x0016, gdcm::VR::UI, kCtImageStorage);
  setDicomString(ds, 0x0008, 0x0018, gdcm::VR::UI, s.sopUid);
  setDicomString(ds, 0x0008, 0x0060, gdcm::VR::CS, s.modality);
  setDicomString(ds, 0x0008, 0x103E, gdcm::VR::LO, s.seriesDescription);
  setDicomString(ds, 0x0020, 0x000D, gdcm::VR::UI, s.studyUid);
  setDicomString(ds, 0x0020, 0x000E, gdcm::VR::UI, s.seriesUid);
  setDicomString(ds, 0x0020, 0x0013, gdcm::VR::IS, std::to_string(s.instanceNumber));
  if (!s.accessionNumber.empty())
    setDicomString(ds, 0x0008, 0x0050, gdcm::VR::SH, s.accessionNumber);
  if (!s.studyTime.empty()) setDicomString(ds, 0x0008, 0x0030, gdcm::VR::TM, s.studyTime);
  setDicomIdentity(ds, s.identity);
  writer.SetFileName(file.c_str());
  if (!writer.Write()) return false;
  if (!s.studyUid.empty() && !s.seriesUid.empty()) return true;
  // GDCM's image writer makes up the UIDs left empty; a plain rewrite empties them again.
  gdcm::Reader reader;
  reader.SetFileName(file.c_str());
  if (!reader.Read()) return false;
  gdcm::DataSet& again = reader.GetFile().GetDataSet();
  setDicomString(again, 0x0020, 0x000D, gdcm::VR::UI, s.studyUid);
  setDicomString(again, 0x0020, 0x000E, gdcm::VR::UI, s.seriesUid);
  gdcm::Writer plain;
  plain.SetFile(reader.GetFile());
  plain.SetFileName(file.c_str());
  return plain.Write();
}

/// Qt SQL loads its SQLite driver as a plugin, which needs an application object.
inline void ensureQtApplication() {
  static int argc = 1;
  static char name[] = "viren_dicomnet_tests";
  static char* argv[] = {name, nullptr};
  if (!QCoreApplication::instance()) new QCoreApplication(argc, argv);
}

/// A fresh UID (GDCM's root).
inline std::string newUid() {
  gdcm::UIDGenerator g;
  return g.Generate();
}

/// Writes `count` instances of one new series of study `studyUid` into `dir` as
/// PREFIX0001.dcm, ...; returns the series' UID ("" when a write failed). An empty `studyUid`
/// writes empty Study and Series Instance UIDs (returns "-").
inline std::string writeSeries(const std::filesystem::path& dir, const std::string& studyUid,
                               int count, InstanceSpec spec = {}, const std::string& prefix = "i") {
  std::filesystem::create_directories(dir);
  spec.studyUid = studyUid;
  if (spec.seriesUid.empty() && !studyUid.empty()) spec.seriesUid = newUid();
  for (int k = 0; k < count; ++k) {
    spec.sopUid = newUid();
    spec.instanceNumber = count - k;  // written in reverse: the database sorts by number
    char name[32];
    std::snprintf(name, sizeof name, "%s%04d.dcm", prefix.c_str(), k + 1);
    if (!writeInstance((dir / name).string(), spec)) return {};
  }
  return studyUid.empty() ? "-" : spec.seriesUid;
}

}  // namespace viren::test
