// Label maps: seg.nrrd key/values 3D Slicer reads, NRRD key:=value round trip through the
// writer and reader, NIfTI voxels, names, colours and geometry kept.
#include <gtest/gtest.h>

#include <fstream>

#include "SegTestHelpers.h"
#include "TestData.h"
#include "viren/core/Error.h"
#include "viren/io/ByteSource.h"
#include "viren/io/NrrdFormat.h"
#include "viren/seg/LabelMapIO.h"
#include "viren/seg/Morphology.h"

using namespace viren;
using namespace viren::seg;
using namespace viren::segtest;

namespace {
ImageGeometry obliqueGrid() {
  ImageGeometry g = testGrid(17, 13, 9, {0.7, 0.9, 2.5}, {-120.5, 33.25, -402.75});
  g.direction = obliqueDirection(20);
  return g;
}
Volume twoLabels() {
  return makeMask(obliqueGrid(), [](auto i, auto j, auto k) -> int {
    if (i >= 2 && i < 6 && j >= 3 && j < 9 && k >= 1 && k < 4) return 1;
    if (i >= 10 && i < 15 && j >= 1 && j < 5 && k >= 5 && k < 8) return 4;
    return 0;
  });
}
std::string headerOf(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::string all((std::istreambuf_iterator<char>(f)), {});
  return all.substr(0, all.find("\n\n") + 1);
}
}  // namespace

TEST(NrrdKeyValues, WriterWritesExtraKeysReaderReadsThemBack) {
  Volume v = makeMask(testGrid(4, 3, 2), [](auto i, auto, auto) { return i; });
  auto& extra = v.metadata().extra;
  extra["Segment0_Name"] = "left main bronchus";
  extra["Custom_Key"] = "a:b := c";
  extra["has space"] = "not written";
  extra["warning"] = "synthesised by a reader";
  extra["NRRD space"] = "left-posterior-superior";
  v.metadata().modality = "CT";
  extra["modality"] = "CT";
  const auto dir = test::scratchDir("seg_nrrd_kv");
  const std::string path = (dir / "kv.nrrd").string();
  io::NrrdWriter().write(v, path, nullProgress().range());
  const std::string h = headerOf(path);
  EXPECT_NE(h.find("\nSegment0_Name:=left main bronchus\n"), std::string::npos) << h;
  EXPECT_NE(h.find("\nCustom_Key:=a:b := c\n"), std::string::npos) << h;
  EXPECT_EQ(h.find("has space"), std::string::npos) << h;
  EXPECT_EQ(h.find("warning"), std::string::npos) << h;
  EXPECT_EQ(h.find("NRRD space:="), std::string::npos) << h;
  EXPECT_EQ(h.find("modality:="), h.rfind("modality:="));  // written once
  const Volume r = io::NrrdReader().read(path, nullProgress().range());
  EXPECT_EQ(r.metadata().extra.at("Segment0_Name"), "left main bronchus");
  EXPECT_EQ(r.metadata().extra.at("Custom_Key"), "a:b := c");
  EXPECT_EQ(r.metadata().extra.count("has space"), 0u);
  EXPECT_EQ(r.metadata().modality, "CT");
  // Reading and writing again keeps the keys (and does not multiply them).
  const std::string path2 = (dir / "kv2.nrrd").string();
  io::NrrdWriter().write(r, path2, nullProgress().range());
  const std::string h2 = headerOf(path2);
  EXPECT_EQ(h2.find("Custom_Key:="), h2.rfind("Custom_Key:="));
  EXPECT_EQ(io::NrrdReader().read(path2, nullProgress().range()).metadata().extra.at("Custom_Key"),
            "a:b := c");
}

TEST(LabelMapIO, SegNrrdKeysAreSlicers) {
  const Volume labels = twoLabels();
  const auto kv =
      segNrrdKeyValues(labels, {{1, "trachea", {0.5, 0.25, 1}}, {4, "colon", {1, 0, 0}}});
  EXPECT_EQ(kv.at("Segmentation_MasterRepresentation"), "Binary labelmap");
  EXPECT_EQ(kv.at("Segmentation_ContainedRepresentationNames"), "Binary labelmap|");
  EXPECT_EQ(kv.at("Segmentation_ReferenceImageExtentOffset"), "0 0 0");
  EXPECT_EQ(kv.at("Segment0_ID"), "Segment_1");
  EXPECT_EQ(kv.at("Segment0_Name"), "trachea");
  EXPECT_EQ(kv.at("Segment0_Color"), "0.5 0.25 1");
  EXPECT_EQ(kv.at("Segment0_LabelValue"), "1");
  EXPECT_EQ(kv.at("Segment0_Layer"), "0");
  EXPECT_EQ(kv.at("Segment1_LabelValue"), "4");
  EXPECT_EQ(kv.at("Segment1_Layer"), "0");
  // The extent of the shared layer: i 2..14, j 1..8, k 1..7.
  EXPECT_EQ(kv.at("Segment0_Extent"), "2 14 1 8 1 7");
  EXPECT_EQ(kv.at("Segment1_Extent"), "2 14 1 8 1 7");
  // A value without info gets a default segment; bad infos are refused.
  const auto def = segNrrdKeyValues(labels, {{4, "colon", {1, 0, 0}}});
  EXPECT_EQ(def.at("Segment0_LabelValue"), "1");
  EXPECT_EQ(def.at("Segment0_Name"), "Segment_1");
  EXPECT_EQ(def.at("Segment1_Name"), "colon");
  EXPECT_THROW(segNrrdKeyValues(labels, {{0, "bg", {0, 0, 0}}}), Error);
  EXPECT_THROW(segNrrdKeyValues(labels, {{1, "a", {0, 0, 0}}, {1, "b", {0, 0, 0}}}), Error);
  const Volume empty(obliqueGrid(), ScalarType::UInt8);
  EXPECT_EQ(segNrrdKeyValues(empty, {{1, "nothing yet", {0, 1, 0}}}).at("Segment0_Extent"),
            "0 -1 0 -1 0 -1");
}

TEST(LabelMapIO, NrrdRoundTripKeepsNamesColoursGeometryVoxels) {
  const Volume labels = twoLabels();
  const std::vector<LabelInfo> infos = {{4, "sigmoid colon", {0.9, 0.1, 0.2}},
                                        {1, "trachea", {0.25, 0.5, 0.75}}};
  const auto dir = test::scratchDir("seg_labelmap");
  for (const std::string name : {"labels.seg.nrrd", "labels.nhdr"}) {
    const std::string path = (dir / name).string();
    saveLabelMap(labels, infos, path);
    const auto [back, backInfos] = loadLabelMap(path);
    EXPECT_EQ(back.scalarType(), ScalarType::UInt8);
    EXPECT_TRUE(back.geometry().approxEquals(labels.geometry(), 1e-9)) << name;
    EXPECT_EQ(dice(back, labels), 1.0);
    EXPECT_EQ(countVoxels(back, 4), countVoxels(labels, 4));
    ASSERT_EQ(backInfos.size(), 2u);
    EXPECT_EQ(backInfos[0].value, 1);  // ordered by value
    EXPECT_EQ(backInfos[0].name, "trachea");
    EXPECT_NEAR(backInfos[0].color[2], 0.75, 1e-6);
    EXPECT_EQ(backInfos[1].value, 4);
    EXPECT_EQ(backInfos[1].name, "sigmoid colon");
    EXPECT_NEAR(backInfos[1].color[0], 0.9, 1e-6);
    // The seg keys live in the infos, not in the metadata.
    for (const auto& [k, v] : back.metadata().extra) EXPECT_TRUE(k.rfind("Segment", 0) != 0) << k;
    // Saving what was loaded, with a renamed segment, replaces the keys.
    std::vector<LabelInfo> renamed = backInfos;
    renamed[0].name = "airway";
    saveLabelMap(back, renamed, path);
    EXPECT_EQ(loadLabelMap(path).second[0].name, "airway");
    const std::string h = headerOf(name == "labels.nhdr" ? path : path);
    EXPECT_EQ(h.find("Segment0_Name:="), h.rfind("Segment0_Name:="));
  }
}

TEST(LabelMapIO, NiftiKeepsVoxelsAndGeometryAndPlainFilesGetDefaults) {
  const Volume labels = twoLabels();
  const auto dir = test::scratchDir("seg_labelmap_nii");
  const std::string path = (dir / "labels.nii.gz").string();
  saveLabelMap(labels, {{1, "trachea", {1, 1, 1}}}, path);
  const auto [back, infos] = loadLabelMap(path);
  EXPECT_TRUE(back.geometry().approxEquals(labels.geometry(), 1e-5));
  EXPECT_EQ(dice(back, labels), 1.0);
  ASSERT_EQ(infos.size(), 2u);  // from the values present
  EXPECT_EQ(infos[0].value, 1);
  EXPECT_EQ(infos[1].value, 4);
  EXPECT_EQ(infos[1].name, "Segment_4");
  // An int16 NRRD label volume (e.g. from another tool) converts to uint8.
  Volume wide = makeImage(obliqueGrid(), [](auto i, auto, auto) { return i == 3 ? 200 : 0; });
  const std::string wpath = (dir / "wide.nrrd").string();
  io::NrrdWriter().write(wide, wpath, nullProgress().range());
  const auto [w, winfos] = loadLabelMap(wpath);
  EXPECT_EQ(w.scalarType(), ScalarType::UInt8);
  EXPECT_EQ(countVoxels(w, 200), 13 * 9);
  ASSERT_EQ(winfos.size(), 1u);
  // Values that are no labels are refused; unknown extensions too.
  Volume bad = makeImage(obliqueGrid(), [](auto i, auto, auto) { return i == 3 ? -5 : 0; });
  io::NrrdWriter().write(bad, (dir / "bad.nrrd").string(), nullProgress().range());
  EXPECT_THROW(loadLabelMap((dir / "bad.nrrd").string()), IoError);
  EXPECT_THROW(saveLabelMap(labels, {}, (dir / "x.png").string()), IoError);
  EXPECT_THROW(saveLabelMap(wide, {}, (dir / "x.nrrd").string()), Error);  // not uint8
}

TEST(LabelMapIO, ReadsASlicerStyleHeader) {
  // The header 3D Slicer 5 writes for a one-segment segmentation (cropped extent, offset).
  const auto dir = test::scratchDir("seg_slicer");
  const std::string path = (dir / "Segmentation.seg.nrrd").string();
  {
    std::ofstream f(path, std::ios::binary);
    f << "NRRD0004\n# Complete NRRD file format specification at:\n"
         "type: unsigned char\ndimension: 3\nspace: right-anterior-superior\nsizes: 3 2 2\n"
         "space directions: (1.5,0,0) (0,1.5,0) (0,0,2)\nkinds: domain domain domain\n"
         "encoding: raw\nspace origin: (10,20,30)\n"
         "Segment0_Color:=0.501961 0.682353 0.501961\nSegment0_ColorAutoGenerated:=1\n"
         "Segment0_Extent:=0 2 0 1 0 1\nSegment0_ID:=Segment_1\nSegment0_LabelValue:=1\n"
         "Segment0_Layer:=0\nSegment0_Name:=Segment_1\nSegment0_NameAutoGenerated:=1\n"
         "Segment0_Tags:=Segmentation.Status:inprogress|TerminologyEntry:Segmentation category "
         "and type - 3D Slicer General Anatomy list~SCT^85756007^Tissue|\n"
         "Segment1_ID:=Segment_2\nSegment1_LabelValue:=2\nSegment1_Layer:=0\n"
         "Segment1_Name:=lesion\n"
         "Segmentation_ContainedRepresentationNames:=Binary labelmap|Closed surface|\n"
         "Segmentation_ConversionParameters:=Smoothing factor|0.5|&\n"
         "Segmentation_MasterRepresentation:=Binary labelmap\n"
         "Segmentation_ReferenceImageExtentOffset:=4 5 6\n\n";
    const char vox[12] = {0, 1, 1, 0, 1, 0, 2, 2, 0, 0, 0, 0};
    f.write(vox, sizeof vox);
  }
  const auto [v, infos] = loadLabelMap(path);
  ASSERT_EQ(infos.size(), 2u);
  EXPECT_EQ(infos[0].name, "Segment_1");
  EXPECT_NEAR(infos[0].color[1], 0.682353, 1e-9);
  EXPECT_EQ(infos[1].name, "lesion");
  EXPECT_EQ(infos[1].value, 2);
  EXPECT_EQ(infos[1].color, defaultLabelColor(2));  // no colour in the file
  EXPECT_EQ(countVoxels(v, 1), 3);
  EXPECT_EQ(countVoxels(v, 2), 2);
  EXPECT_NEAR(v.geometry().origin[0], -10, 1e-12);  // RAS -> LPS
  EXPECT_EQ(v.metadata().extra.count("Segment0_Tags"), 0u);
  // A second layer is refused with a message.
  std::string text;
  {
    std::ifstream f(path, std::ios::binary);
    text.assign((std::istreambuf_iterator<char>(f)), {});
  }
  const auto pos = text.find("Segment1_Layer:=0");
  text.replace(pos, 17, "Segment1_Layer:=1");
  {
    std::ofstream f(path, std::ios::binary);
    f << text;
  }
  try {
    loadLabelMap(path);
    FAIL() << "expected an error";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("layer"), std::string::npos) << e.what();
  }
}

TEST(LabelMapIO, ADataFileOutsideTheHeadersFolderIsReadOnlyWhenAllowed) {
  const auto dir = viren::test::scratchDir("labelmap_external");
  std::filesystem::create_directories(dir / "maps");
  std::ofstream(dir / "labels.raw", std::ios::binary) << std::string(4 * 4 * 4, '\x01');
  std::ofstream(dir / "maps" / "ext.nhdr")
      << "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 4 4 4\nencoding: raw\ndata file: "
         "../labels.raw\n";
  const std::string header = (dir / "maps" / "ext.nhdr").string();
  EXPECT_THROW(viren::seg::loadLabelMap(header), viren::ExternalDataRefused);
  viren::ReadOptions allow;
  allow.allowExternalData = true;
  const auto [labels, infos] =
      viren::seg::loadLabelMap(header, viren::nullProgress().range(), allow);
  EXPECT_EQ(labels.geometry().voxelCount(), 64);
  EXPECT_EQ(labels.dataAs<std::uint8_t>()[0], 1);
}
