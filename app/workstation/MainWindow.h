#pragma once
#include <QMainWindow>
#include <QStringList>
#include <functional>
#include <memory>

#include "viren/core/ImageGeometry.h"
#include "viren/core/StudyItem.h"
#include "viren/ui/KeyBindings.h"
#include "viren/ui/UiModuleInterface.h"

class QLabel;
class QTimer;
class QProgressBar;
class QToolButton;
class QMenu;

namespace viren {

class Autosave;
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
/// The key image sources of the three slice views (KeyImages.cpp): "axial", "coronal" and
/// "sagittal", each the whole slice through the finding's point as `viewer` shows it (window/
/// level, label maps, the world overlays with the finding markers), the point marked.
void registerSliceKeyImages(KeyImageSourceRegistry& registry, SliceViewerModel& viewer);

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

  /// Opens a file or DICOM folder as a new study: asks what to do with the open study's unsaved
  /// work (save / discard / cancel), reads off the GUI thread, and once read closes the open
  /// study with all its items, markers, views and jobs. `done(ok)` runs when it has finished.
  void openPath(const QString& path, std::function<void(bool ok, const QString& error)> done = {});
  /// Adds a volume to the open study (another series of the same patient); refused for a
  /// volume whose patient ID differs from the study's.
  void addVolumeToStudy(const QString& path,
                        std::function<void(bool ok, const QString& error)> done = {});
  /// File > Close Study: asks about unsaved work, then closes the study.
  void closeStudy();
  /// Saves the study's work (derived volumes, and every item a plugin's ItemSaver writes) into
  /// a folder the user chooses (the last one when not interactive); `done(ok)` afterwards.
  void saveStudyWork(std::function<void(bool ok)> done);
  /// Where saveStudyWork writes when not interactive (and where its dialog starts).
  void setSaveFolder(const QString& folder) { saveFolder_ = folder; }
  /// Applies options after construction (the launcher knows them only once the plugins' item
  /// options are parsed): restores the user's layout and recent files when useSettings.
  void setOptions(Options options);
  /// Loads an item (label map, path...) with a plugin's loader into the open study; a failure
  /// is shown in a dialog when interactive, then `done(ok, error)`.
  void loadItem(const ItemLoader& loader, const QString& file,
                std::function<void(bool ok, const QString& error)> done = {});
  /// The same with the loader of command line option `option` ("labelmap", "path"); false
  /// (and `done(false, why)`) when no plugin registered one.
  bool loadItem(const QString& option, const QString& file,
                std::function<void(bool ok, const QString& error)> done = {});
  /// Opens a session (`.viren`, docs/SESSION.md) as the study: asks about the open study's
  /// unsaved work, reads in a job, and only then closes the open study, adds the session's
  /// items and restores the workstation's state (SessionStateEntry); a file that cannot be read
  /// (corrupt, of a newer version) is shown in a dialog and the open study stays as it was.
  /// openPath() sends a session file here. `done(ok, error)` afterwards.
  void openSession(const QString& file,
                   std::function<void(bool ok, const QString& error)> done = {});
  /// File > Save Session: into the session file the study was opened from or saved as, else as
  /// Save As (a file dialog; not interactive: fails without a session file).
  void saveSession(std::function<void(bool ok)> done);
  /// File > Save Session As: a file dialog with "Embed volumes", then writeSession().
  void saveSessionAs(std::function<void(bool ok)> done);
  /// Writes the study as a session to `file` in a job (the snapshot taken now, on the GUI
  /// thread); on success the study is clean and `file` its session; a failure leaves an
  /// existing `file` as it was and says why (a dialog, or stderr when not interactive).
  void writeSession(const QString& file, bool embedVolumes,
                    std::function<void(bool ok, const QString& error)> done);
  /// The session file the study belongs to ("" for none: saving asks where).
  const QString& sessionFile() const { return sessionFile_; }
  /// At start: offers the unsaved work of earlier runs that ended without saving (Autosave's
  /// orphans, newest first: Recover / Discard / Later), or recovers the newest without asking
  /// when `autoAccept`. Recovered work opens as unsaved, with no session file. `done(recovered,
  /// what)`: what was recovered ("<time>: N items: ...").
  void offerRecovery(bool autoAccept,
                     std::function<void(bool recovered, const QString& what)> done);
  Autosave& autosave() { return *autosave_; }
  /// Runs a job with the status bar's progress bar and cancel button (takes ownership).
  void runJob(BackgroundJob* job);
  bool isBusy() const { return job_ != nullptr; }

  /// What the UI modules were given (the launcher sets studyDatabase from `--db`).
  UiContext& uiContext() { return *ui_; }
  Study& study() { return *study_; }
  const ItemLoaderRegistry& itemLoaders() const { return itemLoaders_; }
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
  void loadVolume(const QString& path, bool newStudy,
                  std::function<void(bool, const QString&)> done);
  /// Runs `proceed` when the open study may close: nothing unsaved, not interactive, the user
  /// chose Discard, or chose Save and the save succeeded; `cancel` otherwise.
  void whenStudyMayClose(const QString& title, std::function<void()> proceed,
                         std::function<void()> cancel);
  /// Closes the study now: every item, the views' volume and overlays, the panes' state.
  void clearStudy();
  const ItemSaver* saverFor(const StudyItem& item) const;
  void createPanes();
  void createMenus();
  /// The File menu (MainWindowFile.cpp).
  void createFileMenu();
  /// The session's state entries, the autosave (MainWindowSession.cpp); from the constructor.
  void setUpSessions();
  /// The job that writes `snapshot` of the study to `file` (not started).
  BackgroundJob* sessionWriteJob(const QString& file, bool embedVolumes);
  /// Reads `file` in a job, then replaces the study with it; `recovered`: work of a crashed
  /// run (opens as unsaved, with no session file).
  void readSession(const QString& file, bool recovered,
                   std::function<void(bool, const QString&)> done);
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
  ItemSaverRegistry itemSavers_;
  LayoutPresetRegistry layoutPresets_;
  KeyHelpRegistry keyHelp_;
  SessionStateRegistry sessionState_;
  KeyImageSourceRegistry keyImages_;
  DropHandlerRegistry dropHandlers_;
  KeyBindings keyBindings_;  ///< every rebindable key (KeyBindings.h)
  QString saveFolder_;
  bool closeAfterSave_ = false;  ///< Quit chose Save: close without asking again once saved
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
  QString sessionFile_;        ///< the study's session ("" for none)
  bool embedVolumes_ = false;  ///< the last Save As's choice, kept by Save
  Autosave* autosave_ = nullptr;
};

}  // namespace viren
