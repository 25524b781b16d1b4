#pragma once
/// \file InputDialog.h
/// Edit > Input Settings...: the 6-DOF devices and their mapping, the key bindings, profiles.
/// - Devices: the known devices attached (name, VID:PID, report format, buttons, open or why
///   not), live bars of the active device's six axes (raw and processed by the profile being
///   edited), the buttons held and the motion they ask for;
/// - Axes: per device axis its camera motion, dead zone, sensitivity, curve, invert; the full
///   scale, the top speed and turn rate, the dominant-axis mode;
/// - Buttons: each device button's navigation action;
/// - Keys: every rebindable key (InputKeysPage), conflicts refused;
/// - Profiles: the saved ones (load, save as, delete), export and import as JSON, reset to the
///   defaults.
/// The axis and button settings apply live (the device drives with them while the dialog is
/// open, so the bars show them); the keys on OK / Apply, both refused while keys conflict.
/// Cancel brings back the profile and the key bindings of the last Apply (or of the opening).

#include <QDialog>
#include <QWidget>
#include <array>

#include "InputUi.h"
#include "viren/input/Profile.h"

class QCheckBox;
class QComboBox;
class QDialogButtonBox;
class QDoubleSpinBox;
class QGridLayout;
class QLabel;
class QListWidget;
class QTabWidget;
class QTableWidget;

namespace viren {

class InputKeysPage;
class InputService;
class KeyBindings;

/// A horizontal bar of a value in [-1, 1] from the centre (its "value" property is the value
/// shown, for tests).
class AxisBar : public QWidget {
 public:
  explicit AxisBar(QWidget* parent = nullptr);
  void setValue(double v, const QString& text);
  QSize sizeHint() const override { return {220, 18}; }

 protected:
  void paintEvent(QPaintEvent* e) override;

 private:
  double value_ = 0;
  QString text_;
};

class InputDialog : public QDialog {
  Q_OBJECT
 public:
  InputDialog(InputService& service, KeyBindings* bindings, QWidget* parent = nullptr);

  /// The profile as edited (the keys as the Keys page proposes them).
  input::InputProfile editedProfile() const;
  InputKeysPage* keysPage() const { return keys_; }
  /// Writes editedProfile() as JSON to `path`; a failure is a message box (false).
  bool exportProfile(const QString& path);
  /// Reads a profile from `path` into the dialog; a bad file is a message box naming the
  /// problem, nothing changed (false).
  bool importProfile(const QString& path);
  /// The default profile into the dialog (the keys their defaults).
  void resetToDefaults();
  /// Applies the edited profile and keys; refused (false, the reason shown) while keys conflict.
  bool apply();

  void accept() override;
  void reject() override;

 private:
  QWidget* makeDevicesPage();
  QWidget* makeAxesPage();
  QWidget* makeButtonsPage();
  QWidget* makeProfilesPage();
  void loadProfile(const input::InputProfile& p);
  void showProfile();
  void rebuildButtons();
  void refreshDevices();
  void refreshSaved();
  void showAxes(const input::DeviceState& raw, const input::ProcessedAxes& processed);
  QString navigationText() const;
  void axesEdited();
  void liveApply();
  void keysEdited();
  void saveAs();
  void message(const QString& title, const QString& text);

  InputService& service_;
  KeyBindings* bindings_;
  input::InputProfile profile_;   ///< being edited (keys: as last loaded; see editedProfile)
  input::InputProfile original_;  ///< what Cancel restores
  KeyMap originalKeys_;
  bool updating_ = false;

  QTabWidget* tabs_ = nullptr;
  QLabel* backend_ = nullptr;
  QTableWidget* devices_ = nullptr;
  std::array<AxisBar*, 6> rawBars_{};
  std::array<AxisBar*, 6> processedBars_{};
  QLabel* held_ = nullptr;
  QLabel* motion_ = nullptr;
  std::array<QComboBox*, 6> motionCombos_{};
  std::array<QDoubleSpinBox*, 6> deadZones_{};
  std::array<QDoubleSpinBox*, 6> sensitivities_{};
  std::array<QDoubleSpinBox*, 6> curves_{};
  std::array<QCheckBox*, 6> inverts_{};
  QDoubleSpinBox* fullScale_ = nullptr;
  QDoubleSpinBox* maxSpeed_ = nullptr;
  QDoubleSpinBox* maxTurn_ = nullptr;
  QCheckBox* dominant_ = nullptr;
  QLabel* buttonsNote_ = nullptr;
  QGridLayout* buttonsGrid_ = nullptr;
  QWidget* buttonsHost_ = nullptr;
  InputKeysPage* keys_ = nullptr;
  QLabel* profileName_ = nullptr;
  QListWidget* saved_ = nullptr;
  QLabel* blocked_ = nullptr;
  QDialogButtonBox* box_ = nullptr;
};

}  // namespace viren
