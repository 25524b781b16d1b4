#include "InputDialog.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFile>
#include <QFileDialog>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QInputDialog>
#include <QLabel>
#include <QListWidget>
#include <QMessageBox>
#include <QPainter>
#include <QPushButton>
#include <QScrollArea>
#include <QTabWidget>
#include <QTableWidget>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <exception>

#include "InputKeysUi.h"
#include "InputService.h"
#include "viren/core/AtomicFile.h"
#include "viren/core/NavigationPosition.h"
#include "viren/input/Devices.h"
#include "viren/ui/KeyBindings.h"

namespace viren {

namespace {

constexpr double kRadToDeg = 57.29577951308232;

const char* const kMotionTitles[] = {"None",           "Right (mm/s)",   "Up (mm/s)",
                                     "Forward (mm/s)", "Yaw left (°/s)", "Pitch up (°/s)",
                                     "Roll (°/s)"};

QDoubleSpinBox* spin(QWidget* parent, const QString& name, double lo, double hi, double step,
                     int decimals, const QString& suffix = {}) {
  auto* s = new QDoubleSpinBox(parent);
  s->setObjectName(name);
  s->setRange(lo, hi);
  s->setSingleStep(step);
  s->setDecimals(decimals);
  s->setSuffix(suffix);
  return s;
}

QString axisName(int i) { return QString::fromLatin1(input::deviceAxisNames()[size_t(i)]); }

}  // namespace

AxisBar::AxisBar(QWidget* parent) : QWidget(parent) {
  setMinimumSize(120, 16);
  setProperty("value", 0.0);
}

void AxisBar::setValue(double v, const QString& text) {
  v = std::clamp(v, -1.0, 1.0);
  setProperty("value", v);
  if (v == value_ && text == text_) return;
  value_ = v;
  text_ = text;
  update();
}

void AxisBar::paintEvent(QPaintEvent*) {
  QPainter p(this);
  const QRect r = rect().adjusted(0, 0, -1, -1);
  p.fillRect(r, palette().base());
  p.setPen(palette().mid().color());
  p.drawRect(r);
  const int c = r.center().x();
  const int w = static_cast<int>(std::lround(value_ * (r.width() / 2.0)));
  const QRect bar = w >= 0 ? QRect(c, r.top() + 2, w, r.height() - 3)
                           : QRect(c + w, r.top() + 2, -w, r.height() - 3);
  p.fillRect(bar, palette().highlight());
  p.drawLine(c, r.top(), c, r.bottom());
  p.setPen(palette().text().color());
  p.drawText(r.adjusted(4, 0, -4, 0), Qt::AlignVCenter | Qt::AlignRight, text_);
}

InputDialog::InputDialog(InputService& service, KeyBindings* bindings, QWidget* parent)
    : QDialog(parent), service_(service), bindings_(bindings) {
  setObjectName("InputDialog");
  setWindowTitle(tr("Input Settings"));
  original_ = service_.profile();
  profile_ = original_;
  if (bindings_) originalKeys_ = currentBindings(*bindings_);

  auto* layout = new QVBoxLayout(this);
  tabs_ = new QTabWidget(this);
  tabs_->setObjectName("InputTabs");
  tabs_->addTab(makeDevicesPage(), tr("Devices"));
  tabs_->addTab(makeAxesPage(), tr("Axes"));
  tabs_->addTab(makeButtonsPage(), tr("Buttons"));
  keys_ = new InputKeysPage(bindings_, this);
  tabs_->addTab(keys_, tr("Keys"));
  tabs_->addTab(makeProfilesPage(), tr("Profiles"));
  layout->addWidget(tabs_, 1);
  blocked_ = new QLabel(this);
  blocked_->setObjectName("InputApplyBlocked");
  blocked_->setStyleSheet("color: #c00000;");
  blocked_->setWordWrap(true);
  blocked_->hide();
  layout->addWidget(blocked_);
  box_ = new QDialogButtonBox(
      QDialogButtonBox::Ok | QDialogButtonBox::Apply | QDialogButtonBox::Cancel, this);
  layout->addWidget(box_);
  connect(box_, &QDialogButtonBox::accepted, this, &InputDialog::accept);
  connect(box_, &QDialogButtonBox::rejected, this, &InputDialog::reject);
  connect(box_->button(QDialogButtonBox::Apply), &QPushButton::clicked, this, &InputDialog::apply);
  connect(keys_, &InputKeysPage::edited, this, &InputDialog::keysEdited);

  connect(&service_, &InputService::axesChanged, this, &InputDialog::showAxes);
  connect(&service_, &InputService::devicesChanged, this, [this] {
    refreshDevices();
    rebuildButtons();
  });
  connect(&service_, &InputService::savedProfilesChanged, this, &InputDialog::refreshSaved);
  showProfile();
  refreshDevices();
  refreshSaved();
  keysEdited();
  showAxes(service_.lastState(), service_.lastAxes());
  resize(900, 600);  // fits 1366 x 768 with the window's decorations
}

QWidget* InputDialog::makeDevicesPage() {
  auto* page = new QWidget(this);
  auto* layout = new QVBoxLayout(page);
  backend_ = new QLabel(page);
  backend_->setObjectName("InputBackend");
  backend_->setWordWrap(true);
  layout->addWidget(backend_);
  devices_ = new QTableWidget(0, 5, page);
  devices_->setObjectName("InputDeviceTable");
  devices_->setHorizontalHeaderLabels(
      {tr("Device"), tr("VID:PID"), tr("Format"), tr("Buttons"), tr("Status")});
  devices_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  devices_->horizontalHeader()->setStretchLastSection(true);
  devices_->verticalHeader()->hide();
  devices_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  devices_->setMaximumHeight(130);
  layout->addWidget(devices_);

  auto* live =
      new QGroupBox(tr("The active device's axes (raw, and processed by the profile)"), page);
  auto* grid = new QGridLayout(live);
  grid->addWidget(new QLabel(tr("Axis"), live), 0, 0);
  grid->addWidget(new QLabel(tr("Raw (of the full scale)"), live), 0, 1);
  grid->addWidget(new QLabel(tr("Processed"), live), 0, 2);
  for (int i = 0; i < 6; ++i) {
    grid->addWidget(new QLabel(axisName(i), live), i + 1, 0);
    rawBars_[size_t(i)] = new AxisBar(live);
    rawBars_[size_t(i)]->setObjectName("InputRawBar_" + axisName(i));
    processedBars_[size_t(i)] = new AxisBar(live);
    processedBars_[size_t(i)]->setObjectName("InputAxisBar_" + axisName(i));
    grid->addWidget(rawBars_[size_t(i)], i + 1, 1);
    grid->addWidget(processedBars_[size_t(i)], i + 1, 2);
  }
  held_ = new QLabel(live);
  held_->setObjectName("InputButtonsHeld");
  grid->addWidget(held_, 7, 0, 1, 3);
  motion_ = new QLabel(live);
  motion_->setObjectName("InputMotion");
  grid->addWidget(motion_, 8, 0, 1, 3);
  layout->addWidget(live);
  layout->addStretch(1);
  return page;
}

QWidget* InputDialog::makeAxesPage() {
  auto* page = new QWidget(this);
  auto* layout = new QVBoxLayout(page);
  auto* grid = new QGridLayout;
  const QStringList heads = {tr("Device axis"), tr("Camera motion"), tr("Dead zone"),
                             tr("Sensitivity"), tr("Curve"),         tr("Invert")};
  for (int c = 0; c < heads.size(); ++c) grid->addWidget(new QLabel(heads[c], page), 0, c);
  for (int i = 0; i < 6; ++i) {
    const size_t k = size_t(i);
    const QString a = axisName(i);
    grid->addWidget(new QLabel(a, page), i + 1, 0);
    motionCombos_[k] = new QComboBox(page);
    motionCombos_[k]->setObjectName("InputMotion_" + a);
    for (int m = -1; m < 6; ++m) motionCombos_[k]->addItem(tr(kMotionTitles[m + 1]), m);
    deadZones_[k] = spin(page, "InputDeadZone_" + a, 0, 0.9, 0.01, 3);
    deadZones_[k]->setToolTip(tr("Deflections below this fraction of the full scale give 0"));
    sensitivities_[k] = spin(page, "InputSensitivity_" + a, 0, 10, 0.1, 3);
    curves_[k] = spin(page, "InputCurve_" + a, 1, 4, 0.1, 3);
    curves_[k]->setToolTip(tr("Response exponent: 1 linear, 2 quadratic, 3 cubic"));
    inverts_[k] = new QCheckBox(page);
    inverts_[k]->setObjectName("InputInvert_" + a);
    grid->addWidget(motionCombos_[k], i + 1, 1);
    grid->addWidget(deadZones_[k], i + 1, 2);
    grid->addWidget(sensitivities_[k], i + 1, 3);
    grid->addWidget(curves_[k], i + 1, 4);
    grid->addWidget(inverts_[k], i + 1, 5);
    connect(motionCombos_[k], qOverload<int>(&QComboBox::currentIndexChanged), this,
            &InputDialog::axesEdited);
    for (QDoubleSpinBox* s : {deadZones_[k], sensitivities_[k], curves_[k]})
      connect(s, qOverload<double>(&QDoubleSpinBox::valueChanged), this, &InputDialog::axesEdited);
    connect(inverts_[k], &QCheckBox::toggled, this, &InputDialog::axesEdited);
  }
  layout->addLayout(grid);
  auto* form = new QFormLayout;
  fullScale_ = spin(page, "InputFullScale", 1, 32767, 10, 1);
  fullScale_->setToolTip(tr("The raw value of a full deflection"));
  maxSpeed_ = spin(page, "InputMaxSpeed", 0.01, 200, 1, 2, tr(" mm/s"));
  maxTurn_ = spin(page, "InputMaxTurn", 0.1, 360, 5, 1, tr(" °/s"));
  dominant_ = new QCheckBox(tr("Only the axis deflected most moves the camera"), page);
  dominant_->setObjectName("InputDominantAxis");
  form->addRow(tr("Full scale:"), fullScale_);
  form->addRow(tr("Top speed (full deflection):"), maxSpeed_);
  form->addRow(tr("Top turn rate:"), maxTurn_);
  form->addRow(tr("Dominant axis:"), dominant_);
  for (QDoubleSpinBox* s : {fullScale_, maxSpeed_, maxTurn_})
    connect(s, qOverload<double>(&QDoubleSpinBox::valueChanged), this, &InputDialog::axesEdited);
  connect(dominant_, &QCheckBox::toggled, this, &InputDialog::axesEdited);
  layout->addLayout(form);
  auto* note = new QLabel(tr("Changes drive the camera at once; Cancel brings the previous "
                             "settings back."),
                          page);
  note->setWordWrap(true);
  layout->addWidget(note);
  layout->addStretch(1);
  return page;
}

QWidget* InputDialog::makeButtonsPage() {
  auto* page = new QWidget(this);
  auto* layout = new QVBoxLayout(page);
  buttonsNote_ = new QLabel(page);
  buttonsNote_->setObjectName("InputButtonsNote");
  buttonsNote_->setWordWrap(true);
  layout->addWidget(buttonsNote_);
  auto* scroll = new QScrollArea(page);
  scroll->setWidgetResizable(true);
  buttonsHost_ = new QWidget(scroll);
  buttonsGrid_ = new QGridLayout(buttonsHost_);
  scroll->setWidget(buttonsHost_);
  layout->addWidget(scroll, 1);
  return page;
}

QWidget* InputDialog::makeProfilesPage() {
  auto* page = new QWidget(this);
  auto* layout = new QHBoxLayout(page);
  auto* left = new QVBoxLayout;
  profileName_ = new QLabel(page);
  profileName_->setObjectName("InputProfileName");
  left->addWidget(profileName_);
  left->addWidget(new QLabel(tr("Saved profiles:"), page));
  saved_ = new QListWidget(page);
  saved_->setObjectName("InputProfileList");
  left->addWidget(saved_, 1);
  layout->addLayout(left, 1);
  auto* buttons = new QVBoxLayout;
  auto add = [&](const QString& text, const char* name, const QString& tip) {
    auto* b = new QPushButton(text, page);
    b->setObjectName(name);
    b->setToolTip(tip);
    buttons->addWidget(b);
    return b;
  };
  QPushButton* load = add(tr("Load"), "InputProfileLoad", tr("Edit the selected saved profile"));
  QPushButton* save =
      add(tr("Save as..."), "InputProfileSave", tr("Keep the settings shown under a name"));
  QPushButton* remove = add(tr("Delete"), "InputProfileDelete", tr("Forget the selected profile"));
  QPushButton* exp = add(tr("Export..."), "InputProfileExport", tr("Write the settings as JSON"));
  QPushButton* imp = add(tr("Import..."), "InputProfileImport", tr("Read settings from JSON"));
  QPushButton* reset =
      add(tr("Reset to defaults"), "InputProfileReset", tr("The default axes, buttons and keys"));
  buttons->addStretch(1);
  layout->addLayout(buttons);
  auto loadSelected = [this] {
    if (!saved_->currentItem()) return;
    if (auto p = service_.savedProfile(saved_->currentItem()->text())) loadProfile(*p);
  };
  connect(load, &QPushButton::clicked, this, loadSelected);
  connect(saved_, &QListWidget::itemDoubleClicked, this, loadSelected);
  connect(save, &QPushButton::clicked, this, &InputDialog::saveAs);
  connect(remove, &QPushButton::clicked, this, [this] {
    if (saved_->currentItem()) service_.deleteSavedProfile(saved_->currentItem()->text());
  });
  connect(exp, &QPushButton::clicked, this, [this] {
    const QString path = QFileDialog::getSaveFileName(
        this, tr("Export input profile"), QString::fromStdString(profile_.name) + ".input.json",
        tr("Input profiles (*.json)"));
    if (!path.isEmpty()) exportProfile(path);
  });
  connect(imp, &QPushButton::clicked, this, [this] {
    const QString path = QFileDialog::getOpenFileName(this, tr("Import input profile"), {},
                                                      tr("Input profiles (*.json)"));
    if (!path.isEmpty()) importProfile(path);
  });
  connect(reset, &QPushButton::clicked, this, &InputDialog::resetToDefaults);
  return page;
}

void InputDialog::refreshDevices() {
  if (!service_.devices()) {
    backend_->setText(service_.backendError());
  } else {
    backend_->setText(tr("Devices through %1; plugged in or out, they are found within a "
                         "second.")
                          .arg(service_.backendName()));
  }
  const auto list = service_.deviceList();
  devices_->setRowCount(static_cast<int>(list.size()));
  for (int r = 0; r < static_cast<int>(list.size()); ++r) {
    const input::DeviceStatus& d = list[size_t(r)];
    const QString status = d.open ? tr("open") : QString::fromStdString(d.whyNot);
    const QStringList cells = {
        QString::fromStdString(d.known.name),
        QString::fromStdString(input::vidPidText(d.info.vendor, d.info.product)),
        QString::fromStdString(input::formatName(d.known.format)), QString::number(d.known.buttons),
        status};
    for (int c = 0; c < cells.size(); ++c) {
      auto* item = new QTableWidgetItem(cells[c]);
      item->setToolTip(c == 4 ? status : QString::fromStdString(d.info.path));
      devices_->setItem(r, c, item);
    }
  }
  if (list.empty()) {
    devices_->setRowCount(1);
    auto* none = new QTableWidgetItem(tr("No 6-DOF device attached"));
    devices_->setItem(0, 0, none);
    for (int c = 1; c < 5; ++c) devices_->setItem(0, c, new QTableWidgetItem);
  }
}

void InputDialog::showAxes(const input::DeviceState& raw, const input::ProcessedAxes& processed) {
  const double scale = std::max(1.0, profile_.fullScale);
  for (int i = 0; i < 6; ++i) {
    const int v = i < 3 ? raw.translation[size_t(i)] : raw.rotation[size_t(i - 3)];
    rawBars_[size_t(i)]->setValue(v / scale, QString::number(v));
    const double p = processed.value[size_t(i)];
    processedBars_[size_t(i)]->setValue(p, QString::number(p, 'f', 2));
  }
  const std::vector<int> pressed = input::pressedButtons(raw);
  QStringList names;
  for (int b : pressed) names << QString::number(b);
  held_->setText(service_.deviceActive()
                     ? tr("Buttons held: %1").arg(names.isEmpty() ? tr("none") : names.join(", "))
                     : tr("No device drives the navigation."));
  const NavigationMotion& m = processed.motion;
  motion_->setText(tr("Motion: right %1, up %2, forward %3 mm/s; yaw %4, pitch %5, roll %6 °/s")
                       .arg(m.translationMmPerS[0], 0, 'f', 1)
                       .arg(m.translationMmPerS[1], 0, 'f', 1)
                       .arg(m.translationMmPerS[2], 0, 'f', 1)
                       .arg(m.rotationRadPerS[0] * kRadToDeg, 0, 'f', 1)
                       .arg(m.rotationRadPerS[1] * kRadToDeg, 0, 'f', 1)
                       .arg(m.rotationRadPerS[2] * kRadToDeg, 0, 'f', 1) +
                   navigationText());
}

QString InputDialog::navigationText() const {
  // The camera's owner says its mode (guided modes use the forward motion along the path and
  // the turns; manual all six).
  const std::string& mode = service_.navigation().modeName();
  return mode.empty() ? QString() : tr("\nNavigation: %1").arg(QString::fromStdString(mode));
}

void InputDialog::showProfile() {
  updating_ = true;
  for (size_t k = 0; k < 6; ++k) {
    const input::AxisSettings& a = profile_.axes[k];
    motionCombos_[k]->setCurrentIndex(motionCombos_[k]->findData(static_cast<int>(a.motion)));
    deadZones_[k]->setValue(a.deadZone);
    sensitivities_[k]->setValue(a.sensitivity);
    curves_[k]->setValue(a.curve);
    inverts_[k]->setChecked(a.invert);
  }
  fullScale_->setValue(profile_.fullScale);
  maxSpeed_->setValue(profile_.maxSpeedMmPerS);
  maxTurn_->setValue(profile_.maxTurnDegPerS);
  dominant_->setChecked(profile_.dominantAxis);
  profileName_->setText(tr("Profile: %1").arg(QString::fromStdString(profile_.name)));
  updating_ = false;
  rebuildButtons();
}

void InputDialog::rebuildButtons() {
  // The active (or first attached) device's buttons; without one the two every device has.
  int count = 2;
  QString device;
  const auto list = service_.deviceList();
  for (const auto& d : list)
    if (d.open || device.isEmpty()) {
      count = std::max(1, d.known.buttons);
      device = QString::fromStdString(d.known.name);
      if (d.open) break;
    }
  for (const auto& [button, action] : profile_.buttons) count = std::max(count, button + 1);
  buttonsNote_->setText(device.isEmpty()
                            ? tr("No device attached: the buttons every device has (and those "
                                 "the profile maps).")
                            : tr("The buttons of the %1 (counted from 0).").arg(device));
  while (QLayoutItem* item = buttonsGrid_->takeAt(0)) {
    delete item->widget();
    delete item;
  }
  for (int b = 0; b < count; ++b) {
    buttonsGrid_->addWidget(new QLabel(tr("Button %1").arg(b), buttonsHost_), b, 0);
    auto* combo = new QComboBox(buttonsHost_);
    combo->setObjectName(QString("InputButton_%1").arg(b));
    combo->addItem(tr("None"), QString("none"));
    for (NavigationAction a : navigationActions())
      combo->addItem(QString::fromStdString(navigationActionTitle(a)),
                     QString::fromStdString(navigationActionName(a)));
    auto it = profile_.buttons.find(b);
    const NavigationAction a = it == profile_.buttons.end() ? NavigationAction::None : it->second;
    combo->setCurrentIndex(combo->findData(QString::fromStdString(navigationActionName(a))));
    connect(combo, qOverload<int>(&QComboBox::currentIndexChanged), this, [this, combo, b] {
      const auto a = navigationActionFromName(combo->currentData().toString().toStdString());
      if (!a || *a == NavigationAction::None)
        profile_.buttons.erase(b);
      else
        profile_.buttons[b] = *a;
      liveApply();
    });
    buttonsGrid_->addWidget(combo, b, 1);
  }
  buttonsGrid_->setRowStretch(count, 1);
  buttonsGrid_->setColumnStretch(1, 1);
}

void InputDialog::axesEdited() {
  if (updating_) return;
  for (size_t k = 0; k < 6; ++k) {
    input::AxisSettings& a = profile_.axes[k];
    a.motion = static_cast<input::MotionAxis>(motionCombos_[k]->currentData().toInt());
    a.deadZone = deadZones_[k]->value();
    a.sensitivity = sensitivities_[k]->value();
    a.curve = curves_[k]->value();
    a.invert = inverts_[k]->isChecked();
  }
  profile_.fullScale = fullScale_->value();
  profile_.maxSpeedMmPerS = maxSpeed_->value();
  profile_.maxTurnDegPerS = maxTurn_->value();
  profile_.dominantAxis = dominant_->isChecked();
  liveApply();
}

void InputDialog::liveApply() {
  // The axes and buttons at once; the keys stay as they are until OK / Apply.
  input::InputProfile p = profile_;
  p.keys = service_.profile().keys;
  service_.setProfile(p);
}

input::InputProfile InputDialog::editedProfile() const {
  input::InputProfile p = profile_;
  if (bindings_) p.keys = profileKeysOf(*bindings_, keys_->bindings(), profile_.keys);
  return p;
}

void InputDialog::loadProfile(const input::InputProfile& p) {
  profile_ = p;
  showProfile();
  if (bindings_) keys_->setBindings(bindingsOfProfile(*bindings_, p));
  liveApply();
}

void InputDialog::resetToDefaults() { loadProfile(input::defaultProfile()); }

void InputDialog::keysEdited() {
  const bool conflicts = !keys_->conflicts().empty();
  blocked_->setVisible(conflicts);
  blocked_->setText(conflicts ? tr("OK and Apply wait until no two commands share a key: %1")
                                    .arg(keys_->conflictText().replace('\n', ' '))
                              : QString());
  box_->button(QDialogButtonBox::Ok)->setEnabled(!conflicts);
  box_->button(QDialogButtonBox::Apply)->setEnabled(!conflicts);
}

bool InputDialog::apply() {
  if (!keys_->conflicts().empty()) {
    keysEdited();
    tabs_->setCurrentWidget(keys_);
    return false;
  }
  service_.setProfile(editedProfile());
  if (bindings_)
    for (const auto& [id, k] : keys_->bindings()) bindings_->setKeys(id, k);
  original_ = service_.profile();
  profile_ = original_;
  if (bindings_) originalKeys_ = currentBindings(*bindings_);
  return true;
}

void InputDialog::accept() {
  if (apply()) QDialog::accept();
}

void InputDialog::reject() {
  service_.setProfile(original_);
  if (bindings_)
    for (const auto& [id, k] : originalKeys_) bindings_->setKeys(id, k);
  QDialog::reject();
}

void InputDialog::refreshSaved() {
  const QString current = saved_->currentItem() ? saved_->currentItem()->text() : QString();
  saved_->clear();
  for (const QString& name : service_.savedProfileNames()) {
    saved_->addItem(name);
    if (name == current) saved_->setCurrentRow(saved_->count() - 1);
  }
}

void InputDialog::saveAs() {
  bool ok = false;
  const QString name =
      QInputDialog::getText(this, tr("Save input profile"), tr("Name:"), QLineEdit::Normal,
                            QString::fromStdString(profile_.name), &ok)
          .trimmed();
  if (!ok) return;
  if (name.isEmpty() || name.contains('/') || name.contains('\\')) {
    message(tr("Save input profile"),
            tr("A profile's name is not empty and has no / or \\ in it."));
    return;
  }
  profile_.name = name.toStdString();
  service_.saveProfile(name, editedProfile());
  profileName_->setText(tr("Profile: %1").arg(name));
}

bool InputDialog::exportProfile(const QString& path) {
  try {
    writeFileAtomically(path.toStdString(), input::profileToJson(editedProfile()));
    return true;
  } catch (const std::exception& e) {
    message(
        tr("Export input profile"),
        tr("The profile could not be written to %1:\n%2").arg(path, QString::fromUtf8(e.what())));
    return false;
  }
}

bool InputDialog::importProfile(const QString& path) {
  QFile f(path);
  constexpr qint64 kMaxBytes = 1 << 20;  // a profile is a few kB
  QString problem;
  input::InputProfile p;
  if (!f.open(QIODevice::ReadOnly)) {
    problem = f.errorString();
  } else if (f.size() > kMaxBytes) {
    problem = tr("the file is %1 bytes, more than an input profile can be").arg(f.size());
  } else {
    try {
      p = input::profileFromJson(f.readAll().toStdString());
    } catch (const std::exception& e) {
      problem = QString::fromUtf8(e.what());
    }
  }
  if (!problem.isEmpty()) {
    message(tr("Import input profile"),
            tr("%1 is not an input profile that can be used: %2").arg(path, problem));
    return false;
  }
  loadProfile(p);
  return true;
}

void InputDialog::message(const QString& title, const QString& text) {
  QMessageBox::warning(this, title, text);
}

}  // namespace viren
