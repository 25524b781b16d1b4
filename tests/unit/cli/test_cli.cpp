// viren-cli's command-line contracts: info JSON fields, convert round trip, exit codes.
#include <gtest/gtest.h>

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <cstdio>
#include <fstream>

#include "CliRunner.h"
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
