#include "InputService.h"

#include <QSettings>
#include <algorithm>
#include <exception>

#include "viren/core/NavigationPosition.h"

namespace viren {

namespace {

constexpr const char* kProfileKey = "input/profile";
constexpr const char* kSavedGroup = "input/profiles";

}  // namespace

InputService::InputService(NavigationPosition& navigation,
                           std::unique_ptr<input::HidBackend> backend,
                           std::chrono::milliseconds scanPeriod, QObject* parent)
    : QObject(parent), navigation_(navigation) {
  try {
    if (!backend) backend = input::makeDefaultBackend();
    manager_ = std::make_unique<input::DeviceManager>(std::move(backend), scanPeriod);
    manager_->start();
  } catch (const std::exception& e) {
    manager_.reset();
    backendError_ = tr("No 6-DOF device support: %1").arg(QString::fromUtf8(e.what()));
    // Said once the Ui part listens (it connects right after construction).
    QTimer::singleShot(0, this, [this] { emit statusMessage(backendError_); });
  }
  timer_.setTimerType(Qt::PreciseTimer);
  timer_.setInterval(kIdleIntervalMs);
  connect(&timer_, &QTimer::timeout, this, &InputService::onTimer);
  // The window that owns the navigation may go before the plugin does: nothing is driven then.
  connect(&navigation, &QObject::destroyed, this, [this] {
    navigationGone_ = true;
    timer_.stop();
  });
  if (manager_) {
    clock_.start();
    axesClock_.start();
    timer_.start();
  }
}

InputService::~InputService() {
  timer_.stop();
  if (manager_) manager_->stop();
}

QString InputService::backendName() const {
  return manager_ ? QString::fromStdString(manager_->backend().name()) : QString();
}

std::vector<input::DeviceStatus> InputService::deviceList() const {
  return manager_ ? manager_->devices() : std::vector<input::DeviceStatus>{};
}

void InputService::onTimer() {
  // The seconds since the previous tick on this clock, whatever the rendering does; a stall
  // (a modal dialog, a debugger) moves the camera at most half a second's worth.
  // Nanoseconds: a late timer fires twice within a millisecond, and whole milliseconds would
  // make an 8 ms tick's seconds 12 % wrong either way.
  const qint64 now = clock_.nsecsElapsed();
  const double seconds = std::min(0.5, static_cast<double>(now - lastTickNs_) * 1e-9);
  lastTickNs_ = now;
  tick(seconds);
}

void InputService::takeEvents() {
  if (!manager_) return;
  const auto events = manager_->takeEvents();
  for (const auto& e : events) emit statusMessage(QString::fromStdString(e.message));
  if (!events.empty()) emit devicesChanged();
}

void InputService::stopDevice() {
  // The device's buttons count as released and nothing moves the camera any more: without a
  // motion request the camera's owner stops.
  driver_.reset();
  activePath_.reset();
  lastState_ = {};
  lastAxes_ = {};
  timer_.setInterval(kIdleIntervalMs);
  emit axesChanged(lastState_, lastAxes_);
}

void InputService::tick(double seconds) {
  takeEvents();
  if (!manager_ || navigationGone_ || seconds <= 0) return;
  const auto snapshot = manager_->takeActive();
  if (!snapshot) {
    if (activePath_) stopDevice();
    return;
  }
  if (!activePath_ || *activePath_ != snapshot->device.info.path) {
    driver_.reset();
    activePath_ = snapshot->device.info.path;
    timer_.setInterval(kDriveIntervalMs);
    // The idle poll's interval is no time the device was driving.
    seconds = std::min(seconds, kDriveIntervalMs * 1e-3);
  }
  const input::DriveStep step =
      driver_.step(snapshot->state, profile_, seconds, snapshot->pressedSinceTaken);
  const bool changed = !(snapshot->state == lastState_) || step.axes.value != lastAxes_.value;
  lastState_ = snapshot->state;
  lastAxes_ = step.axes;
  if (step.axes.moving()) {
    navigation_.requestMotion(step.motion);
    ++motions_;
  }
  for (NavigationAction a : step.actions) navigation_.requestAction(a);
  axesPending_ = axesPending_ || changed;
  if (axesPending_ && axesClock_.elapsed() >= kAxesIntervalMs) {
    axesPending_ = false;
    axesClock_.restart();
    emit axesChanged(lastState_, lastAxes_);
  }
}

void InputService::setUseSettings(bool use) {
  useSettings_ = use;
  input::InputProfile profile = input::defaultProfile();
  saved_.clear();
  if (use) {
    QSettings s;
    const QString text = s.value(kProfileKey).toString();
    if (!text.isEmpty()) {
      try {
        profile = input::profileFromJson(text.toStdString());
      } catch (const std::exception& e) {
        emit statusMessage(
            tr("The saved input profile could not be read (%1); the default is used.")
                .arg(QString::fromUtf8(e.what())));
      }
    }
    s.beginGroup(kSavedGroup);
    for (const QString& name : s.childKeys()) {
      try {
        saved_[name] = input::profileFromJson(s.value(name).toString().toStdString());
      } catch (const std::exception& e) {
        emit statusMessage(tr("The saved input profile \"%1\" could not be read: %2")
                               .arg(name, QString::fromUtf8(e.what())));
      }
    }
    s.endGroup();
  }
  emit savedProfilesChanged();
  if (profile != profile_) {
    profile_ = profile;
    emit profileChanged();
  }
}

void InputService::writeProfile() {
  if (useSettings_)
    QSettings().setValue(kProfileKey, QString::fromStdString(input::profileToJson(profile_)));
}

void InputService::setProfile(const input::InputProfile& profile) {
  if (profile == profile_) return;
  profile_ = profile;
  writeProfile();
  emit profileChanged();
}

void InputService::setProfileKeys(const std::map<std::string, std::vector<std::string>>& keys) {
  if (keys == profile_.keys) return;
  input::InputProfile p = profile_;
  p.keys = keys;
  setProfile(p);
}

QStringList InputService::savedProfileNames() const {
  QStringList names;
  for (const auto& [name, p] : saved_) names << name;
  return names;
}

std::optional<input::InputProfile> InputService::savedProfile(const QString& name) const {
  const auto it = saved_.find(name);
  if (it == saved_.end()) return std::nullopt;
  return it->second;
}

void InputService::saveProfile(const QString& name, input::InputProfile profile) {
  profile.name = name.toStdString();
  saved_[name] = profile;
  if (useSettings_)
    QSettings().setValue(QString(kSavedGroup) + "/" + name,
                         QString::fromStdString(input::profileToJson(profile)));
  emit savedProfilesChanged();
}

void InputService::deleteSavedProfile(const QString& name) {
  if (!saved_.erase(name)) return;
  if (useSettings_) QSettings().remove(QString(kSavedGroup) + "/" + name);
  emit savedProfilesChanged();
}

}  // namespace viren
