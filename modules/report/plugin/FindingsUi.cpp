#include "FindingsUi.h"

#include <QBuffer>
#include <QDockWidget>
#include <QMessageBox>
#include <algorithm>

#include "FindingsPane.h"
#include "FindingsPresenter.h"
#include "viren/core/NavigationPosition.h"
#include "viren/core/Study.h"
#include "viren/ui/SliceViewerModel.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

namespace {

constexpr const char* kPaneId = "viren.report.findings";
/// Key images are taken at this size (the sources keep their aspect within it).
const QSize kKeyImageSize(512, 512);

std::string png(const QImage& image) {
  QByteArray bytes;
  QBuffer buffer(&bytes);
  buffer.open(QIODevice::WriteOnly);
  image.save(&buffer, "PNG");
  return bytes.toStdString();
}

}  // namespace

FindingOverlays::FindingOverlays(FindingsPresenter& presenter, SliceViewerModel& viewer,
                                 QObject* parent)
    : QObject(parent), presenter_(presenter), viewer_(viewer) {
  connect(&presenter_, &FindingsPresenter::changed, this, &FindingOverlays::refresh);
  connect(&presenter_, &FindingsPresenter::selectionChanged, this, &FindingOverlays::refresh);
  // Closing a study clears the viewer's overlays; a new volume brings its findings.
  connect(&viewer_, &SliceViewerModel::volumeChanged, this, &FindingOverlays::refresh);
  refresh();
}

void FindingOverlays::refresh() {
  QStringList ids;
  for (const FindingRow& r : presenter_.rows()) {
    auto f = presenter_.study().itemAs<FindingItem>(r.id);
    if (!f) continue;
    WorldOverlay o;
    o.id = QStringLiteral("finding.%1").arg(r.id);
    o.points = {f->data().pointMm};
    o.color = r.color;
    o.pointSize = r.id == presenter_.selected() ? 12 : 9;
    o.fadeMm = 5;
    o.label = QString::number(r.number);
    viewer_.setWorldOverlay(std::move(o));
    ids << QStringLiteral("finding.%1").arg(r.id);
  }
  for (const QString& old : ids_)
    if (!ids.contains(old)) viewer_.removeWorldOverlay(old);
  ids_ = ids;
}

FindingsUi::FindingsUi(UiContext& ui, const std::string& moduleName)
    : ui_(ui),
      name_(moduleName),
      presenter_(std::make_unique<FindingsPresenter>(ui.study, &ui.viewer.navigation())),
      overlays_(std::make_unique<FindingOverlays>(*presenter_, ui.viewer)) {
  FindingsPresenter* p = presenter_.get();
  ui.panes.add(name_, std::make_unique<PaneFactory>(
                          PaneFactory{kPaneId, tr("Findings"), Qt::RightDockWidgetArea,
                                      [p](UiContext& c, QWidget* parent) -> QWidget* {
                                        return new FindingsPane(c, *p, parent);
                                      }}));
  NavigationPosition* position = &ui.viewer.navigation();
  connect(position, &NavigationPosition::findingRequested, this,
          [this](const Vec3& pointMm, bool fromCamera) { mark(pointMm, fromCamera); });
  ActionEntry action{"Tools", tr("Mark finding"), QKeySequence(),
                     [this](UiContext&) { markAtView(); }};
  action.toolBar = true;
  ui.actions.add(name_, std::make_unique<ActionEntry>(std::move(action)));
  ui.viewer.contextMenu().add(name_, std::make_unique<SliceMenuEntry>(SliceMenuEntry{
                                         tr("Mark finding here"), [position](const Vec3& worldMm) {
                                           position->requestFinding(worldMm, false);
                                         }}));
}

// The registries' entries go with the window that owns them (a later window registers anew).
FindingsUi::~FindingsUi() = default;

void FindingsUi::mark(const Vec3& pointMm, bool fromCamera) {
  if (!ui_.study.activeVolume()) {
    QMessageBox::information(ui_.mainWindow, tr("Mark finding"),
                             tr("Open a study first: a finding is marked on a volume."));
    return;
  }
  // Every source's picture, in their order; one that cannot (a hidden view) gives none.
  auto keyImages = [this](const Vec3& point) {
    std::vector<KeyImageSource*> sources;
    if (ui_.keyImages) sources = ui_.keyImages->all();
    std::stable_sort(sources.begin(), sources.end(),
                     [](const auto* a, const auto* b) { return a->order < b->order; });
    std::vector<KeyImage> out;
    for (KeyImageSource* s : sources) {
      const QImage image = s->grab(point, kKeyImageSize);
      if (!image.isNull()) out.push_back({s->view.toStdString(), png(image)});
    }
    return out;
  };
  try {
    presenter_->mark(pointMm, fromCamera, keyImages);
  } catch (const std::exception& e) {
    QMessageBox::warning(ui_.mainWindow, tr("Mark finding"), QString::fromUtf8(e.what()));
    return;
  }
  // The pane in front with the new finding selected, ready for Edit.
  if (ui_.mainWindow)
    if (auto* dock = ui_.mainWindow->findChild<QDockWidget*>(kPaneId)) {
      dock->show();
      dock->raise();
    }
}

void FindingsUi::markAtView() {
  NavigationPosition& position = ui_.viewer.navigation();
  if (position.valid() && position.requestFindingAtView()) return;
  if (!ui_.viewer.volume()) {
    QMessageBox::information(ui_.mainWindow, tr("Mark finding"),
                             tr("Open a study first: a finding is marked on a volume."));
    return;
  }
  mark(ui_.viewer.crosshair(), false);
}

}  // namespace viren
