#pragma once
// A study for the report tests: the stenosis tube's CT with DICOM-like metadata, its lumen as a
// label map, the path along its axis, findings (given out of path order, with key images of
// known sizes unless asked otherwise) and two measurements. A QGuiApplication on the offscreen
// platform for the text layout.
#include <QBuffer>
#include <QGuiApplication>
#include <QImage>
#include <QPainter>
#include <memory>
#include <string>

#include "StenosisTube.h"
#include "viren/core/Finding.h"
#include "viren/core/LabelMap.h"
#include "viren/core/Measurement.h"
#include "viren/core/PathItem.h"
#include "viren/core/Study.h"

namespace viren::test {

inline void ensureGuiApp() {
  if (QCoreApplication::instance()) return;
  if (!qEnvironmentVariableIsSet("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  static int argc = 1;
  static char name[] = "viren_report_tests";
  static char* argv[] = {name, nullptr};
  static QGuiApplication app(argc, argv);
}

inline std::string pngOfSize(int w, int h) {
  QImage img(w, h, QImage::Format_RGB32);
  img.fill(QColor(10, 200, 30));
  QByteArray bytes;
  QBuffer buf(&bytes);
  buf.open(QIODevice::WriteOnly);
  img.save(&buf, "PNG");
  return bytes.toStdString();
}

inline constexpr const char* kStudyUid = "1.2.826.0.1.3680043.2.1125.77.1";

struct ReportStudy {
  Study study;
  ItemId volume = 0, labelMap = 0, path = 0;
  StenosisTube tube;

  /// `arcs`: the findings' arc lengths in the order they are added; `keyImages`: give each one
  /// an endoscopic (64 x 48) and an axial (40 x 30) image.
  explicit ReportStudy(const std::vector<double>& arcs = {62.5, 12.34, 40.06},
                       bool keyImages = true) {
    tube.ct->metadata().patientName = "DOE^JANE";
    tube.ct->metadata().patientId = "PID-998877";
    tube.ct->metadata().patientBirthDate = "19610203";
    tube.ct->metadata().patientSex = "F";
    tube.ct->metadata().studyDate = "20261220";
    tube.ct->metadata().modality = "CT";
    tube.ct->metadata().seriesDescription = "Thorax 1.0 B30f";
    tube.ct->metadata().institutionName = "General Hospital";
    tube.ct->metadata().extra["study_instance_uid"] = kStudyUid;
    auto vi = std::make_shared<VolumeItem>(tube.ct);
    vi->setName("tube");
    volume = study.addItem(vi);
    auto lm = std::make_shared<LabelMapItem>(std::make_shared<Volume>(tube.lumen->clone()),
                                             std::vector<Label>{Label{1, "Colon", {}, true}});
    lm->setName("mask");
    lm->setProvenance({{volume}, "test", ""});
    labelMap = study.addItem(lm);
    auto p = std::make_shared<PathItem>(StenosisTube::path());
    p->setProvenance({{labelMap}, "test", ""});
    path = study.addItem(p);
    const char* categories[] = {"polyp", "mass", "stenosis", "diverticulum", "other"};
    for (std::size_t i = 0; i < arcs.size(); ++i) {
      FindingData f;
      f.category = categories[i % 5];
      f.pathId = path;
      f.arcLengthMm = arcs[i];
      f.pointMm = {2, 0, arcs[i] - 40};
      f.hasCamera = true;
      f.camera.positionMm = {0, 0, arcs[i] - 45};
      f.camera.forward = {0, 0, 1};
      f.camera.up = {0, -1, 0};
      f.camera.fieldOfViewDeg = 90;
      f.sizeMm = 4.25 + static_cast<double>(i);
      f.confidence = FindingConfidence::High;
      f.note = "note " + std::to_string(i) + " <b>&";
      if (keyImages) {
        f.keyImages.push_back({"endoscopic", pngOfSize(64, 48)});
        f.keyImages.push_back({"axial", pngOfSize(40, 30)});
      }
      auto fi = std::make_shared<FindingItem>(f);
      fi->setProvenance({{volume}, "marked", ""});
      study.addItem(fi);
    }
    MeasurementData ruler;
    ruler.kind = MeasurementKind::Ruler;
    ruler.pointsMm = {{0, 0, 0}, {3, 4, 0}};
    auto m = std::make_shared<MeasurementItem>(ruler);
    m->setName("Ruler 1");
    m->setProvenance({{volume}, "placed", ""});
    study.addItem(m);
    MeasurementData angle;
    angle.kind = MeasurementKind::Angle;
    angle.pointsMm = {{1, 0, 0}, {0, 0, 0}, {0, 1, 0}};
    auto a = std::make_shared<MeasurementItem>(angle);
    a->setName("Angle 1");
    a->setProvenance({{volume}, "placed", ""});
    study.addItem(a);
    study.setActiveVolume(volume);
  }
};

}  // namespace viren::test
