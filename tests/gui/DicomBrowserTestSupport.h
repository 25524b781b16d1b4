#pragma once
// The synthetic studies of the DICOM browser's GUI tests: fixed patients, dates and UIDs, so
// that the tree (and the pane's screenshot) reads the same on every run.
#include <filesystem>
#include <string>

#include "DicomSeriesWriter.h"

namespace viren::test {

inline constexpr int kBrowserCols = 48, kBrowserRows = 40;

/// Writes `n` slices of one series into `dir`.
inline bool writeBrowserSeries(const std::filesystem::path& dir, int n,
                               const std::string& description, const std::string& seriesUid,
                               const DicomIdentity& id) {
  std::filesystem::create_directories(dir);
  for (int k = 0; k < n; ++k)
    if (!writeSmallCtSlice((dir / ("s" + std::to_string(k) + ".dcm")).string(), k, kBrowserCols,
                           kBrowserRows, description, seriesUid, id))
      return false;
  return true;
}

/// SMITH^ANNA (P001): CT Colonography of 2024-03-15 (#2 Supine, 6 slices; #3 Prone, 4) and MR
/// Pelvis of 2023-06-01 (#1 T2 axial, 3); DOE^JOHN (P002): CT Abdomen of 2024-01-10 (#5
/// Portal venous, 5). 18 files in all, one folder per series under `root`.
inline bool writeBrowserStudies(const std::filesystem::path& root) {
  DicomIdentity anna;
  anna.patientName = "SMITH^ANNA";
  anna.patientId = "P001";
  anna.patientBirthDate = "19600102";
  anna.patientSex = "F";
  anna.studyInstanceUid = "1.2.826.0.1.3680043.9.7.101";
  anna.studyDate = "20240315";
  anna.studyDescription = "CT Colonography";
  anna.accessionNumber = "ACC100";
  anna.seriesNumber = "2";
  bool ok =
      writeBrowserSeries(root / "ct_supine", 6, "Supine", "1.2.826.0.1.3680043.9.7.101.2", anna);
  anna.seriesNumber = "3";
  ok = ok &&
       writeBrowserSeries(root / "ct_prone", 4, "Prone", "1.2.826.0.1.3680043.9.7.101.3", anna);
  DicomIdentity mr = anna;
  mr.studyInstanceUid = "1.2.826.0.1.3680043.9.7.102";
  mr.studyDate = "20230601";
  mr.studyDescription = "MR Pelvis";
  mr.accessionNumber = "ACC200";
  mr.modality = "MR";
  mr.seriesNumber = "1";
  ok = ok && writeBrowserSeries(root / "mr", 3, "T2 axial", "1.2.826.0.1.3680043.9.7.102.1", mr);
  DicomIdentity john;
  john.patientName = "DOE^JOHN";
  john.patientId = "P002";
  john.patientBirthDate = "19551230";
  john.patientSex = "M";
  john.studyInstanceUid = "1.2.826.0.1.3680043.9.7.103";
  john.studyDate = "20240110";
  john.studyDescription = "CT Abdomen";
  john.accessionNumber = "ACC300";
  john.seriesNumber = "5";
  ok = ok && writeBrowserSeries(root / "ct_abdomen", 5, "Portal venous",
                                "1.2.826.0.1.3680043.9.7.103.5", john);
  return ok;
}

}  // namespace viren::test
