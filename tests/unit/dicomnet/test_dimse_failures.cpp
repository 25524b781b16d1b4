// The network failures of viren/dicomnet/Dimse.h end with a DimseError that says what
// happened, within the timeouts (bounded here at three times the timeout as a hang guard):
// nothing listening, a node that accepts TCP and never answers, one that closes the connection,
// and one that drops it in the middle of a transfer.
#include <gtest/gtest.h>

#include <chrono>

#include "PacsTestEnv.h"
#include "TcpStub.h"

namespace viren::test {
namespace {

using namespace dicomnet;
using Clock = std::chrono::steady_clock;

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const DimseError& e) {
    return e.what();
  }
  return "no error";
}

TEST(DimseFailures, NothingListening) {
  const int port = freeTcpPort();
  const PacsNode node{"none", "ORTHANC", "127.0.0.1", port};
  const NetOptions options{2, 2};
  const auto t0 = Clock::now();
  const std::string e = errorOf([&] { echo(node, {}, options); });
  EXPECT_LT(Clock::now() - t0, std::chrono::seconds(6));
  EXPECT_EQ(e, "cannot connect to 127.0.0.1:" + std::to_string(port) + " (connection refused)");
  EXPECT_NE(errorOf([&] { find(node, {}, FindQuery{}, options); }).find("connection refused"),
            std::string::npos);
}

TEST(DimseFailures, NodeThatNeverAnswers) {
  TcpStub silent(TcpStub::Mode::Silent);
  ASSERT_GT(silent.port(), 0);
  const PacsNode node{"silent", "SILENT", "127.0.0.1", silent.port()};
  const NetOptions options{2, 2};
  for (int op = 0; op < 3; ++op) {
    const auto t0 = Clock::now();
    const std::string e = errorOf([&] {
      if (op == 0) echo(node, {}, options);
      if (op == 1) find(node, {}, FindQuery{}, options);
      if (op == 2)
        get(node, {}, "1.2.3", "", scratchDir("silent_get").string(), nullProgress().range(),
            options);
    });
    const auto elapsed = Clock::now() - t0;
    EXPECT_GE(elapsed, std::chrono::milliseconds(1500)) << op;
    EXPECT_LT(elapsed, std::chrono::seconds(6)) << op;
    EXPECT_EQ(e,
              "no answer from SILENT at 127.0.0.1:" + std::to_string(silent.port()) + " within 2 s")
        << op;
  }
  EXPECT_GE(silent.accepted(), 3);
}

TEST(DimseFailures, NodeThatClosesTheConnection) {
  TcpStub closer(TcpStub::Mode::CloseAfterAccept);
  ASSERT_GT(closer.port(), 0);
  const PacsNode node{"closer", "CLOSER", "127.0.0.1", closer.port()};
  const auto t0 = Clock::now();
  const std::string e = errorOf([&] { echo(node, {}, {2, 2}); });
  EXPECT_LT(Clock::now() - t0, std::chrono::seconds(6));
  EXPECT_NE(e.find("connection dropped"), std::string::npos) << e;
  EXPECT_NE(e.find("CLOSER at 127.0.0.1:" + std::to_string(closer.port())), std::string::npos) << e;
}

TEST(DimseFailures, NodeStoppedDuringARetrieve) {
  VIREN_START_PACS(env);
  Progress p;
  // Orthanc goes away after the second instance has arrived.
  p.setObserver([&](const Progress& pr) {
    if (pr.message().rfind("C-GET: 2 ", 0) == 0) env.server->stop();
  });
  const auto t0 = Clock::now();
  const std::string e = errorOf([&] {
    get(env.node(), env.local(), PacsTestEnv::kStudyA1, PacsTestEnv::kSeriesA1a,
        (env.dir / "dropped").string(), p.range(), {2, 2});
  });
  EXPECT_LT(Clock::now() - t0, std::chrono::seconds(20));
  EXPECT_TRUE(e.find("connection dropped") != std::string::npos ||
              e.find("no answer") != std::string::npos)
      << e;
  EXPECT_NE(e.find("after"), std::string::npos) << e;  // says how far it came
}

}  // namespace
}  // namespace viren::test
