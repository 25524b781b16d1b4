/// \file OverviewPane.cpp
/// The Overview pane: the 3D overview, its control row and the surface / position read-out.
#include "OverviewPane.h"

#include <QBoxLayout>
#include <QCheckBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QResizeEvent>
#include <QSlider>
#include <QStackedWidget>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "NavigationPresenter.h"
#include "OverviewView.h"

namespace viren {

QString OverviewPane::noPathHint() {
  return tr("No path yet: compute a centerline (Centerline pane) or open a PATH.json");
}

OverviewPane::OverviewPane(NavigationPresenter& navigation, QWidget* parent)
    : QWidget(parent), nav_(navigation) {
  setObjectName("OverviewPane");

  // Without a path there is nothing to orient by: a plain hint replaces the 3D view instead of an
  // empty black scene.
  stack_ = new QStackedWidget;
  hint_ = new QLabel(noPathHint());
  hint_->setObjectName("OverviewHint");
  hint_->setAlignment(Qt::AlignCenter);
  hint_->setWordWrap(true);
  hint_->setMargin(12);
  view_ = new OverviewView(nav_);
  stack_->addWidget(hint_);
  stack_->addWidget(view_);

  // Percent on an integer slider; the scene takes a fraction in [0, 1].
  opacity_ = new QSlider(Qt::Horizontal);
  opacity_->setObjectName("OverviewOpacity");
  opacity_->setRange(0, 100);
  opacity_->setValue(static_cast<int>(std::lround(view_->surfaceOpacity() * 100)));
  opacity_->setToolTip(tr("Opacity of the lumen surface"));
  opacity_->setMinimumWidth(60);
  opacityValue_ = new QLabel;
  opacityValue_->setObjectName("OverviewOpacityValue");
  // Wide enough for "100 %", so the row does not shift while dragging.
  opacityValue_->setMinimumWidth(opacityValue_->fontMetrics().horizontalAdvance("100 %"));
  auto showOpacity = [this](int v) { opacityValue_->setText(tr("%1 %").arg(v)); };
  showOpacity(opacity_->value());
  connect(opacity_, &QSlider::valueChanged, this, [this, showOpacity](int v) {
    showOpacity(v);
    view_->setSurfaceOpacity(v / 100.0);
  });

  // One check box per scene part, named by the part's string (OverviewView::kSurface, ...), so the
  // pane, the view and the tests agree on the names.
  auto check = [this](const QString& text, const char* name, const char* part) {
    auto* c = new QCheckBox(text);
    c->setObjectName(name);
    c->setChecked(view_->partVisible(part));
    connect(c, &QCheckBox::toggled, this, [this, part](bool on) {
      view_->setPartVisible(part, on);
      // The opacity only means something while the surface is shown.
      if (QString(part) == OverviewView::kSurface) opacity_->setEnabled(on);
    });
    return c;
  };
  showSurface_ = check(tr("Surface"), "OverviewShowSurface", OverviewView::kSurface);
  showSkeleton_ = check(tr("Skeleton"), "OverviewShowSkeleton", OverviewView::kSkeleton);
  showPath_ = check(tr("Path"), "OverviewShowPath", OverviewView::kPath);
  showCamera_ = check(tr("Camera"), "OverviewShowCamera", OverviewView::kCamera);
  showSurface_->setToolTip(tr("The lumen surface (from the lumen mask)"));
  showSkeleton_->setToolTip(tr("The skeleton's branches"));
  showPath_->setToolTip(tr("The path flown; click it to move the endoscope there"));
  showCamera_->setToolTip(tr("The endoscope: its view frustum, image plane and up direction"));

  showCoverage_ = new QCheckBox(tr("Coverage"));
  showCoverage_->setObjectName("OverviewShowCoverage");
  showCoverage_->setToolTip(
      tr("Colour the surface by what the endoscope has shown: green seen, red unseen, blue "
         "reviewed (the Coverage pane)"));
  showCoverage_->setChecked(view_->coverageVisible());
  connect(showCoverage_, &QCheckBox::toggled, view_, &OverviewView::setCoverageVisible);

  reset_ = new QPushButton(tr("Reset view"));
  reset_->setObjectName("OverviewResetView");
  reset_->setToolTip(tr("Look from anterior again, fitting the organ"));
  connect(reset_, &QPushButton::clicked, view_, &OverviewView::resetCamera);

  info_ = new QLabel;
  info_->setObjectName("OverviewInfo");
  info_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  info_->setWordWrap(true);

  // The control row: opacity on the left, the check boxes and Reset view on the right; in a
  // narrow dock the two halves stack (resizeEvent).
  opacityGroup_ = new QWidget;
  auto* opacityRow = new QHBoxLayout(opacityGroup_);
  opacityRow->setContentsMargins(0, 0, 0, 0);
  opacityRow->setSpacing(6);
  opacityRow->addWidget(new QLabel(tr("Opacity")));
  opacityRow->addWidget(opacity_, 1);
  opacityRow->addWidget(opacityValue_);
  toggleGroup_ = new QWidget;
  auto* toggleRow = new QHBoxLayout(toggleGroup_);
  toggleRow->setContentsMargins(0, 0, 0, 0);
  toggleRow->setSpacing(6);
  toggleRow->addWidget(showSurface_);
  toggleRow->addWidget(showSkeleton_);
  toggleRow->addWidget(showPath_);
  toggleRow->addWidget(showCamera_);
  toggleRow->addStretch(1);
  toggleRow->addWidget(reset_);
  controlsBox_ = new QWidget;
  controls_ = new QBoxLayout(QBoxLayout::LeftToRight, controlsBox_);
  controls_->setContentsMargins(0, 0, 0, 0);
  controls_->setSpacing(6);
  controls_->addWidget(opacityGroup_, 1);
  controls_->addWidget(toggleGroup_);
  // Its width asks for no more than the wider half, so the pane can become narrow enough for
  // the halves to stack.
  controlsBox_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Fixed);
  controlsBox_->setMinimumWidth(
      std::max(opacityGroup_->minimumSizeHint().width(), toggleGroup_->sizeHint().width()));

  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  layout->setSpacing(4);
  layout->addWidget(stack_, 1);
  layout->addWidget(controlsBox_);
  // The coverage colours beside the read-out: the control row keeps its width.
  auto* infoRow = new QHBoxLayout;
  infoRow->setContentsMargins(0, 0, 0, 0);
  infoRow->addWidget(info_, 1);
  infoRow->addWidget(showCoverage_, 0, Qt::AlignTop);
  layout->addLayout(infoRow);

  // The path decides the hint / view switch and the enabled controls; the other signals only
  // change the read-out text.
  connect(&nav_, &NavigationPresenter::pathChanged, this, &OverviewPane::updateState);
  connect(&nav_, &NavigationPresenter::surfaceChanged, this, &OverviewPane::updateInfo);
  connect(&nav_, &NavigationPresenter::cameraChanged, this, &OverviewPane::updateInfo);
  connect(&nav_, &NavigationPresenter::stateChanged, this, &OverviewPane::updateInfo);
  connect(&nav_, &NavigationPresenter::preparingChanged, this, &OverviewPane::updateInfo);
  updateState();
}

OverviewPane::~OverviewPane() = default;

void OverviewPane::resizeEvent(QResizeEvent* e) {
  QWidget::resizeEvent(e);
  // The width one row needs: both halves at their preferred widths plus the spacing and the
  // margins; below it the halves go under each other.
  const QMargins m = layout()->contentsMargins();
  const int oneRow = opacityGroup_->minimumSizeHint().width() + controls_->spacing() +
                     toggleGroup_->sizeHint().width() + m.left() + m.right();
  const auto dir = width() >= oneRow ? QBoxLayout::LeftToRight : QBoxLayout::TopToBottom;
  // Only on a change of direction, so a resize does not relayout the row on every pixel.
  if (controls_->direction() == dir) return;
  controls_->setDirection(dir);
  controlsBox_->updateGeometry();  // one line or two: the pane's layout gives it its new height
}

void OverviewPane::updateState() {
  const bool hasPath = nav_.path() != nullptr;
  // static_cast to QWidget*: the conditional needs one type for the view and the label.
  stack_->setCurrentWidget(hasPath ? static_cast<QWidget*>(view_) : hint_);
  for (QWidget* w : std::initializer_list<QWidget*>{showSurface_, showSkeleton_, showPath_,
                                                    showCamera_, showCoverage_, reset_})
    w->setEnabled(hasPath);
  opacity_->setEnabled(hasPath && showSurface_->isChecked());
  updateInfo();
}

void OverviewPane::updateInfo() {
  if (!nav_.path()) {
    info_->clear();
    return;
  }
  // Two volumes, each named for what it measures: the voxels of the lumen (cavities filled, as
  // the path was computed in) and what the smoothed mesh encloses (a little less).
  QString surface;
  if (nav_.surface())
    surface = tr("Surface %1 mm\u00b2, mesh encloses %2 ml")
                  .arg(nav_.surfaceAreaMm2(), 0, 'f', 0)
                  .arg(nav_.surfaceEnclosedVolumeMl(), 0, 'f', 1);
  else if (nav_.preparing())
    surface = tr("Surface: being computed");
  else if (nav_.canPrepare())
    surface = tr("Surface: not prepared");
  else
    surface = tr("No surface (no lumen mask)");
  // The lumen's volume is added only once its item exists (it may still be prepared).
  if (nav_.lumen())
    surface += QStringLiteral(" \u00b7 ") +
               tr("lumen volume (cavities filled) %1 ml").arg(nav_.lumenVolumeMl(), 0, 'f', 1);
  // The length of the frames actually flown when there are any, else the length the path item
  // states.
  const double length = nav_.frames() ? nav_.frames()->length() : nav_.path()->lengthMm();
  const QString camera =
      tr("camera at %1 of %2 mm").arg(nav_.pathPosition(), 0, 'f', 1).arg(length, 0, 'f', 1);
  info_->setText(surface + QStringLiteral(" \u00b7 ") + camera);
}

}  // namespace viren
