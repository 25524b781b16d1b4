// Retrieve time of a 134-slice CT series (512 x 512 int16, synthetic, explicit VR little
// endian, 67 MB) from a local Orthanc: viren::dicomnet::get (C-GET) and move (C-MOVE to its
// storage SCP), with DCMTK's own getscu and movescu timed as the peers in the same run on the
// same server. Orthanc is started as the tests start it (tests/common/OrthancServer.h).
//
//   build/bin/viren_bench_pacs_retrieve [REPEATS]     (default 5; prints one JSON line)
//
// Wall-clock seconds of each retrieve into an empty folder (the page cache warm after the
// first run); every run is checked to have written the 134 files. Reported, never asserted.

#include <QProcess>
#include <QStringList>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "OrthancServer.h"
#include "TestData.h"
#include "viren/dicomnet/Dimse.h"

namespace fs = std::filesystem;
using namespace viren;
using namespace viren::test;

namespace {

constexpr int kSlices = 134;

int countFiles(const fs::path& dir) {
  int n = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) ++n;
  return n;
}

bool runTool(const QString& program, const QStringList& args, std::string* why) {
  QProcess p;
  p.setProcessChannelMode(QProcess::MergedChannels);
  p.start(program, args);
  if (!p.waitForStarted(5000)) {
    *why = program.toStdString() + " does not start (package dcmtk)";
    return false;
  }
  if (!p.waitForFinished(300000) || p.exitStatus() != QProcess::NormalExit || p.exitCode() != 0) {
    *why = program.toStdString() + " failed: " + p.readAll().toStdString();
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
  const fs::path work = scratchDir("bench_pacs_retrieve");
  const int vPort = freeTcpPort(), mPort = freeTcpPort();
  OrthancServer::Options o;
  o.modalities["viren"] = {"VIREN", "127.0.0.1", vPort};
  o.modalities["movescu"] = {"MOVESCU", "127.0.0.1", mPort};
  OrthancServer server(o);
  std::string why;
  if (!server.start(&why)) {
    std::cerr << "bench_pacs_retrieve: " << why << "\n";
    return 2;
  }
  SyntheticSeries s;
  s.studyUid = "1.2.826.0.1.3680043.10.543.77";
  s.seriesUid = "1.2.826.0.1.3680043.10.543.77.1";
  s.slices = kSlices;
  s.cols = s.rows = 512;
  const auto files = writeSyntheticSeries((work / "series").string(), s);
  if (files.size() != kSlices || !server.uploadAll(files, &why)) {
    std::cerr << "bench_pacs_retrieve: cannot fill Orthanc: " << why << "\n";
    return 2;
  }
  const dicomnet::PacsNode node{"Orthanc", server.aet(), "127.0.0.1", server.dicomPort()};
  const dicomnet::LocalAe local{"VIREN", vPort};
  const QString port = QString::number(server.dicomPort());
  const QStringList keys = {"-k", "QueryRetrieveLevel=SERIES",
                            "-k", QString("StudyInstanceUID=") + s.studyUid.c_str(),
                            "-k", QString("SeriesInstanceUID=") + s.seriesUid.c_str()};

  using Method = std::function<bool(const fs::path&, std::string*)>;
  const std::vector<std::pair<std::string, Method>> methods = {
      {"viren_cget",
       [&](const fs::path& out, std::string*) {
         return dicomnet::get(node, local, s.studyUid, s.seriesUid, out.string(),
                              nullProgress().range())
                    .completed == kSlices;
       }},
      {"viren_cmove",
       [&](const fs::path& out, std::string*) {
         return dicomnet::move(node, local, s.studyUid, s.seriesUid, out.string(),
                               nullProgress().range())
                    .completed == kSlices;
       }},
      {"dcmtk_getscu",
       [&](const fs::path& out, std::string* w) {
         return runTool("getscu",
                        QStringList{"-S", "-aet", "VIREN", "-aec", "ORTHANC", "-od",
                                    QString::fromStdString(out.string())} +
                            keys + QStringList{"127.0.0.1", port},
                        w);
       }},
      {"dcmtk_movescu",
       [&](const fs::path& out, std::string* w) {
         return runTool(
             "movescu",
             QStringList{"-S", "-aet", "MOVESCU", "-aec", "ORTHANC", "-aem", "MOVESCU", "--port",
                         QString::number(mPort), "-od", QString::fromStdString(out.string())} +
                 keys + QStringList{"127.0.0.1", port},
             w);
       }},
  };
  std::map<std::string, std::vector<double>> seconds;
  for (int r = 0; r < repeats; ++r)
    for (const auto& [name, run] : methods) {  // interleaved, so drift hits all alike
      const fs::path out = work / (name + "_" + std::to_string(r));
      fs::create_directories(out);
      const auto t0 = std::chrono::steady_clock::now();
      try {
        if (!run(out, &why)) {
          std::cerr << "bench_pacs_retrieve: " << name << ": " << why << "\n";
          return 1;
        }
      } catch (const std::exception& e) {
        std::cerr << "bench_pacs_retrieve: " << name << ": " << e.what() << "\n";
        return 1;
      }
      seconds[name].push_back(
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      if (countFiles(out) != kSlices) {
        std::cerr << "bench_pacs_retrieve: " << name << " wrote " << countFiles(out)
                  << " files, not " << kSlices << "\n";
        return 1;
      }
      fs::remove_all(out);
    }
  std::printf("{\"slices\":%d,\"size\":\"512x512 int16\",\"repeats\":%d", kSlices, repeats);
  for (auto& [name, v] : seconds) {
    std::sort(v.begin(), v.end());
    std::printf(",\"%s\":{\"median_s\":%.3f,\"min_s\":%.3f,\"max_s\":%.3f}", name.c_str(),
                v[v.size() / 2], v.front(), v.back());
  }
  std::printf("}\n");
  fs::remove_all(work);
  return 0;
}
