// The one table of the centerline's numeric parameters (CenterlineParameters.h): its defaults are
// CenterlineOptions', every value the CLI accepts survives PATH.json (written by Qt's JSON writer
// with rounded numbers) and the reader, the reader refuses what the CLI refuses, and the JSON's
// numbers stay as short as the contract's precision (4 decimals for mm, 6 for seconds).
#include <gtest/gtest.h>

#include <QByteArray>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <cmath>
#include <functional>
#include <string>

#include "TestData.h"
#include "viren/core/AtomicFile.h"
#include "viren/core/Error.h"
#include "viren/path/Centerline.h"
#include "viren/path/CenterlineParameters.h"

using namespace viren;
using namespace viren::path;

namespace {

/// A small result with `closeMm` as its preparation (what the CLI and the pane write).
CenterlineResult resultWithClose(double closeMm) {
  CenterlineResult r;
  r.preparation.closeHandlesMm = closeMm;
  r.path.pointsMm = {{0, 0, 0}, {1, 2, 3}};
  r.path.radiusMm = {1, 1};
  r.path.lengthMm = std::sqrt(14.0);
  return r;
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(CenterlineParameters, DefaultsAreTheOptionsDefaults) {
  const CenterlineOptions o;
  EXPECT_EQ(kPruneFactor.defaultValue, o.prune.factor);
  EXPECT_EQ(kPruneMinMm.defaultValue, o.prune.minLengthMm);
  EXPECT_EQ(kStepMm.defaultValue, o.stepMm);
  EXPECT_EQ(kCloseMm.defaultValue, o.preparation.closeHandlesMm);
  EXPECT_EQ(kCentringIterations.defaultValue, o.centringIterations);
  for (const NumericParameter* p : centerlineParameters()) {
    EXPECT_LT(p->min, p->max) << p->name;
    EXPECT_TRUE(p->accepts(p->defaultValue)) << p->name;
    EXPECT_FALSE(p->accepts(std::nan(""))) << p->name;
  }
  EXPECT_EQ(centerlineParameters().size(), 5u);
}

TEST(CenterlineParameters, EveryAcceptedCloseRadiusRoundTripsThroughPathJson) {
  const auto dir = test::scratchDir("centerline_parameters");
  const std::string file = (dir / "p.json").string();
  // The bounds, the default, values between them and one with more decimals than the file keeps.
  const double span = kCloseMm.max - kCloseMm.min;
  for (double v : {kCloseMm.min, kCloseMm.max, kCloseMm.defaultValue, kCloseMm.min + span / 3,
                   kCloseMm.max - 1e-9, 1.234567, 0.00004}) {
    ASSERT_TRUE(kCloseMm.accepts(v)) << v;
    EXPECT_NO_THROW(kCloseMm.check(v, "--close-mm"));
    writeFileAtomically(file, centerlineToJson(resultWithClose(v)));
    const PathData d = path::readPathJson(file);
    EXPECT_NEAR(d.closeMm, v, 5e-5) << v;  // 4 decimals
    EXPECT_TRUE(kCloseMm.accepts(d.closeMm)) << v;
    EXPECT_EQ(d.pointsMm.size(), 2u);
  }
  // Beyond the range: the CLI's check and the reader refuse it, both naming the same range.
  for (double v : {kCloseMm.max + 0.01, kCloseMm.min - 0.5}) {
    const std::string cli = errorOf([&] { kCloseMm.check(v, "--close-mm"); });
    EXPECT_EQ(cli, "--close-mm must be 0 to 50 mm");
    writeFileAtomically(file, centerlineToJson(resultWithClose(v)));
    const std::string reader = errorOf([&] { path::readPathJson(file); });
    EXPECT_NE(reader.find("close_mm"), std::string::npos) << reader;
  }
  writeFileAtomically(file, centerlineToJson(resultWithClose(kCloseMm.max + 1)));
  EXPECT_NE(errorOf([&] { path::readPathJson(file); }).find("must be 0 to 50 mm"),
            std::string::npos);
}

TEST(CenterlineParameters, RangeMessagesNameTheLimits) {
  EXPECT_EQ(kStepMm.rangeText(), "0.01 to 100 mm");
  EXPECT_EQ(errorOf([] { kPruneFactor.check(-1, "--prune-factor"); }),
            "--prune-factor must be 0 to 20 x radius");
  EXPECT_EQ(errorOf([] { kPruneMinMm.check(501, "--prune-min-mm"); }),
            "--prune-min-mm must be 0 to 500 mm");
  EXPECT_EQ(errorOf([] { kStepMm.check(0, "--step-mm"); }), "--step-mm must be 0.01 to 100 mm");
}

TEST(CenterlineJson, NumbersAreRoundedToTheContractsDecimals) {
  CenterlineResult r = resultWithClose(1.5);
  r.path.pointsMm = {{1.23456789, -0.00001, 12.34567}, {100, 2.5, -3.99999}};
  r.path.radiusMm = {2.000049, std::nan("")};
  r.path.lengthMm = 1e-7;
  r.seconds = {{"prepare", 0.1234567891}, {"thinning", 2.0}};
  const std::string text = centerlineToJson(r);
  QJsonParseError err;
  const QJsonObject o = QJsonDocument::fromJson(QByteArray::fromStdString(text), &err).object();
  ASSERT_EQ(err.error, QJsonParseError::NoError) << text;
  // Short numbers: no binary expansions, no "-0", whole numbers without decimals.
  EXPECT_NE(text.find("[1.2346,0,12.3457]"), std::string::npos) << text;
  EXPECT_NE(text.find("[100,2.5,-4]"), std::string::npos) << text;
  EXPECT_EQ(text.find("-0,"), std::string::npos) << text;
  EXPECT_EQ(text.find("1.23456"), std::string::npos) << text;
  EXPECT_EQ(o["radius_mm"].toArray()[0].toDouble(), 2.0);
  EXPECT_TRUE(o["radius_mm"].toArray()[1].isNull());  // not finite: null, never a bare nan
  EXPECT_EQ(o["length_mm"].toDouble(), 0.0);
  EXPECT_EQ(o["seconds"].toObject()["prepare"].toDouble(), 0.123457);
  EXPECT_NE(text.find("\"thinning\":2"), std::string::npos) << text;
  EXPECT_EQ(o["preparation"].toObject()["close_mm"].toDouble(), 1.5);
  EXPECT_EQ(text.back(), '\n');
}
