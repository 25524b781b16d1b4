#pragma once
/// \file InputService.h
/// The workstation's side of the 6-DOF devices (issue 17), QtCore/QtGui only so that it is tested
/// without a display: a DeviceManager on the default backend (hidapi, or the replay that
/// VIREN_HID_REPLAY names), started at once; a fixed-rate drive (a precise 8 ms timer, 125 Hz,
/// the seconds measured on its own clock and clamped to 0.5 s) that turns the active device's
/// state into NavigationMotion through the current InputProfile and asks the camera's owner to
/// apply it (NavigationPosition::requestMotion), and each button pressed into its action
/// (requestAction), so the camera moves at the device's speed whatever the rendering's frame
/// rate; hot-plug events as status messages; the current profile and the saved ones, kept in
/// QSettings ("input/profile" and "input/profiles/<name>", JSON text) only when settings are
/// used. Key bindings are the Ui part's (InputUi.cpp): it applies the profile's "keys" to the
/// workstation's KeyBindings and sets them back here when they change.
///
/// Without a device the timer polls at 10 Hz for hot-plug events only.

#include <QElapsedTimer>
#include <QObject>
#include <QString>
#include <QStringList>
#include <QTimer>
#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "viren/input/DeviceManager.h"
#include "viren/input/Profile.h"

namespace viren {

class NavigationPosition;

class InputService : public QObject {
  Q_OBJECT
  Q_PROPERTY(QString backendName READ backendName)
  Q_PROPERTY(bool deviceActive READ deviceActive)
  Q_PROPERTY(qulonglong motions READ motionCount)
 public:
  static constexpr int kDriveIntervalMs = 8;   ///< 125 Hz while a device is open
  static constexpr int kIdleIntervalMs = 100;  ///< hot-plug polling without one
  static constexpr int kAxesIntervalMs = 33;   ///< axesChanged at most ~30 Hz

  /// `backend`: null for input::makeDefaultBackend() (an error there is backendError() and a
  /// status message, the service then has no devices). The devices are scanned every
  /// `scanPeriod`. Settings are not used until setUseSettings(true).
  explicit InputService(NavigationPosition& navigation,
                        std::unique_ptr<input::HidBackend> backend = nullptr,
                        std::chrono::milliseconds scanPeriod = std::chrono::milliseconds(500),
                        QObject* parent = nullptr);
  ~InputService() override;

  /// The backend's name ("hidapi (hidraw)", "replay of FILE"); "" without one.
  QString backendName() const;
  /// Why there is no backend ("" when there is one).
  const QString& backendError() const { return backendError_; }
  /// The device manager (null without a backend).
  input::DeviceManager* devices() { return manager_.get(); }
  /// Every known device attached at the last scan, open or not.
  std::vector<input::DeviceStatus> deviceList() const;
  /// Whether an open device drives the navigation now.
  bool deviceActive() const { return activePath_.has_value(); }
  /// The last state read from the active device and its processing by the current profile.
  const input::DeviceState& lastState() const { return lastState_; }
  const input::ProcessedAxes& lastAxes() const { return lastAxes_; }
  /// Where the motions go (the mode and speed the camera's owner publishes, for the dialog).
  const NavigationPosition& navigation() const { return navigation_; }
  /// How many motions were requested so far (tests, the dialog).
  qulonglong motionCount() const { return motions_; }

  /// Whether the profiles are read from and written to QSettings. Turning it on reads the
  /// current profile ("input/profile"; the default when absent; a malformed one is a status
  /// message and the default) and the saved ones; off: the default profile, nothing saved.
  void setUseSettings(bool use);
  bool useSettings() const { return useSettings_; }

  const input::InputProfile& profile() const { return profile_; }
  /// Makes `profile` the current one (written to the settings when they are used); emits
  /// profileChanged when it differs.
  void setProfile(const input::InputProfile& profile);
  /// Sets the current profile's "keys" (the Ui part, when the key bindings change).
  void setProfileKeys(const std::map<std::string, std::vector<std::string>>& keys);

  /// The saved profiles' names, sorted.
  QStringList savedProfileNames() const;
  std::optional<input::InputProfile> savedProfile(const QString& name) const;
  /// Saves `profile` under `name` (its name set to it), replacing one of that name.
  void saveProfile(const QString& name, input::InputProfile profile);
  void deleteSavedProfile(const QString& name);

  /// One tick now (tests): the events, then the drive with `seconds` since the previous tick
  /// (none for 0 seconds: a timer that fired twice at once).
  void tick(double seconds);

 signals:
  /// For the status bar: devices connected, disconnected, refused; a backend or settings error.
  void statusMessage(const QString& message);
  /// The attached devices changed (plugged, unplugged, opened or refused).
  void devicesChanged();
  /// The active device's raw state and its processing, at most every kAxesIntervalMs.
  void axesChanged(const viren::input::DeviceState& raw,
                   const viren::input::ProcessedAxes& processed);
  void profileChanged();
  void savedProfilesChanged();

 private:
  void onTimer();
  void takeEvents();
  void writeProfile();
  void stopDevice();

  NavigationPosition& navigation_;
  std::unique_ptr<input::DeviceManager> manager_;
  QString backendError_;
  QTimer timer_;
  QElapsedTimer clock_;
  qint64 lastTickNs_ = 0;  ///< clock_ at the previous tick
  QElapsedTimer axesClock_;
  input::InputDriver driver_;
  input::InputProfile profile_ = input::defaultProfile();
  std::map<QString, input::InputProfile> saved_;
  bool useSettings_ = false;
  bool navigationGone_ = false;  ///< the NavigationPosition was destroyed (its window closed)
  std::optional<std::string> activePath_;
  input::DeviceState lastState_;
  input::ProcessedAxes lastAxes_;
  bool axesPending_ = false;
  qulonglong motions_ = 0;
};

}  // namespace viren
