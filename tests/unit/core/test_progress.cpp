#include <gtest/gtest.h>

#include <QCoreApplication>
#include <QSignalSpy>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "viren/core/BackgroundJob.h"
#include "viren/core/Error.h"
#include "viren/core/Progress.h"

using namespace viren;

TEST(Progress, RangesMapIntoParent) {
  Progress p;
  auto r = p.range(0.5, 1.0);
  r.setFraction(0.5);
  EXPECT_DOUBLE_EQ(p.fraction(), 0.75);
  r.sub(0.0, 0.5).setFraction(0.2);  // 0.5 + 0.5*0.1 = 0.55 < 0.75: never goes backwards
  EXPECT_DOUBLE_EQ(p.fraction(), 0.75);
  r.setFraction(2.0);
  EXPECT_DOUBLE_EQ(p.fraction(), 1.0);
  EXPECT_NO_THROW(p.throwIfCanceled());
  p.cancel();
  EXPECT_THROW(r.throwIfCanceled(), Canceled);
}

namespace {
int argc = 1;
char arg0[] = "viren_core_tests";
char* argv[] = {arg0, nullptr};
QCoreApplication& app() {
  static QCoreApplication a(argc, argv);
  return a;
}

/// Runs a job to its end, processing events; returns (ok, canceled, error).
std::tuple<bool, bool, QString> runJob(BackgroundJob& job, bool cancelEarly) {
  app();
  QSignalSpy done(&job, &BackgroundJob::finished);
  job.start();
  if (cancelEarly) job.cancel();
  EXPECT_TRUE(done.wait(10000));
  const auto args = done.takeFirst();
  return {args[0].toBool(), args[1].toBool(), args[2].toString()};
}
}  // namespace

TEST(BackgroundJob, RunsOffThreadAndReports) {
  std::thread::id workerId;
  BackgroundJob job("count", [&](Progress& p) {
    workerId = std::this_thread::get_id();
    for (int i = 0; i <= 10; ++i) {
      p.setFraction(i / 10.0);
      p.setMessage("step " + std::to_string(i));
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });
  QSignalSpy prog(&job, &BackgroundJob::progressChanged);
  auto [ok, canceled, error] = runJob(job, false);
  EXPECT_TRUE(ok);
  EXPECT_FALSE(canceled);
  EXPECT_TRUE(error.isEmpty());
  EXPECT_NE(workerId, std::this_thread::get_id());
  ASSERT_GE(prog.count(), 1);
  EXPECT_DOUBLE_EQ(prog.last()[0].toDouble(), 1.0);
}

TEST(BackgroundJob, CancelAndErrors) {
  BackgroundJob slow("slow", [](Progress& p) {
    for (int i = 0; i < 1000; ++i) {
      p.throwIfCanceled();
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  });
  auto [ok, canceled, error] = runJob(slow, true);
  EXPECT_FALSE(ok);
  EXPECT_TRUE(canceled);

  BackgroundJob failing("fail", [](Progress&) { throw IoError("file is truncated"); });
  auto [ok2, canceled2, error2] = runJob(failing, false);
  EXPECT_FALSE(ok2);
  EXPECT_FALSE(canceled2);
  EXPECT_EQ(error2, "file is truncated");
}

TEST(Progress, BusyStagesAndTheObserver) {
  // A stage without a fraction is busy (the GUI shows an indeterminate bar with its message)
  // until the next fraction; the fraction stays where it was meanwhile.
  Progress p;
  std::vector<std::tuple<double, bool, std::string>> reports;
  p.setObserver(
      [&](const Progress& q) { reports.emplace_back(q.fraction(), q.isBusy(), q.message()); });
  auto r = p.range(0.2, 0.6);
  r.setFraction(0.5);
  EXPECT_FALSE(p.isBusy());
  r.setBusy("graph");
  EXPECT_TRUE(p.isBusy());
  EXPECT_EQ(p.message(), "graph");
  EXPECT_DOUBLE_EQ(p.fraction(), 0.4);
  r.setFraction(0.5);  // even a fraction that does not move the bar ends the busy stage
  EXPECT_FALSE(p.isBusy());
  r.setMessage("path");
  ASSERT_EQ(reports.size(), 4u);
  EXPECT_EQ(reports[1], std::make_tuple(0.4, true, std::string("graph")));
  EXPECT_EQ(reports[2], std::make_tuple(0.4, false, std::string("graph")));
  EXPECT_EQ(reports[3], std::make_tuple(0.4, false, std::string("path")));
  p.setObserver({});
  r.setFraction(1.0);
  EXPECT_EQ(reports.size(), 4u);
  EXPECT_DOUBLE_EQ(p.fraction(), 0.6);
}

TEST(BackgroundJob, RefusedJobFinishesCanceledWithTheReason) {
  app();
  bool ran = false;
  BackgroundJob job("second", [&](Progress&) { ran = true; });
  QSignalSpy done(&job, &BackgroundJob::finished);
  job.refuse("\"first\" is still running");
  ASSERT_EQ(done.count(), 1);  // at once, on the caller's thread
  EXPECT_FALSE(done.first()[0].toBool());
  EXPECT_TRUE(done.first()[1].toBool());
  EXPECT_EQ(done.first()[2].toString(), "\"first\" is still running");
  EXPECT_TRUE(job.wasRefused());
  job.start();  // a refused job never runs
  job.wait();
  QCoreApplication::processEvents();
  EXPECT_FALSE(ran);
  EXPECT_FALSE(job.isRunning());
  EXPECT_EQ(done.count(), 1);
  EXPECT_EQ(BackgroundJob::runningCount(), 0);
}
