// The Orthanc fixture itself (tests/common/OrthancServer.h): it starts on free ports, takes
// uploads through its REST API, counts them, and stops.
#include <gtest/gtest.h>

#include <QTcpSocket>

#include "OrthancServer.h"
#include "TestData.h"

namespace viren::test {
namespace {

TEST(OrthancFixture, StartsUploadsCountsAndStops) {
  int dicomPort = 0;
  {
    OrthancServer server;
    std::string why;
    if (!server.start(&why)) {
      if (why == kOrthancMissing) GTEST_SKIP() << why;
      FAIL() << why;
    }
    dicomPort = server.dicomPort();
    EXPECT_GT(server.dicomPort(), 0);
    EXPECT_GT(server.httpPort(), 0);
    EXPECT_NE(server.dicomPort(), server.httpPort());
    EXPECT_EQ(server.aet(), "ORTHANC");
    EXPECT_EQ(server.countInstances(), 0);

    const auto dir = scratchDir("orthanc_fixture");
    SyntheticSeries s;
    s.studyUid = "1.2.826.0.1.3680043.10.1.1";
    s.seriesUid = "1.2.826.0.1.3680043.10.1.1.1";
    const auto files = writeSyntheticSeries((dir / "series").string(), s);
    ASSERT_EQ(files.size(), 3u);
    ASSERT_TRUE(server.uploadAll(files, &why)) << why;
    EXPECT_EQ(server.countInstances(), 3);
    // The same instance again is stored once.
    ASSERT_TRUE(server.upload(files[0], &why)) << why;
    EXPECT_EQ(server.countInstances(), 3);

    ASSERT_TRUE(writeEncapsulatedPdf((dir / "report.dcm").string(), s,
                                     "1.2.826.0.1.3680043.10.1.1.9.1", "%PDF-1.4\n%%EOF\n"));
    ASSERT_TRUE(server.upload((dir / "report.dcm").string(), &why)) << why;
    EXPECT_EQ(server.countInstances(), 4);

    EXPECT_FALSE(server.upload((dir / "missing.dcm").string(), &why));
    std::filesystem::remove_all(dir);
  }
  // Stopped: nothing listens on its DICOM port any more.
  QTcpSocket socket;
  socket.connectToHost("127.0.0.1", static_cast<quint16>(dicomPort));
  EXPECT_FALSE(socket.waitForConnected(1000));
}

TEST(OrthancFixture, Jpeg2000CopiesGetTheirUids) {
  OrthancServer server;
  std::string why;
  if (!server.start(&why)) {
    if (why == kOrthancMissing) GTEST_SKIP() << why;
    FAIL() << why;
  }
  const auto dir = scratchDir("orthanc_j2k");
  const auto files = writeJpeg2000Copies(dir.string(), "1.2.826.0.1.3680043.10.1.2",
                                         "1.2.826.0.1.3680043.10.1.2.1", "J2K", &why);
  if (files.empty()) GTEST_SKIP() << why;
  ASSERT_TRUE(server.uploadAll(files, &why)) << why;
  EXPECT_EQ(server.countInstances(), static_cast<int>(files.size()));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace viren::test
