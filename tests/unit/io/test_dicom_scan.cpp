// Issue 10: a DICOM folder is searched to its end. canRead used to give up after 2,000 files that
// were not DICOM and missed a series after them; now canRead takes a quick, bounded look and
// read() looks at every file (one read of 132 bytes for a file that cannot be DICOM), with
// progress (files looked at of all) and cancel.
#include <gdcmImageWriter.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "DicomSeriesWriter.h"
#include "TestData.h"
#include "viren/core/AtomicFile.h"
#include "viren/core/Error.h"
#include "viren/core/Progress.h"
#include "viren/core/Volume.h"
#include "viren/core/VolumeIO.h"
#include "viren/io/DicomSeriesReader.h"

namespace fs = std::filesystem;
using viren::io::DicomSeriesReader;

namespace {

constexpr int kJunkFiles = 2500;
constexpr int kSlices = 4, kCols = 16, kRows = 12;

/// Writes slice k of the small axial CT series the tests look for.
void writeSlice(int k, const fs::path& file) {
  ASSERT_TRUE(viren::test::writeSmallCtSlice(file.string(), k, kCols, kRows, "after the junk",
                                             "1.2.826.0.1.3680043.9.7777.2.1"))
      << file;
}

/// A folder of kJunkFiles + kSlices files f0000, f0001, ...: the files that come last in
/// directory order (`last` = "directory") or in sorted order ("sorted") hold a small series,
/// all others are not DICOM (text, zeros, random bytes). Returns the folder.
fs::path junkThenSeries(const std::string& name, const std::string& last) {
  const fs::path dir = viren::test::scratchDir(name);
  std::vector<std::string> names;
  for (int n = 0; n < kJunkFiles + kSlices; ++n) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "f%04d", n);
    names.push_back(buf);
    std::ofstream out(dir / buf, std::ios::binary);
    switch (n % 3) {
      case 0:
        out << "not DICOM, file " << n << "\n";
        break;
      case 1:
        out << std::string(300, '\0');
        break;
      default:
        for (int b = 0; b < 200; ++b) out.put(static_cast<char>((n * 131 + b * 17) & 0xff));
    }
  }
  std::vector<std::string> order;
  if (last == "directory") {
    for (const auto& e : fs::directory_iterator(dir)) order.push_back(e.path().filename().string());
  } else {
    order = names;
    std::sort(order.begin(), order.end());
  }
  // Overwriting keeps each name's place in the directory.
  for (int k = 0; k < kSlices; ++k)
    writeSlice(k, dir / order[order.size() - 1 - static_cast<std::size_t>(k)]);
  return dir;
}

void expectTheSeries(const viren::Volume& v) {
  ASSERT_EQ(v.geometry().dimensions, (std::array<std::int64_t, 3>{kCols, kRows, kSlices}));
  EXPECT_NEAR(v.geometry().spacing[2], 2.0, 1e-9);
  EXPECT_DOUBLE_EQ(v.valueAt(3, 2, 1), 3 + 20 + 100);
  EXPECT_EQ(v.metadata().seriesDescription, "after the junk");
}

}  // namespace

TEST(DicomFolderScan, SeriesAfterThousandsOfOtherFilesIsFound) {
  for (const std::string last : {"directory", "sorted"}) {
    SCOPED_TRACE("series last in " + last + " order");
    const fs::path dir = junkThenSeries("dicom_junk_" + last, last);
    DicomSeriesReader reader;
    // The quick look sees only junk but does not say no: the folder may be DICOM.
    const auto t0 = std::chrono::steady_clock::now();
    const int score = reader.canRead(dir.string());
    const double canReadSeconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_GE(score, 1);
    EXPECT_LT(canReadSeconds, 1.0) << "canRead must stay a quick look";

    // Through the registry, as viren-cli and the workstation read.
    viren::ReaderRegistry readers;
    readers.add("io", std::make_unique<DicomSeriesReader>());
    viren::Progress progress;
    const viren::Volume v = viren::readVolume(readers, dir.string(), progress.range());
    expectTheSeries(v);
    EXPECT_DOUBLE_EQ(progress.fraction(), 1.0);

    // The scan found exactly one series, and says how many files it looked at.
    viren::Progress scan;
    const auto series = reader.scanFolder(dir.string(), scan.range());
    ASSERT_EQ(series.size(), 1u);
    EXPECT_EQ(series[0].fileCount(), static_cast<std::size_t>(kSlices));
    EXPECT_NE(scan.message().find(std::to_string(kJunkFiles + kSlices) + " of " +
                                  std::to_string(kJunkFiles + kSlices) + " files looked at"),
              std::string::npos)
        << scan.message();
  }
}

TEST(DicomFolderScan, ScanReportsFilesLookedAtAndCancelStopsIt) {
  const fs::path dir = junkThenSeries("dicom_junk_cancel", "sorted");
  DicomSeriesReader reader;
  // Progress is the share of the files looked at: monotone, many steps, listing is busy.
  std::vector<double> fractions;
  bool sawListing = false;
  {
    viren::Progress p;
    p.setObserver([&](const viren::Progress& q) {
      fractions.push_back(q.fraction());
      sawListing |= q.isBusy() && q.message().rfind("Listing the files of", 0) == 0;
    });
    reader.scanFolder(dir.string(), p.range());
  }
  EXPECT_TRUE(sawListing);
  EXPECT_GE(fractions.size(), static_cast<std::size_t>(kJunkFiles));
  EXPECT_TRUE(std::is_sorted(fractions.begin(), fractions.end()));
  EXPECT_DOUBLE_EQ(fractions.back(), 1.0);

  // Cancel a third of the way through the scan (the observer cancels, as the Cancel button
  // would): Canceled, and no further file is looked at.
  for (bool throughRead : {false, true}) {
    SCOPED_TRACE(throughRead ? "read()" : "scanFolder()");
    viren::Progress p;
    std::atomic<double> canceledAt{-1};
    double last = 0;
    p.setObserver([&](const viren::Progress& q) {
      last = q.fraction();
      // read(): the scan is the first part of the bar; a third of the scan is past 5 %.
      if (q.fraction() >= (throughRead ? 0.05 : 1.0 / 3) && canceledAt.load() < 0) {
        canceledAt = q.fraction();
        const_cast<viren::Progress&>(q).cancel();
      }
    });
    if (throughRead)
      EXPECT_THROW(reader.read(dir.string(), p.range()), viren::Canceled);
    else
      EXPECT_THROW(reader.scanFolder(dir.string(), p.range()), viren::Canceled);
    ASSERT_GE(canceledAt.load(), 0.0);
    EXPECT_LT(last - canceledAt.load(), 2.0 / (kJunkFiles + kSlices)) << "kept scanning";
  }
}

TEST(DicomFolderScan, SmallFoldersStillGetASureAnswer) {
  // A folder seen to its end by the quick look: 0 without DICOM, 2 with.
  const fs::path junk = viren::test::scratchDir("dicom_small_junk");
  for (int n = 0; n < 20; ++n) std::ofstream(junk / ("t" + std::to_string(n))) << "text " << n;
  DicomSeriesReader reader;
  EXPECT_EQ(reader.canRead(junk.string()), 0);
  writeSlice(0, junk / "zz_slice");
  EXPECT_EQ(reader.canRead(junk.string()), 2);
  EXPECT_EQ(reader.canRead((junk / "zz_slice").string()), 2);
  EXPECT_EQ(reader.canRead((junk / "t3").string()), 0);
  // A large folder without any DICOM file: read() searches it all and says how many it saw.
  const fs::path big = viren::test::scratchDir("dicom_big_junk");
  for (int n = 0; n < 600; ++n) std::ofstream(big / ("t" + std::to_string(n))) << "text " << n;
  EXPECT_EQ(reader.canRead(big.string()), 1);
  try {
    reader.read(big.string(), viren::nullProgress().range());
    ADD_FAILURE() << "read a folder without DICOM files";
  } catch (const viren::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("no DICOM files found in " + big.string() +
                                         " (600 files looked at)"),
              std::string::npos)
        << e.what();
  }
}

TEST(DicomFolderScan, TheSeriesListsItsSliceFilesSoNoOutputReplacesOne) {
  const fs::path dir = viren::test::scratchDir("dicom_sources");
  for (int k = 0; k < kSlices; ++k) writeSlice(k, dir / ("IM" + std::to_string(k)));
  std::ofstream(dir / "notes.txt") << "not part of the series";
  const viren::Volume v = DicomSeriesReader().read(dir.string(), viren::nullProgress().range());
  const auto& files = v.metadata().sourceFiles;
  ASSERT_EQ(files.size(), static_cast<std::size_t>(kSlices));
  EXPECT_THROW(viren::checkOutputsAgainstInputs({(dir / "IM2").string()}, files), viren::IoError);
  EXPECT_NO_THROW(viren::checkOutputsAgainstInputs({(dir / "notes.txt").string()}, files));
  EXPECT_NO_THROW(viren::checkOutputsAgainstInputs({(dir / "mask.nrrd").string()}, files));
}
