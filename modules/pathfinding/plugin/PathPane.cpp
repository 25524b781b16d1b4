#include "PathPane.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QMessageBox>
#include <QPushButton>
#include <QRegularExpression>
#include <QScrollArea>
#include <QTabWidget>
#include <QVBoxLayout>
#include <cmath>
#include <iterator>

#include "PathPresenter.h"
#include "PathView3D.h"
#include "viren/core/DerivedItems.h"
#include "viren/core/LabelMap.h"
#include "viren/core/Study.h"
#include "viren/core/Volume.h"
#include "viren/path/CenterlineParameters.h"
#include "viren/ui/FormWidgets.h"
#include "viren/ui/SaveGuard.h"

namespace viren {

namespace {

// A result value: selectable so numbers can be copied into a report; the object name is what
// the GUI tests look the label up by.
QLabel* valueLabel(const char* objectName) {
  auto* l = new QLabel(QStringLiteral("-"));
  l->setObjectName(objectName);
  l->setTextInteractionFlags(Qt::TextSelectableByMouse);
  return l;
}

/// A spin box with the limits, default, step, decimals, unit and help of a parameter of the
/// centerline table (the CLI and the PATH.json reader check the same range).
QDoubleSpinBox* parameterSpinBox(const path::NumericParameter& p, const char* objectName) {
  auto* b =
      doubleSpinBox(p.min, p.max, p.defaultValue, p.step, QStringLiteral(" ") + p.unit, p.decimals);
  b->setObjectName(objectName);
  b->setToolTip(QString::fromUtf8(p.help));
  return b;
}
}  // namespace

// The pane only shows and edits the presenter's state: every widget is created here with a Qt
// parent (through its layout), so the pane owns them, while the presenter outlives the pane and
// is shared with the module's menu actions.
PathPane::PathPane(PathPresenter& presenter, QWidget* parent) : QWidget(parent), s_(presenter) {
  setObjectName("CenterlinePane");
  auto* outer = new QVBoxLayout(this);
  outer->setContentsMargins(4, 4, 4, 4);
  status_ = new QLabel;
  status_->setObjectName("PathStatus");
  status_->setWordWrap(true);
  outer->addWidget(status_);
  // Two tabs: what to compute, and what came out (with the 3D view, which needs the height).
  tabs_ = new QTabWidget;
  tabs_->setObjectName("PathTabs");
  outer->addWidget(tabs_, 1);
  tabs_->addTab(buildSetupTab(), tr("Setup"));
  tabs_->addTab(buildResultTab(), tr("Result and 3D"));
  compute_ = new QPushButton(tr("Compute centerline"));
  compute_->setObjectName("ComputePathButton");
  outer->addWidget(compute_);

  // Connections first, then one sync in each direction: the widgets' values become the options,
  // and the presenter's inputs and result fill the widgets.
  connectPresenter();
  connectWidgets();
  syncOptions();
  refreshInputs();
  showResult();
}

QWidget* PathPane::buildSetupTab() {
  // The options are taller than a docked pane often is: they scroll.
  auto* scroll = new QScrollArea;
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  auto* controls = new QWidget;
  auto* layout = new QVBoxLayout(controls);
  layout->setContentsMargins(2, 4, 2, 4);
  layout->addWidget(buildObjectBox());
  layout->addWidget(buildMethodBox());
  layout->addStretch(1);
  scroll->setWidget(controls);
  return scroll;
}

QWidget* PathPane::buildObjectBox() {
  auto* inBox = new QGroupBox(tr("Object and end points"));
  auto* inForm = new QFormLayout(inBox);
  mask_ = new QComboBox;
  mask_->setObjectName("PathMaskCombo");
  mask_->setToolTip(tr("The hollow organ: a label map of the study or a uint8 mask volume"));
  label_ = new QComboBox;
  label_->setObjectName("PathLabelCombo");
  inForm->addRow(tr("Mask"), mask_);
  inForm->addRow(tr("Label"), label_);
  start_ = new QLineEdit;
  start_->setObjectName("PathStartEdit");
  target_ = new QLineEdit;
  target_->setObjectName("PathTargetEdit");
  for (QLineEdit* e : {start_, target_}) {
    e->setPlaceholderText(tr("x, y, z (mm, LPS)"));
    e->setToolTip(tr("World position in mm (LPS, as the status bar shows it)"));
  }
  setStart_ = new QPushButton(tr("Set start here"));
  setStart_->setObjectName("SetStartButton");
  setStart_->setToolTip(tr("Start at the crosshair position"));
  setTarget_ = new QPushButton(tr("Set target here"));
  setTarget_->setObjectName("SetTargetButton");
  setTarget_->setToolTip(tr("Target at the crosshair position"));
  auto* startRow = new QHBoxLayout;
  startRow->addWidget(start_, 1);
  startRow->addWidget(setStart_);
  auto* targetRow = new QHBoxLayout;
  targetRow->addWidget(target_, 1);
  targetRow->addWidget(setTarget_);
  inForm->addRow(tr("Start"), startRow);
  inForm->addRow(tr("Target"), targetRow);
  // The seeds placed for region growing usually sit at the two ends of the organ, so they are a
  // quick way to get start and target.
  fromSeeds_ = new QPushButton(tr("From seeds"));
  fromSeeds_->setObjectName("PathFromSeedsButton");
  fromSeeds_->setToolTip(
      tr("Start at the first seed of the seed list (Tools > Seeds), target at "
         "the last one when there are two or more"));
  swap_ = new QPushButton(tr("Swap"));
  swap_->setObjectName("SwapStartTargetButton");
  auto* seedRow = new QHBoxLayout;
  seedRow->addWidget(fromSeeds_);
  seedRow->addWidget(swap_);
  seedRow->addStretch(1);
  inForm->addRow(seedRow);
  // Ends proposed from the skeleton: shown (label and yellow markers) until the user accepts.
  propose_ = new QPushButton(tr("Propose ends"));
  propose_->setObjectName("ProposeEndsButton");
  propose_->setToolTip(
      tr("Compute the object's skeleton (in the background) and propose its two end points "
         "farthest apart along it as start and target"));
  acceptProposal_ = new QPushButton(tr("Accept"));
  acceptProposal_->setObjectName("AcceptProposedEndsButton");
  dismissProposal_ = new QPushButton(tr("Dismiss"));
  dismissProposal_->setObjectName("DismissProposedEndsButton");
  proposal_ = new QLabel;
  proposal_->setObjectName("ProposedEndsLabel");
  proposal_->setWordWrap(true);
  auto* proposeRow = new QHBoxLayout;
  proposeRow->addWidget(propose_);
  proposeRow->addWidget(acceptProposal_);
  proposeRow->addWidget(dismissProposal_);
  proposeRow->addStretch(1);
  inForm->addRow(proposeRow);
  inForm->addRow(proposal_);
  showProposal();
  return inBox;
}

QWidget* PathPane::buildMethodBox() {
  auto* optBox = new QGroupBox(tr("Method"));
  auto* optForm = new QFormLayout(optBox);
  method_ = new QComboBox;
  method_->setObjectName("PathMethodCombo");
  method_->addItem(tr("Thinning (skeleton graph)"), "thinning");
  method_->addItem(tr("Distance (penalised route)"), "distance");
  variant_ = new QComboBox;
  variant_->setObjectName("PathVariantCombo");
  variant_->addItem(tr("VirEn (topology-preserving)"), "viren");
  variant_->addItem(tr("Ma-Sonka (as published)"), "ma-sonka");
  optForm->addRow(tr("Method"), method_);
  optForm->addRow(tr("Thinning"), variant_);
  // The check boxes start at the pipeline's defaults so the pane computes what the CLI computes.
  const path::CenterlineOptions defaults;
  prune_ = new QCheckBox(tr("Prune short side branches"));
  prune_->setObjectName("PathPruneCheck");
  prune_->setChecked(defaults.pruneEnabled);
  optForm->addRow(prune_);
  // Limits, defaults and help of the numbers come from the one table the CLI and the PATH.json
  // reader use (CenterlineParameters.h).
  pruneFactor_ = parameterSpinBox(path::kPruneFactor, "PathPruneFactor");
  pruneMin_ = parameterSpinBox(path::kPruneMinMm, "PathPruneMinMm");
  optForm->addRow(tr("Prune factor"), pruneFactor_);
  optForm->addRow(tr("Min length"), pruneMin_);
  step_ = parameterSpinBox(path::kStepMm, "PathStepMm");
  optForm->addRow(tr("Step"), step_);
  fillCavities_ = new QCheckBox(tr("Fill enclosed cavities first"));
  fillCavities_->setObjectName("PathFillCavities");
  fillCavities_->setChecked(defaults.preparation.fillCavities);
  optForm->addRow(fillCavities_);
  closeMm_ = parameterSpinBox(path::kCloseMm, "PathCloseMm");
  // The spin box minimum (0) means no closing: shown as "off".
  closeMm_->setSpecialValueText(tr("off"));
  closeMm_->setToolTip(
      closeMm_->toolTip() +
      tr(". A region grown on noisy CT is full of handles; each leaves a loop and an off-centre "
         "skeleton. About one voxel (e.g. 1.5 mm) cleans such masks: on the chest CT airway it "
         "closes 43 of 44 handles and centres the path in the trachea."));
  optForm->addRow(tr("Close handles"), closeMm_);
  return optBox;
}

QWidget* PathPane::buildResultTab() {
  auto* resultPage = new QWidget;
  auto* resultLayout = new QVBoxLayout(resultPage);
  resultLayout->setContentsMargins(2, 4, 2, 2);
  auto* grid = new QGridLayout;
  length_ = valueLabel("PathLengthValue");
  points_ = valueLabel("PathPointsValue");
  skeletonVoxels_ = valueLabel("PathSkeletonVoxelsValue");
  endPoints_ = valueLabel("PathEndPointsValue");
  junctions_ = valueLabel("PathJunctionsValue");
  seconds_ = valueLabel("PathSecondsValue");
  lumenVolume_ = valueLabel("PathLumenVolumeValue");
  lumenVolume_->setToolTip(
      tr("Volume of the lumen the path was computed in: the mask's voxels with enclosed "
         "cavities filled (and handles closed), as the overview reports it"));
  meshVolume_ = valueLabel("PathMeshVolumeValue");
  meshVolume_->setToolTip(
      tr("Volume the lumen's surface mesh encloses (smoothed, so slightly less than the voxels)"));
  // Two label/value pairs per grid row; columns 1 and 3 hold the values and take the stretch.
  const std::pair<QString, QLabel*> cells[] = {
      {tr("Length"), length_},           {tr("Points"), points_},
      {tr("Skeleton"), skeletonVoxels_}, {tr("End points"), endPoints_},
      {tr("Junctions"), junctions_},     {tr("Time"), seconds_},
      {tr("Lumen"), lumenVolume_},       {tr("Mesh"), meshVolume_}};
  const int cellCount = static_cast<int>(std::size(cells));
  for (int i = 0; i < cellCount; ++i) {
    grid->addWidget(new QLabel(cells[i].first), i / 2, (i % 2) * 2);
    grid->addWidget(cells[i].second, i / 2, (i % 2) * 2 + 1);
  }
  const int row = cellCount / 2;
  grid->setColumnStretch(1, 1);
  grid->setColumnStretch(3, 1);
  showSkeleton_ = new QCheckBox(tr("Show skeleton"));
  showSkeleton_->setObjectName("PathShowSkeleton");
  showSkeleton_->setChecked(s_.showSkeleton());
  showPath_ = new QCheckBox(tr("Show path"));
  showPath_->setObjectName("PathShowPath");
  showPath_->setChecked(s_.showPath());
  grid->addWidget(showSkeleton_, row, 0, 1, 2);
  grid->addWidget(showPath_, row, 2, 1, 2);
  savePath_ = new QPushButton(tr("Save path..."));
  savePath_->setObjectName("SavePathButton");
  saveSkeleton_ = new QPushButton(tr("Save skeleton..."));
  saveSkeleton_->setObjectName("SaveSkeletonButton");
  grid->addWidget(savePath_, row + 1, 0, 1, 2);
  grid->addWidget(saveSkeleton_, row + 1, 2, 1, 2);
  resultLayout->addLayout(grid);
  // The 3D view gets the tab's remaining height (stretch 1), with a floor so it stays usable.
  view3d_ = new PathView3D;
  view3d_->setMinimumHeight(200);
  resultLayout->addWidget(view3d_, 1);
  resetView_ = new QPushButton(tr("Reset 3D view"));
  resetView_->setObjectName("PathReset3DButton");
  // Armed by one of these, the next click on the surface sets that end (snapped into the lumen).
  pickStart3d_ = new QPushButton(tr("Pick start in 3D"));
  pickStart3d_->setObjectName("PickStart3DButton");
  pickTarget3d_ = new QPushButton(tr("Pick target in 3D"));
  pickTarget3d_->setObjectName("PickTarget3DButton");
  for (QPushButton* b : {pickStart3d_, pickTarget3d_}) {
    b->setCheckable(true);
    b->setToolTip(tr("Then click on the lumen's surface in the 3D view"));
  }
  auto* viewRow = new QHBoxLayout;
  viewRow->addWidget(pickStart3d_);
  viewRow->addWidget(pickTarget3d_);
  viewRow->addStretch(1);
  viewRow->addWidget(resetView_);
  resultLayout->addLayout(viewRow);
  return resultPage;
}

void PathPane::connectPresenter() {
  connect(&s_, &PathPresenter::inputsChanged, this, &PathPane::refreshInputs);
  // Switch to the result tab only for a new result; a re-emit for the same one (markers toggled,
  // undo) leaves the user on the tab they chose. shown_ remembers which result that was.
  connect(&s_, &PathPresenter::resultChanged, this, [this] {
    if (s_.result() && s_.result() != shown_) tabs_->setCurrentIndex(1);  // a new result
    shown_ = s_.result();
    showResult();
  });
  // A new run clears the previous error so the status line shows the progress hint instead.
  connect(&s_, &PathPresenter::computingChanged, this, [this](bool) {
    if (s_.isComputing()) lastError_.clear();
    updateStatus();
  });
  // The presenter emits failed() on the GUI thread (BackgroundJob reports back on the thread that
  // started it), so the slots below may touch widgets directly.
  connect(&s_, &PathPresenter::failed, this, &PathPane::showError);
  connect(&s_, &PathPresenter::canceled, this, [this] {
    lastError_ = tr("Canceled.");
    updateStatus();
  });
  // Not started because other work runs: said in the pane, without a box over that work.
  connect(&s_, &PathPresenter::notStarted, this, [this](const QString& why) {
    lastError_ = why;
    updateStatus();
  });
}

void PathPane::connectWidgets() {
  // activated, not currentIndexChanged: only a choice the user made is sent to the presenter; the
  // combo being refilled in refreshInputs must not write back.
  connect(mask_, qOverload<int>(&QComboBox::activated), this,
          [this](int i) { s_.setMaskItem(mask_->itemData(i).toULongLong()); });
  connect(label_, qOverload<int>(&QComboBox::activated), this,
          [this](int i) { s_.setMaskLabel(label_->itemData(i).toInt()); });
  // The presenter asks the view model for the crosshair; the pane does not know the slice viewer.
  connect(setStart_, &QPushButton::clicked, &s_, &PathPresenter::setStartAtCrosshair);
  connect(setTarget_, &QPushButton::clicked, &s_, &PathPresenter::setTargetAtCrosshair);
  // A typed point that does not parse is put back to the presenter's (nothing is half set).
  connect(start_, &QLineEdit::editingFinished, this, [this] {
    if (auto p = parsePoint(start_->text()))
      s_.setStart(p);
    else if (start_->text().trimmed().isEmpty())
      s_.setStart(std::nullopt);
    else
      start_->setText(formatPoint(s_.start()));
  });
  connect(target_, &QLineEdit::editingFinished, this, [this] {
    if (auto p = parsePoint(target_->text()))
      s_.setTarget(p);
    else if (target_->text().trimmed().isEmpty())
      s_.setTarget(std::nullopt);
    else
      target_->setText(formatPoint(s_.target()));
  });
  connect(fromSeeds_, &QPushButton::clicked, this, [this] {
    if (!s_.takeSeeds())
      showError(tr("There are no seeds: place them with Tools > Seeds (Segmentation)."));
  });
  // Copies first: setStart emits inputsChanged, which refreshes the fields from the presenter.
  connect(swap_, &QPushButton::clicked, this, [this] {
    const auto a = s_.start(), b = s_.target();
    s_.setStart(b);
    s_.setTarget(a);
  });
  // Every option widget writes the whole option set back (syncOptions), so the presenter's options
  // always match what the pane shows, also for the menu actions that compute without the button.
  connect(method_, qOverload<int>(&QComboBox::currentIndexChanged), this, &PathPane::syncOptions);
  connect(variant_, qOverload<int>(&QComboBox::currentIndexChanged), this, &PathPane::syncOptions);
  for (QCheckBox* c : {prune_, fillCavities_})
    connect(c, &QCheckBox::toggled, this, &PathPane::syncOptions);
  for (QDoubleSpinBox* b : {pruneFactor_, pruneMin_, step_, closeMm_})
    connect(b, qOverload<double>(&QDoubleSpinBox::valueChanged), this, &PathPane::syncOptions);
  // A spin box being edited has not emitted its value yet: sync once more before computing.
  connect(compute_, &QPushButton::clicked, this, [this] {
    syncOptions();
    s_.compute();
  });
  connect(showSkeleton_, &QCheckBox::toggled, &s_, &PathPresenter::setShowSkeleton);
  connect(showPath_, &QCheckBox::toggled, &s_, &PathPresenter::setShowPath);
  connect(savePath_, &QPushButton::clicked, this, &PathPane::savePath);
  connect(resetView_, &QPushButton::clicked, view3d_, &PathView3D::resetCamera);
  connect(saveSkeleton_, &QPushButton::clicked, this, &PathPane::saveSkeleton);
  connect(propose_, &QPushButton::clicked, this, [this] {
    syncOptions();  // the skeleton with the pruning the pane shows
    s_.proposeEnds();
  });
  connect(acceptProposal_, &QPushButton::clicked, &s_, &PathPresenter::acceptProposedEnds);
  connect(dismissProposal_, &QPushButton::clicked, &s_, &PathPresenter::dismissProposedEnds);
  connect(&s_, &PathPresenter::proposalChanged, this, &PathPane::showProposal);
  // One armed at a time; a pick disarms it.
  connect(pickStart3d_, &QPushButton::toggled, this, [this](bool on) {
    if (on) pickTarget3d_->setChecked(false);
  });
  connect(pickTarget3d_, &QPushButton::toggled, this, [this](bool on) {
    if (on) pickStart3d_->setChecked(false);
  });
  connect(view3d_, &PathView3D::surfacePicked, this, [this](const Vec3& w) {
    if (!pickStart3d_->isChecked() && !pickTarget3d_->isChecked()) return;
    const bool start = pickStart3d_->isChecked();
    pickStart3d_->setChecked(false);
    pickTarget3d_->setChecked(false);
    s_.setEndAtSurfacePoint(start, w);
  });
}

void PathPane::showProposal() {
  const auto& p = s_.proposedEnds();
  propose_->setEnabled(!s_.isProposing());
  acceptProposal_->setVisible(p.has_value());
  dismissProposal_->setVisible(p.has_value());
  if (s_.isProposing())
    proposal_->setText(tr("Computing the skeleton to propose the ends..."));
  else if (p)
    proposal_->setText(tr("Proposed (yellow): start %1, target %2, %3 mm apart along the skeleton")
                           .arg(formatPoint(p->startMm), formatPoint(p->targetMm))
                           .arg(p->lengthMm, 0, 'f', 1));
  else
    proposal_->clear();
  proposal_->setVisible(!proposal_->text().isEmpty());
}

// Accepts "x, y, z", "x; y; z" or "x y z" in world LPS mm, as the status bar and formatPoint write
// them; anything else (or a non-finite number) is no point.
std::optional<Vec3> PathPane::parsePoint(const QString& text) {
  const QStringList parts = text.split(QRegularExpression("[,;\\s]+"), Qt::SkipEmptyParts);
  if (parts.size() != 3) return std::nullopt;
  Vec3 p{};
  for (int a = 0; a < 3; ++a) {
    bool ok = false;
    p[a] = parts[a].toDouble(&ok);
    if (!ok || !std::isfinite(p[a])) return std::nullopt;
  }
  return p;
}

// One decimal in mm: finer than the sub-millimetre voxel spacing matters for a seed.
QString PathPane::formatPoint(const std::optional<Vec3>& p) {
  if (!p) return {};
  return QString("%1, %2, %3")
      .arg((*p)[0], 0, 'f', 1)
      .arg((*p)[1], 0, 'f', 1)
      .arg((*p)[2], 0, 'f', 1);
}

void PathPane::syncOptions() {
  path::CenterlineOptions& o = s_.options();
  o.method = path::parseCenterlineMethod(method_->currentData().toString().toStdString());
  o.thinning.variant = path::parseThinningVariant(variant_->currentData().toString().toStdString());
  o.pruneEnabled = prune_->isChecked();
  o.prune.factor = pruneFactor_->value();
  o.prune.minLengthMm = pruneMin_->value();
  o.stepMm = step_->value();
  o.preparation.fillCavities = fillCavities_->isChecked();
  o.preparation.closeHandlesMm = closeMm_->value();
  // The variant and the pruning only apply to the thinning method; the distance method ignores
  // them.
  const bool thinning = o.method == path::CenterlineMethod::Thinning;
  variant_->setEnabled(thinning);
  prune_->setEnabled(thinning);
  pruneFactor_->setEnabled(thinning && o.pruneEnabled);
  pruneMin_->setEnabled(thinning && o.pruneEnabled);
}

void PathPane::refreshInputs() {
  lastError_.clear();  // the inputs changed: the last error may no longer apply
  const ItemId current = s_.maskItem();
  // Rebuilt from scratch because items come and go with undo and redo; the current choice is
  // selected again by id (index -1 when it has gone).
  mask_->clear();
  for (const auto& c : s_.maskChoices())
    mask_->addItem(c.labelMap ? c.name : tr("%1 (uint8 volume)").arg(c.name),
                   QVariant::fromValue<qulonglong>(c.id));
  const int index = mask_->findData(QVariant::fromValue<qulonglong>(current));
  mask_->setCurrentIndex(index);
  mask_->setEnabled(mask_->count() > 0);
  refreshLabels();
  showVolumes();  // the items may have come or gone (undo, redo)
  // A field being typed into is not overwritten under the user's cursor.
  if (!start_->hasFocus()) start_->setText(formatPoint(s_.start()));
  if (!target_->hasFocus()) target_->setText(formatPoint(s_.target()));
  if (s_.start() != shownStart_ || s_.target() != shownTarget_) {  // the spheres moved
    view3d_->setScene(s_.result(), s_.showSkeleton(), s_.showPath(), s_.start(), s_.target());
    shownStart_ = s_.start();
    shownTarget_ = s_.target();
  }
  updateStatus();
}

void PathPane::refreshLabels() {
  fillLabelCombo(label_, s_.study(), s_.maskItem(), s_.maskLabel());
}

void PathPane::showVolumes() {
  // The numbers the study's items hold (LumenItem, SurfaceItem), so the overview and the export,
  // which read the same items, show the same values; "-" once an undo took the items away.
  const PublishedCenterline pub = s_.published();
  const auto lumen = s_.study().itemAs<LumenItem>(pub.lumen);
  const auto mesh = s_.study().itemAs<SurfaceItem>(pub.surface);
  const QString what =
      lumen && lumen->parameters().fillCavities ? tr("lumen (cavities filled)") : tr("lumen");
  lumenVolume_->setText(lumen ? tr("%1 %2 ml").arg(what).arg(lumen->volumeMl(), 0, 'f', 1)
                              : QStringLiteral("-"));
  meshVolume_->setText(mesh ? tr("mesh encloses %1 ml").arg(mesh->enclosedVolumeMl(), 0, 'f', 1)
                            : QStringLiteral("-"));
}

void PathPane::showResult() {
  // The last result, if any; shared with the presenter and immutable, so it can be held across
  // events (shown_, the 3D scene) without copying.
  const auto& r = s_.result();
  const bool thinning = r && r->result.method == path::CenterlineMethod::Thinning;
  savePath_->setEnabled(r != nullptr);
  saveSkeleton_->setEnabled(thinning);
  showSkeleton_->setEnabled(thinning);  // the distance method builds no skeleton
  if (!r) {
    for (QLabel* l : {length_, points_, skeletonVoxels_, endPoints_, junctions_, seconds_})
      l->setText("-");
    seconds_->setToolTip({});
  } else {
    const auto& c = r->result;
    length_->setText(tr("%1 mm").arg(c.path.lengthMm, 0, 'f', 1));
    points_->setText(QString::number(c.path.pointsMm.size()));
    skeletonVoxels_->setText(thinning ? tr("%1 voxels").arg(c.skeleton.voxelCount()) : "-");
    endPoints_->setText(thinning ? QString::number(c.skeleton.endPointCount()) : "-");
    junctions_->setText(thinning ? QString::number(c.skeleton.junctionCount()) : "-");
    seconds_->setText(tr("%1 s").arg(r->totalSeconds, 0, 'f', 2));
    QStringList stages;
    // Per-stage timings in the tooltip, in the pipeline's order; the label shows only the total.
    for (const auto& [stage, s] : c.seconds)
      stages << QString("%1: %2 s").arg(QString::fromStdString(stage)).arg(s, 0, 'f', 3);
    seconds_->setToolTip(stages.join('\n'));
  }
  showVolumes();
  view3d_->setScene(r, s_.showSkeleton(), s_.showPath(), s_.start(), s_.target());
  shownStart_ = s_.start();
  shownTarget_ = s_.target();
  updateStatus();
}

void PathPane::updateStatus() {
  QString text;
  QString color;
  // The status line shows one message, by priority: a running job, the last error, then what is
  // missing before a computation can start, then the last result.
  compute_->setEnabled(!s_.isComputing());
  if (s_.isComputing()) {
    text = tr("Computing the centerline (progress and Cancel in the status bar)...");
  } else if (!lastError_.isEmpty()) {
    text = lastError_;
    color = "#d04040";
  } else if (mask_->count() == 0) {
    text = tr("No mask yet: segment the organ (Segmentation pane) or load a label map.");
  } else if (!s_.start() || !s_.target()) {
    text =
        tr("Move the crosshair into the object and press \"Set start here\" and \"Set target "
           "here\" (or take the seeds), then Compute.");
  } else if (const auto& r = s_.result()) {
    text = tr("Centerline through %1: %2 mm, %3 points (%4).")
               .arg(r->maskName)
               .arg(r->result.path.lengthMm, 0, 'f', 1)
               .arg(r->result.path.pointsMm.size())
               .arg(QString::fromLatin1(path::centerlineMethodName(r->result.method)));
  } else {
    text =
        tr("Ready: Compute finds the centerline from S to T. The 3D view then shows the lumen's "
           "surface, the skeleton and the path.");
  }
  status_->setText(text);
  status_->setStyleSheet(color.isEmpty() ? QString() : QString("color: %1").arg(color));
}

void PathPane::showError(const QString& message) {
  lastError_ = message;
  updateStatus();
  // Not modal for the event loop (open(), not exec()): the job's callbacks carry on.
  // Only one error box at a time: a later error replaces the earlier one instead of stacking boxes.
  if (errorBox_) errorBox_->deleteLater();
  errorBox_ =
      new QMessageBox(QMessageBox::Warning, tr("Centerline"), message, QMessageBox::Ok, this);
  errorBox_->setObjectName("PathErrorBox");
  errorBox_->setAttribute(Qt::WA_DeleteOnClose);
  // The box deletes itself when closed (WA_DeleteOnClose); forget the pointer then, unless a newer
  // box has already replaced it.
  connect(errorBox_, &QObject::destroyed, this, [this](QObject* o) {
    if (o == errorBox_) errorBox_ = nullptr;
  });
  errorBox_->open();
}

void PathPane::savePath() {
  if (!s_.result()) return;
  const QString file =
      QFileDialog::getSaveFileName(this, tr("Save path"), "path.json", tr("Path JSON (*.json)"));
  if (file.isEmpty()) return;
  // Refuses (after asking) to overwrite a file the open study was loaded from or will save to.
  if (!confirmOutputsAgainstStudy(this, s_.study(), {file.toStdString()}, tr("Save path"))) return;
  try {
    s_.savePath(file.toStdString());
  } catch (const std::exception& e) {
    showError(QString::fromUtf8(e.what()));
  }
}

void PathPane::saveSkeleton() {
  if (!s_.result()) return;
  const QString file = QFileDialog::getSaveFileName(
      this, tr("Save skeleton"), "skeleton.nrrd",
      tr("NRRD (*.nrrd *.nhdr);;NIfTI (*.nii.gz *.nii);;MetaImage (*.mha);;VTK image (*.vti)"));
  if (file.isEmpty()) return;
  // A skeleton can be written as several files (a detached header and its data file), so all of
  // them are checked.
  if (!confirmOutputsAgainstStudy(this, s_.study(), s_.skeletonOutputFiles(file.toStdString()),
                                  tr("Save skeleton")))
    return;
  try {
    s_.saveSkeleton(file.toStdString());
  } catch (const std::exception& e) {
    showError(QString::fromUtf8(e.what()));
  }
}

}  // namespace viren
