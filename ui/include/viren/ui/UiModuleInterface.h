#pragma once
/// \file UiModuleInterface.h
/// UI-side registries and the interface a module plugin implements (besides ModuleInterface)
/// when it offers panes, menu actions or slice-view tools. Kept out of viren_core so that core
/// and logic libraries never see QtWidgets.

#include <QKeySequence>
#include <QString>
#include <QtPlugin>
#include <functional>

#include "viren/core/Registry.h"

class QMouseEvent;
class QPainter;
class QWidget;

namespace viren {

class BackgroundJob;
class ModuleContext;
class SliceView;
class SliceViewerModel;
class Study;
struct UiContext;

/// A dockable pane a module offers. The main window creates it once, puts it in a dock, lists it
/// in the View menu and saves its place in the layout.
struct PaneFactory {
  QString id;             ///< stable object name used in saved layouts ("viren.io.study")
  QString title;          ///< dock title
  int defaultArea = 0x2;  ///< Qt::DockWidgetArea (default: right)
  std::function<QWidget*(UiContext&, QWidget* parent)> create;
};

/// A menu action a module offers ("Tools/Enhance/Median...").
struct ActionEntry {
  QString menuPath;  ///< top-level menu, optionally "Menu/Submenu"
  QString text;
  QKeySequence shortcut;
  std::function<void(UiContext&)> trigger;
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

using PaneRegistry = Registry<PaneFactory>;
using ActionRegistry = Registry<ActionEntry>;
using ToolRegistry = Registry<SliceTool>;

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
