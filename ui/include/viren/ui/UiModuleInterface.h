#pragma once
/// \file UiModuleInterface.h
/// UI-side registries and the interface a module plugin implements (besides ModuleInterface)
/// when it offers panes, menu actions or slice-view tools. Kept out of viren_core so that core
/// and logic libraries never see QtWidgets.

#include <QImage>
#include <QJsonObject>
#include <QKeySequence>
#include <QSize>
#include <QString>
#include <QStringList>
#include <QtPlugin>
#include <functional>
#include <map>

#include "viren/core/Progress.h"
#include "viren/core/Registry.h"
#include "viren/core/StudyItem.h"
#include "viren/core/Vec3.h"

class QMouseEvent;
class QPainter;
class QWidget;

namespace viren {

class BackgroundJob;
class KeyBindings;
class LayoutManager;
class ModuleContext;
class SliceView;
class SliceViewerModel;
class Study;
class StudyItem;
struct UiContext;

/// A dockable pane a module offers. The main window creates it once, puts it in a dock, lists it
/// in the View menu and saves its place in the layout.
/// The workstation's own panes (what plugins' layout presets arrange around).
namespace pane {
inline constexpr const char* kAxial = "viren.slice.axial";
inline constexpr const char* kCoronal = "viren.slice.coronal";
inline constexpr const char* kSagittal = "viren.slice.sagittal";
inline constexpr const char* kStudy = "viren.study";
}  // namespace pane

/// What a pane is to the layouts: a view (images: slice views, the endoscopic view, the
/// overview) gets the room a preset gives it; a tool (controls: segmentation, centerline,
/// enhancement) shares a tabbed column and scrolls when its controls do not fit the height.
enum class PaneRole { Tool, View };

struct PaneFactory {
  QString id;             ///< stable object name used in saved layouts ("viren.io.study")
  QString title;          ///< dock title
  int defaultArea = 0x2;  ///< Qt::DockWidgetArea (default: right)
  std::function<QWidget*(UiContext&, QWidget* parent)> create;
  PaneRole role = PaneRole::Tool;
};

/// A menu action a module offers ("Tools/Enhance/Median...").
struct ActionEntry {
  QString menuPath;  ///< top-level menu, optionally "Menu/Submenu"
  QString text;
  QKeySequence shortcut;
  std::function<void(UiContext&)> trigger;
  /// Whether the action can be used now (e.g. only with a path); empty: always. The main window
  /// asks each time the action's menu opens; the trigger checks again (a shortcut bypasses the
  /// menu).
  std::function<bool(UiContext&)> enabled = {};
  bool toolBar = false;  ///< also a button on the Tools tool bar ("Mark finding")
};

/// An interaction tool for the slice views (navigate, seed, brush, ruler...). The active tool
/// gets the left-button events of every slice view.
class SliceTool {
 public:
  virtual ~SliceTool() = default;
  virtual QString id() const = 0;
  virtual QString name() const = 0;
  virtual QString statusTip() const { return {}; }
  /// Return true when the event was used.
  virtual bool mousePress(SliceView& view, QMouseEvent* e) = 0;
  virtual bool mouseMove(SliceView& view, QMouseEvent* e) = 0;
  virtual bool mouseRelease(SliceView& view, QMouseEvent* e) = 0;
  /// Draws the tool's marks over the slice.
  virtual void paint(SliceView&, QPainter&) {}
};

/// A reader of study items other than volumes (a label map, a PATH.json, later a session) that
/// a plugin contributes. The workstation knows none of them itself: it offers each as a command
/// line option (`viren --<option> FILE`, applied in `order` once the volume is open) and lists
/// them in File > Open Item. `load` reads in the background (UiContext::runJob), publishes what it
/// read through the undo stack on the GUI thread, then calls `done`.
struct ItemLoader {
  QString id;           ///< "viren.segmentation.labelmap"
  QString option;       ///< command line option without dashes ("labelmap")
  QString valueName;    ///< "MASK"
  QString description;  ///< help text of the option and the menu entry
  QString fileFilter;   ///< Qt file dialog filter
  int order = 0;        ///< command line options load in ascending order (label maps first)
  std::function<void(UiContext&, const QString& path,
                     std::function<void(bool ok, const QString& error)> done)>
      load;
};

/// How a plugin saves one kind of study item (label maps, paths) when the user closes a study
/// with unsaved work and chooses Save: the workstation asks for a folder once and calls `prepare`
/// on the GUI thread for each item of `typeName`, with the file it chose (`<item name><suffix>`,
/// checked against the study's source files); the returned work runs off the GUI thread and
/// writes the file through AtomicFile, throwing viren::Error on failure. `prepare` copies or
/// shares what the work needs, so the item may go away meanwhile.
struct ItemSaver {
  QString typeName;  ///< StudyItem::typeName() it saves ("labelmap", "path")
  QString suffix;    ///< file name ending (".seg.nrrd", ".path.json")
  std::function<std::function<void(const Progress::Range&)>(UiContext&, const StudyItem& item,
                                                            const std::string& file)>
      prepare;
};

/// A layout preset a plugin contributes (the rendering plugin's "Endoscopy"). `apply` arranges
/// the docks of `layouts` (LayoutManager::window() is the main window); it is offered only when
/// every pane of `requiredPanes` exists.
struct LayoutPresetEntry {
  QString name;
  QStringList requiredPanes;
  std::function<void(LayoutManager& layouts)> apply;
};

/// Keys a view handles itself while it has the focus (the endoscopic view's flight keys), for
/// Help > Keyboard Shortcuts beside the menus' shortcuts. The view builds its key handling and
/// these entries from one table, so the list says what the keys do.
struct KeyHelpEntry {
  QString keys;     ///< native text ("W, Up")
  QString action;   ///< what they do
  QString context;  ///< where ("Endoscopic view (with the focus)")
};

/// A part of the workstation's state that a session keeps (the window layout, window/level and
/// crosshair; the camera, path flown, mode and keyframes; ...), as one JSON object under `key` in
/// the session manifest's "ui" (session::Snapshot::uiJson). `save` runs on the GUI thread when a
/// session is saved; `restore` after a session's items are in the study, with `idMap` (the
/// session file's item ids -> the study's) for the ids the object names. An object restore does
/// not understand is ignored, never an error.
struct SessionStateEntry {
  QString key;  ///< "layout", "navigation", ...
  std::function<QJsonObject()> save;
  std::function<void(const QJsonObject& state, const std::map<ItemId, ItemId>& idMap)> restore;
};

/// A view whose picture a finding keeps as a key image (the endoscopic view, the slice views,
/// the overview). `grab` renders what the view shows at `pointMm` (the slices through the point,
/// the overview with the finding markers, the endoscopic view from its current camera) into an
/// image of about `size`, on the GUI thread; a null image when it cannot (no volume, no path).
struct KeyImageSource {
  QString view;   ///< KeyImage::view: "endoscopic", "axial", "coronal", "sagittal", "overview"
  QString title;  ///< "Endoscopic view"
  int order = 0;  ///< key images are taken and shown in ascending order
  std::function<QImage(const Vec3& pointMm, QSize size)> grab;
};

/// What a plugin does with files and folders dropped on the main window (the DICOM database
/// imports folders). The main window offers a drop to each handler in registration order; the
/// first whose `accepts` says yes gets every path of it. With none, the first path opens as a
/// study (a volume, a DICOM folder or a session), as it always has.
struct DropHandler {
  QString id;  ///< "viren.dicomnet.import"
  std::function<bool(const QStringList& paths)> accepts;
  std::function<void(UiContext&, const QStringList& paths)> handle;
};

using PaneRegistry = Registry<PaneFactory>;
using ActionRegistry = Registry<ActionEntry>;
using ToolRegistry = Registry<SliceTool>;
using ItemLoaderRegistry = Registry<ItemLoader>;
using ItemSaverRegistry = Registry<ItemSaver>;
using LayoutPresetRegistry = Registry<LayoutPresetEntry>;
using KeyHelpRegistry = Registry<KeyHelpEntry>;
using SessionStateRegistry = Registry<SessionStateEntry>;
using KeyImageSourceRegistry = Registry<KeyImageSource>;
using DropHandlerRegistry = Registry<DropHandler>;

/// What UI modules get: the study, the slice viewer state, the logic registries, the UI
/// registries to fill, and a way to run long work with the status bar's progress and cancel.
struct UiContext {
  Study& study;
  SliceViewerModel& viewer;
  ModuleContext& modules;
  PaneRegistry& panes;
  ActionRegistry& actions;
  ToolRegistry& tools;
  QWidget* mainWindow = nullptr;
  /// Starts the job (the main window shows its progress and a cancel button and takes
  /// ownership).
  std::function<void(BackgroundJob*)> runJob;
  ItemLoaderRegistry* itemLoaders = nullptr;      ///< filled by plugins (may be null in tests)
  ItemSaverRegistry* itemSavers = nullptr;        ///< filled by plugins (may be null in tests)
  LayoutPresetRegistry* layoutPresets = nullptr;  ///< filled by plugins (may be null in tests)
  KeyHelpRegistry* keyHelp = nullptr;             ///< filled by plugins (may be null in tests)
  SessionStateRegistry* sessionState = nullptr;   ///< filled by plugins (may be null in tests)
  KeyImageSourceRegistry* keyImages = nullptr;    ///< filled by plugins (may be null in tests)
  DropHandlerRegistry* dropHandlers = nullptr;    ///< filled by plugins (may be null in tests)
  /// Every rebindable key (KeyBindings.h): menu actions, slice navigation, flight keys; edited in
  /// the Input settings (may be null in tests).
  KeyBindings* keyBindings = nullptr;
  /// Opens a file or folder as the workstation's File > Open does (a volume, the series of a
  /// DICOM file or folder, a session; the question about unsaved work first), then calls `done`
  /// on the GUI thread. Empty in tests without a main window.
  std::function<void(const QString& path, std::function<void(bool ok, const QString& error)> done)>
      openPath = {};
  /// `viren --db FILE`: the local study database (empty: StudyDb::defaultPath()). The launcher
  /// sets it after the plugins are loaded, so a plugin reads it when it first opens the database,
  /// not in initializeUi.
  QString studyDatabase = {};
  /// Whether plugins may read and write the user's settings (QSettings): false under
  /// `viren --no-settings`, `--screenshot` and in tests (MainWindow::Options::useSettings; set
  /// again when the options change, so read it when the settings are first needed).
  bool useSettings = true;
  /// Whether errors may be shown in dialogs (false: stderr; MainWindow::Options::interactive).
  bool interactive = true;
};

class UiModuleInterface {
 public:
  virtual ~UiModuleInterface() = default;
  /// Registers panes, actions and tools; called after every module's initialize().
  virtual void initializeUi(UiContext& context, const std::string& moduleName) = 0;
};

}  // namespace viren

#define VIREN_UI_MODULE_IID "org.viren.workstation.UiModuleInterface/1"
Q_DECLARE_INTERFACE(viren::UiModuleInterface, VIREN_UI_MODULE_IID)
