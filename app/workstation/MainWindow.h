#pragma once
#include <QMainWindow>
#include <QStringList>
#include <functional>
#include <memory>

#include "viren/core/ImageGeometry.h"
#include "viren/core/StudyItem.h"
#include "viren/ui/UiModuleInterface.h"

class QLabel;
class QTimer;
class QProgressBar;
class QToolButton;
class QMenu;

namespace viren {

class BackgroundJob;
class Volume;
class LayoutManager;
class ModuleContext;
class PluginManager;
class SliceView;
class SliceViewerModel;
class Study;

/// The workstation window: dockable panes (three linked slice views, the study pane, and what
/// the module plugins offer), menus, the status bar with cursor readout and job progress.
class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  struct Options {
    bool useSettings = true;  ///< restore/save the user's layout and recent files
    bool interactive = true;  ///< errors in dialogs (false: on stderr, for --screenshot)
  };
  MainWindow(ModuleContext& modules, PluginManager& plugins, Options options,
             QWidget* parent = nullptr);
  ~MainWindow() override;

  /// Loads a file or DICOM folder off the GUI thread; `done(ok)` runs when it has finished.
  void openPath(const QString& path, std::function<void(bool ok, const QString& error)> done = {});
  /// Loads a uint8 volume on the active volume's grid as a label map (for --labelmap).
  void openLabelMap(const QString& path, std::function<void(bool ok, const QString& error)> done);
  /// Runs a job with the status bar's progress bar and cancel button (takes ownership).
  void runJob(BackgroundJob* job);
  bool isBusy() const { return job_ != nullptr; }

  Study& study() { return *study_; }
  SliceViewerModel& viewer() { return *viewer_; }
  LayoutManager& layouts() { return *layouts_; }
  SliceView* sliceView(int orientation) const { return views_[orientation]; }
  QLabel* cursorReadout() const { return cursorLabel_; }

 protected:
  void closeEvent(QCloseEvent* e) override;
  void dragEnterEvent(QDragEnterEvent* e) override;
  void dropEvent(QDropEvent* e) override;

 private:
  /// Reads `path` in a background job; `handle` gets the volume (null on failure) on the GUI
  /// thread and returns an error text (empty on success), which `done` then receives.
  /// Reads `path` in a background job. A header whose data file lies outside its folder is
  /// read only after the user allows it (asked here; refused without asking when not
  /// interactive); `allowExternal` is that answer.
  void readInBackground(
      const QString& path,
      std::function<QString(std::shared_ptr<Volume>, bool canceled, const QString& error)> handle,
      std::function<void(bool, const QString&)> done, bool allowExternal = false);
  void createPanes();
  void createMenus();
  void createStatusBar();
  void registerPresets();
  void loadUiModules();
  void updateCursorReadout(const Vec3& world, bool inside);
  /// The running job's progress in the status bar: a fraction, or a busy bar (a stage that
  /// cannot say how far it is), and the job's title with the stage's message.
  void showJobProgress(double fraction, bool busy, QString message);
  /// Why a job was not started (another one runs): the status bar's message and a notice beside
  /// the Cancel button, for 10 s; no box, so Cancel stays reachable.
  void showBusyNotice(const QString& why);
  void onActiveVolumeChanged(ItemId id);
  void syncOverlays();
  void addRecent(const QString& path);
  void rebuildRecentMenu();
  void showError(const QString& title, const QString& text);
  void saveVolumeAs();
  void updateTitle();

  ModuleContext& modules_;
  PluginManager& plugins_;
  Options options_;
  std::unique_ptr<Study> study_;
  std::unique_ptr<SliceViewerModel> viewer_;
  PaneRegistry panes_;
  ActionRegistry actions_;
  ToolRegistry tools_;
  ItemLoaderRegistry itemLoaders_;
  LayoutPresetRegistry layoutPresets_;
  std::unique_ptr<UiContext> ui_;
  LayoutManager* layouts_ = nullptr;
  SliceView* views_[3] = {nullptr, nullptr, nullptr};
  QLabel* cursorLabel_ = nullptr;
  QLabel* jobLabel_ = nullptr;
  QLabel* busyNotice_ = nullptr;
  QTimer* busyNoticeTimer_ = nullptr;
  QProgressBar* progressBar_ = nullptr;
  QToolButton* cancelButton_ = nullptr;
  QMenu* recentMenu_ = nullptr;
  QStringList recent_;
  BackgroundJob* job_ = nullptr;
};

}  // namespace viren
