#pragma once
// The PACS of the network tests: an Orthanc (tests/common/OrthancServer.h) that knows the
// workstation as VIREN at 127.0.0.1 on a free port (the C-MOVE destination), filled with
// synthetic studies of two patients (several dates, modalities, series) and, where the shared
// data is there, copies of the real JPEG-2000 series with the UIDs it lacks.
//
//   patient DOE^JANE (PA): study A1 20240110 CT "CT COLON" ACC1, series A1a (CT, 10 slices)
//                          and A1b (CT, 2 slices, "CORONAL");
//                          study A2 20240305 MR "MR PELVIS" ACC2, series A2 (MR, 2 slices)
//   patient MÜLLER^HANS (PB, Latin-1): study B1 20231120 CT, series B1 (CT, 3 slices)
//   patient JPEG2000^REAL (J2K): study J 20221208, the 20 JPEG-2000 slices (when present)

#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <string>

#include "OrthancServer.h"
#include "TestData.h"
#include "viren/dicomnet/Dimse.h"

namespace viren::test {

struct PacsTestEnv {
  static constexpr const char* kStudyA1 = "1.2.826.0.1.3680043.10.543.1";
  static constexpr const char* kSeriesA1a = "1.2.826.0.1.3680043.10.543.1.1";
  static constexpr const char* kSeriesA1b = "1.2.826.0.1.3680043.10.543.1.2";
  static constexpr const char* kStudyA2 = "1.2.826.0.1.3680043.10.543.2";
  static constexpr const char* kSeriesA2 = "1.2.826.0.1.3680043.10.543.2.1";
  static constexpr const char* kStudyB1 = "1.2.826.0.1.3680043.10.543.3";
  static constexpr const char* kSeriesB1 = "1.2.826.0.1.3680043.10.543.3.1";
  static constexpr const char* kStudyJ = "1.2.826.0.1.3680043.10.543.4";
  static constexpr const char* kSeriesJ = "1.2.826.0.1.3680043.10.543.4.1";

  std::filesystem::path dir;
  int movePort = 0;
  int jpeg2000Files = 0;  // 0 when the shared data is absent
  std::unique_ptr<OrthancServer> server;

  /// Starts and fills the server; false with the reason (kOrthancMissing when absent).
  bool start(std::string* why, bool withData = true) {
    dir = scratchDir("pacs_env");
    movePort = freeTcpPort();
    OrthancServer::Options o;
    o.modalities["viren"] = {"VIREN", "127.0.0.1", movePort};
    server = std::make_unique<OrthancServer>(o);
    if (!server->start(why)) return false;
    if (!withData) return true;
    auto series = [&](const char* study, const char* uid, const std::string& date,
                      const std::string& modality, int slices) {
      SyntheticSeries s;
      s.studyUid = study;
      s.seriesUid = uid;
      s.studyDate = date;
      s.modality = modality;
      s.slices = slices;
      s.patientId = "PA";
      return s;
    };
    SyntheticSeries a1a = series(kStudyA1, kSeriesA1a, "20240110", "CT", 10);
    a1a.accessionNumber = "ACC1";
    SyntheticSeries a1b = a1a;
    a1b.seriesUid = kSeriesA1b;
    a1b.seriesNumber = "2";
    a1b.seriesDescription = "CORONAL";
    a1b.slices = 2;
    SyntheticSeries a2 = series(kStudyA2, kSeriesA2, "20240305", "MR", 2);
    a2.accessionNumber = "ACC2";
    a2.studyDescription = "MR PELVIS";
    SyntheticSeries b1 = series(kStudyB1, kSeriesB1, "20231120", "CT", 3);
    b1.characterSet = "ISO_IR 100";
    b1.patientName = "M\xDCLLER^HANS";  // Latin-1
    b1.patientId = "PB";
    b1.patientSex = "M";
    b1.studyDescription = "CT THORAX";
    for (const auto& [name, s] : {std::pair{"a1a", a1a}, {"a1b", a1b}, {"a2", a2}, {"b1", b1}}) {
      const auto files = writeSyntheticSeries((dir / name).string(), s);
      if (files.empty()) {
        *why = "cannot write the synthetic series " + std::string(name);
        return false;
      }
      if (!server->uploadAll(files, why)) return false;
    }
    std::string skip;
    const auto j2k = writeJpeg2000Copies((dir / "j2k").string(), kStudyJ, kSeriesJ, "J2K", &skip);
    if (!j2k.empty()) {
      if (!server->uploadAll(j2k, why)) return false;
      jpeg2000Files = static_cast<int>(j2k.size());
    }
    return true;
  }

  dicomnet::PacsNode node() const {
    return {"Orthanc", server->aet(), "127.0.0.1", server->dicomPort()};
  }
  dicomnet::LocalAe local() const { return {"VIREN", movePort}; }
  /// The CLI's node options.
  std::string cliNode() const {
    return "--host 127.0.0.1 --port " + std::to_string(server->dicomPort()) + " --called-aet " +
           server->aet();
  }
};

}  // namespace viren::test

/// Starts `env` (a PacsTestEnv) or skips the test when Orthanc is not installed.
#define VIREN_START_PACS(env, ...)                                      \
  ::viren::test::PacsTestEnv env;                                       \
  do {                                                                  \
    std::string why_;                                                   \
    if (!env.start(&why_, ##__VA_ARGS__)) {                             \
      if (why_ == ::viren::test::kOrthancMissing) GTEST_SKIP() << why_; \
      FAIL() << why_;                                                   \
    }                                                                   \
  } while (0)
