// viren-cli's command-line contracts: info JSON fields, convert round trip, exit codes.
#include <gtest/gtest.h>

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <cstdio>
#include <fstream>

#include "CliRunner.h"
#include "DicomSeriesWriter.h"
#include "TestData.h"

namespace {
using viren::test::cliPath;
using viren::test::runCli;
QJsonObject json(const std::string& text) {
  return QJsonDocument::fromJson(QByteArray::fromStdString(text)).object();
}
}  // namespace

TEST(Cli, PhantomInfoConvertRoundTrip) {
  const auto dir = viren::test::scratchDir("cli_convert");
  const std::string nrrd = (dir / "p.nrrd").string(), nii = (dir / "p.nii.gz").string(),
                    mha = (dir / "p.mha").string();
  ASSERT_EQ(runCli("phantom tube --size 30,20,16 --spacing 0.7,0.8,1.25 --oblique -o " + nrrd).code,
            0);
  const viren::test::CliResult a = runCli("info " + nrrd);
  ASSERT_EQ(a.code, 0) << a.err;
  const QJsonObject ja = json(a.out);
  EXPECT_EQ(ja["dimensions"].toArray(), (QJsonArray{30, 20, 16}));
  EXPECT_NEAR(ja["spacing"].toArray()[2].toDouble(), 1.25, 1e-9);
  EXPECT_EQ(ja["direction"].toArray().size(), 9);
  EXPECT_EQ(ja["scalar_type"].toString(), "int16");
  EXPECT_EQ(ja["modality"].toString(), "CT");
  EXPECT_LE(ja["range"].toArray()[0].toDouble(), -900);
  for (const std::string& out : {nii, mha}) {
    ASSERT_EQ(runCli("convert " + nrrd + " " + out).code, 0);
    const QJsonObject jb = json(runCli("info " + out).out);
    for (const char* key : {"dimensions", "range"})
      EXPECT_EQ(jb[key], ja[key]) << out << " " << key;
    for (const char* key : {"spacing", "origin", "direction"})
      for (int i = 0; i < ja[key].toArray().size(); ++i)
        EXPECT_NEAR(jb[key].toArray()[i].toDouble(), ja[key].toArray()[i].toDouble(), 1e-4)
            << out << " " << key << "[" << i << "]";
  }
}

TEST(Cli, DicomSeriesInfo) {
  VIREN_REQUIRE_SHARED_DATA(dicom, "dicom_jpeg2000_series");
  const viren::test::CliResult r = runCli("info " + dicom.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const QJsonObject j = json(r.out);
  EXPECT_EQ(j["dimensions"].toArray(), (QJsonArray{512, 512, 20}));
  EXPECT_NEAR(j["spacing"].toArray()[2].toDouble(), 2.0, 1e-6);
  EXPECT_NEAR(j["origin"].toArray()[1].toDouble(), -437.51, 0.01);
  EXPECT_EQ(j["range"].toArray(), (QJsonArray{-1024, 1839}));
  EXPECT_EQ(j["modality"].toString(), "CT");
}

// info prints the patient and study identity of a DICOM series beside the existing keys, and
// none of those keys for a format without them.
TEST(Cli, InfoPrintsDicomIdentity) {
  const auto dir = viren::test::scratchDir("cli_identity");
  viren::test::DicomIdentity id;
  id.patientName = "DOE^JANE";
  id.patientId = "ID-0042";
  id.patientBirthDate = "19800229";
  id.patientSex = "O";
  id.studyDate = "20260102";
  id.studyDescription = "Virtual bronchoscopy";
  id.seriesNumber = "12";
  id.institutionName = "Clinic";
  for (int k = 0; k < 3; ++k)
    ASSERT_TRUE(viren::test::writeSmallCtSlice((dir / ("s" + std::to_string(k))).string(), k, 8, 6,
                                               "identity", "1.2.3.4.8", id));
  const viren::test::CliResult r = runCli("info " + dir.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const QJsonObject j = json(r.out);
  EXPECT_EQ(j["modality"].toString(), "CT");
  EXPECT_EQ(j["series_description"].toString(), "identity");
  EXPECT_EQ(j["study_date"].toString(), "20260102");
  EXPECT_EQ(j["patient_name"].toString(), "DOE^JANE");
  EXPECT_EQ(j["patient_id"].toString(), "ID-0042");
  EXPECT_EQ(j["patient_birth_date"].toString(), "19800229");
  EXPECT_EQ(j["patient_sex"].toString(), "O");
  EXPECT_EQ(j["study_description"].toString(), "Virtual bronchoscopy");
  EXPECT_EQ(j["series_number"].toString(), "12");
  EXPECT_EQ(j["institution_name"].toString(), "Clinic");

  const std::string nrrd = (dir / "p.nrrd").string();
  ASSERT_EQ(runCli("phantom tube --size 10,10,8 -o " + nrrd).code, 0);
  const QJsonObject p = json(runCli("info " + nrrd).out);
  for (const char* key : {"patient_name", "patient_id", "patient_birth_date", "patient_sex",
                          "study_date", "study_description", "series_number", "institution_name"})
    EXPECT_FALSE(p.contains(key)) << key;
}

TEST(Cli, BadInputExitsTwoWithReason) {
  const auto dir = viren::test::scratchDir("cli_bad");
  {
    std::ofstream f(dir / "absurd.nrrd");
    f << "NRRD0004\ntype: short\ndimension: 3\nsizes: 100000 100000 100000\nencoding: raw\n\n1234";
  }
  viren::test::CliResult r = runCli("info " + (dir / "absurd.nrrd").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("error"), std::string::npos) << r.err;
  r = runCli("info " + dir.string());  // empty folder
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no DICOM files"), std::string::npos) << r.err;
  r = runCli("info " + (dir / "nothing.nii").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no such file"), std::string::npos) << r.err;
  r = runCli("convert " + (dir / "absurd.nrrd").string() + " " + (dir / "out.xyz").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("output format"), std::string::npos) << r.err;
  r = runCli("frobnicate");
  EXPECT_EQ(r.code, 2);
  r = runCli("info");
  EXPECT_EQ(r.code, 2);
}

TEST(Cli, ModulesListsIo) {
  const viren::test::CliResult r = runCli("modules");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("io "), std::string::npos);
  EXPECT_NE(r.out.find("running"), std::string::npos);
}
