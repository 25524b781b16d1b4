#include "MainWindow.h"

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QDockWidget>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QProgressBar>
#include <QSettings>
#include <QStatusBar>
#include <QTimer>
#include <QToolButton>
#include <algorithm>
#include <iostream>

#include "Autosave.h"
#include "ModulesDialog.h"
#include "Shortcuts.h"
#include "ShortcutsDialog.h"
#include "ToolBar.h"
#include "viren/core/BackgroundJob.h"
#include "viren/core/Error.h"
#include "viren/core/LabelMap.h"
#include "viren/core/ModuleInterface.h"
#include "viren/core/PluginManager.h"
#include "viren/core/Study.h"
#include "viren/core/Volume.h"
#include "viren/core/VolumeIO.h"
#include "viren/ui/JobProgressBar.h"
#include "viren/ui/LayoutManager.h"
#include "viren/ui/PatientOverlay.h"
#include "viren/ui/SaveGuard.h"
#include "viren/ui/SliceView.h"
#include "viren/ui/SliceViewerModel.h"
#include "viren/ui/StudyPane.h"
#include "viren/ui/WindowLevel.h"

namespace viren {

namespace {
// Pane ids in SliceOrientation order (axial, coronal, sagittal): views_[o] and kPaneIds[o]
// are indexed by the same orientation value, so the order must match the enum.
const char* kPaneIds[3] = {pane::kAxial, pane::kCoronal, pane::kSagittal};
constexpr const char* kStudyPaneId = pane::kStudy;
}  // namespace

MainWindow::MainWindow(ModuleContext& modules, PluginManager& plugins, Options options,
                       QWidget* parent)
    : QMainWindow(parent),
      modules_(modules),
      plugins_(plugins),
      options_(options),
      study_(std::make_unique<Study>()),
      viewer_(std::make_unique<SliceViewerModel>()) {
  setObjectName("VirEnMainWindow");
  setWindowIcon(QIcon(":/viren/icons/viren.svg"));
  setAcceptDrops(true);
  // The context handed to every UI module. It holds references into this window (registries,
  // study, viewer), so it is built after them and must not outlive the window; plugins start
  // their background work through the runJob callback, never on their own threads.
  ui_ = std::make_unique<UiContext>(UiContext{
      *study_, *viewer_, modules_, panes_, actions_, tools_, this,
      [this](BackgroundJob* j) { runJob(j); }, &itemLoaders_, &itemSavers_, &layoutPresets_,
      &keyHelp_, &sessionState_, &keyImages_, &dropHandlers_, &keyBindings_,
      [this](const QString& path, std::function<void(bool, const QString&)> done) {
        openPath(path, std::move(done));
      },
      QString()});
  registerSliceKeyImages(keyImages_, *viewer_);  // findings' key images of the slices
  // Switching the active volume re-points the slice views and the title at the new volume.
  connect(study_.get(), &Study::activeVolumeChanged, this, &MainWindow::onActiveVolumeChanged);
  // Label maps and seeds of the study are drawn in every slice view.
  connect(study_.get(), &Study::itemAdded, this, &MainWindow::syncOverlays);
  connect(study_.get(), &Study::itemRemoved, this, &MainWindow::syncOverlays);
  connect(study_.get(), &Study::itemChanged, this, &MainWindow::syncOverlays);
  // The undo stack's clean state is the study's saved state: it drives the "* " in the title.
  connect(&study_->undoStack(), &UndoStack::cleanChanged, this, &MainWindow::updateTitle);

  // Order matters: panes before the UI modules (they add their own panes and look up ours),
  // presets once every pane exists, menus last so they list every registered action and tool.
  createPanes();
  setUpSessions();  // the workstation's session state first: it is restored before the plugins'
  loadUiModules();
  registerPresets();
  createStatusBar();
  createMenus();
  resize(1400, 900);
  layouts_->applyPreset("Slices");
  setOptions(options_);
  updateTitle();
}

// Settings are read only when allowed: tests and --screenshot runs must neither depend on
// nor overwrite the user's saved layout and recent files.
void MainWindow::setOptions(Options options) {
  options_ = options;
  ui_->useSettings = options.useSettings;
  ui_->interactive = options.interactive;
  // The user's autosave interval only when settings are used (else the default).
  autosave_->setIntervalSeconds(Autosave::configuredIntervalSeconds(options_.useSettings));
  if (options_.useSettings) {
    layouts_->restoreUserLayout();
    recent_ = QSettings().value("recentFiles").toStringList();
    rebuildRecentMenu();
  }
}

bool MainWindow::loadItem(const QString& option, const QString& file,
                          std::function<void(bool, const QString&)> done) {
  // Loaders are looked up by their command line option name; the first plugin that registered
  // the option wins.
  for (auto* l : itemLoaders_.all())
    if (l->option == option) {
      loadItem(*l, file, std::move(done));
      return true;
    }
  if (done) done(false, tr("no module loads --%1 items").arg(option));
  return false;
}

void MainWindow::loadItem(const ItemLoader& loader, const QString& file,
                          std::function<void(bool, const QString&)> done) {
  if (!loader.load) {
    if (done) done(false, tr("the loader %1 cannot load").arg(loader.id));
    return;
  }
  // The loader reports asynchronously (it usually reads in a job). A cancellation by the user
  // is not an error worth a dialog; every other failure is shown before `done` hears it.
  loader.load(*ui_, file, [this, file, done](bool ok, const QString& error) {
    if (!ok && error != tr("canceled"))
      showError(tr("Cannot open %1").arg(QFileInfo(file).fileName()), error);
    if (done) done(ok, error);
  });
}

// A running job may still touch the study and the viewer from its worker thread; stop it and
// wait before the members it refers to are destroyed.
MainWindow::~MainWindow() {
  if (job_) {
    job_->cancel();
    job_->wait();
  }
  autosave_->clear();  // a clean exit: no recovery to offer at the next start
}

void MainWindow::createPanes() {
  // Owned by the window through Qt's parent, like the docks it creates.
  layouts_ = new LayoutManager(this);
  // The workstation's own panes go through the same registry as the plugins' panes.
  for (int o = 0; o < 3; ++o) {
    panes_.add("workstation",
               std::make_unique<PaneFactory>(PaneFactory{
                   kPaneIds[o], orientationName(SliceOrientation(o)), Qt::TopDockWidgetArea,
                   [this, o](UiContext&, QWidget* parent) -> QWidget* {
                     // The views share one SliceViewerModel, which links their crosshair,
                     // window/level and overlays; the window keeps raw pointers only to reset their
                     // cameras and read the cursor.
                     auto* v = new SliceView(*viewer_, SliceOrientation(o), parent);
                     views_[o] = v;
                     connect(v, &SliceView::cursorMoved, this, &MainWindow::updateCursorReadout);
                     connect(v, &SliceView::cursorLeft, this, [this] { cursorLabel_->clear(); });
                     return v;
                   },
                   PaneRole::View}));
  }
  panes_.add("workstation", std::make_unique<PaneFactory>(
                                PaneFactory{kStudyPaneId, tr("Study"), Qt::LeftDockWidgetArea,
                                            [this](UiContext&, QWidget* parent) -> QWidget* {
                                              return new StudyPane(*study_, parent);
                                            },
                                            PaneRole::View}));
}

// Plugins are initialised in the plugin manager's dependency order, so a module may use what
// a module it depends on registered.
void MainWindow::loadUiModules() {
  for (const QString& name : plugins_.loadOrder()) {
    const PluginSpec* s = plugins_.plugin(name);
    // Plugins without a user interface (pure logic modules) are skipped here.
    auto* uiModule = s ? qobject_cast<UiModuleInterface*>(s->instanceObject) : nullptr;
    if (!uiModule) continue;
    try {
      // A failing plugin must not take the workstation down: report it and go on with the others.
      uiModule->initializeUi(*ui_, name.toStdString());
    } catch (const std::exception& e) {
      std::cerr << "viren: module " << name.toStdString() << " UI failed: " << e.what() << "\n";
    }
  }
  // Only now, with every module's panes registered, are the pane widgets created and docked.
  for (const auto& e : panes_.entries()) {
    QWidget* w = e.object->create(*ui_, this);
    layouts_->addPane(e.object->id, e.object->title, w, Qt::DockWidgetArea(e.object->defaultArea),
                      e.object->role == PaneRole::Tool);
  }
}

void MainWindow::registerPresets() {
  // Study pane on the left, axial view, then coronal beside it and sagittal beside (Horizontal)
  // or below (Vertical) the coronal view; the tool panes (segmentation, centerline, ...) in a
  // tabbed column next to `toolsBeside`. Views of the plugins (endoscopic, overview) have
  // layouts of their own and stay closed here (View > Panes opens them anywhere). Returns the
  // first tool pane (or null).
  auto arrangeSlices = [this](LayoutManager& lm, Qt::Orientation sagittalSplit, int toolsBeside) {
    QDockWidget *ax = lm.dock(kPaneIds[0]), *co = lm.dock(kPaneIds[1]), *sa = lm.dock(kPaneIds[2]),
                *st = lm.dock(kStudyPaneId);
    addDockWidget(Qt::LeftDockWidgetArea, st);
    addDockWidget(Qt::RightDockWidgetArea, ax);
    splitDockWidget(ax, co, Qt::Horizontal);
    splitDockWidget(co, sa, sagittalSplit);
    const QStringList tools = lm.toolPaneIds();
    // The tool panes share one tabbed column instead of each taking a strip of the views' width.
    QDockWidget* first = lm.tabColumn(tools, lm.dock(kPaneIds[toolsBeside]));
    lm.showOnly(QStringList{kPaneIds[0], kPaneIds[1], kPaneIds[2], kStudyPaneId} + tools);
    return first;
  };
  // Proportions, not pixels: the same preset on 1366 and on 1920 pixels. The study pane gets
  // about a seventh of the width (it was a quarter), the views share most of it.
  auto widths = [this](std::initializer_list<double> parts) {
    QList<int> out;
    // A floor of 80 px keeps a narrow pane usable on a small window.
    for (double f : parts) out << std::max(80, static_cast<int>(f * width()));
    return out;
  };
  // Three slice views side by side, the study pane on the left, tool panes on the right.
  layouts_->addPreset("Slices", [this, arrangeSlices, widths](LayoutManager& lm) {
    QDockWidget* first = arrangeSlices(lm, Qt::Horizontal, 2);
    QDockWidget *ax = lm.dock(kPaneIds[0]), *co = lm.dock(kPaneIds[1]), *sa = lm.dock(kPaneIds[2]),
                *st = lm.dock(kStudyPaneId);
    if (first)
      resizeDocks({st, ax, co, sa, first}, widths({0.14, 0.22, 0.22, 0.22, 0.2}), Qt::Horizontal);
    else
      resizeDocks({st, ax, co, sa}, widths({0.16, 0.28, 0.28, 0.28}), Qt::Horizontal);
  });
  // A large axial view with coronal and sagittal stacked beside it.
  layouts_->addPreset("Axial focus", [this, arrangeSlices, widths](LayoutManager& lm) {
    QDockWidget* first = arrangeSlices(lm, Qt::Vertical, 1);
    QDockWidget *st = lm.dock(kStudyPaneId), *ax = lm.dock(kPaneIds[0]), *co = lm.dock(kPaneIds[1]);
    if (first)
      resizeDocks({st, ax, co, first}, widths({0.14, 0.46, 0.2, 0.2}), Qt::Horizontal);
    else
      resizeDocks({st, ax, co}, widths({0.16, 0.56, 0.28}), Qt::Horizontal);
  });
  // One axial view over the whole window.
  layouts_->addPreset("Axial only", [](LayoutManager& lm) { lm.showOnly({kPaneIds[0]}); });
  // The plugins' presets (the rendering plugin's Endoscopy), where their panes are there.
  // A preset whose plugin panes are missing (plugin disabled or failed) is not offered at all,
  // instead of offering a layout that would apply half-way.
  for (auto* p : layoutPresets_.all()) {
    const bool havePanes = std::all_of(p->requiredPanes.begin(), p->requiredPanes.end(),
                                       [this](const QString& id) { return layouts_->dock(id); });
    if (havePanes) layouts_->addPreset(p->name, p->apply);
  }
}

void MainWindow::createStatusBar() {
  cursorLabel_ = new QLabel(this);
  cursorLabel_->setObjectName("CursorReadout");
  // Wide enough for the world position, voxel index and value, so the status bar does not
  // jump as the readout's length changes while the mouse moves.
  cursorLabel_->setMinimumWidth(520);
  statusBar()->addWidget(cursorLabel_, 1);
  // Says why a job was not started while another runs; a label, not a box, so the running
  // job's Cancel button stays reachable.
  busyNotice_ = new QLabel(this);
  busyNotice_->setObjectName("BusyNotice");
  busyNotice_->setStyleSheet("QLabel { color: #b06000; font-weight: bold; }");
  busyNoticeTimer_ = new QTimer(this);
  busyNoticeTimer_->setSingleShot(true);
  // 10 s, the same time the status bar message shows (see showBusyNotice).
  busyNoticeTimer_->setInterval(10000);
  connect(busyNoticeTimer_, &QTimer::timeout, busyNotice_, &QWidget::hide);
  jobLabel_ = new QLabel(this);
  jobLabel_->setObjectName("JobLabel");
  progressBar_ = new QProgressBar(this);
  progressBar_->setObjectName("JobProgress");
  styleJobProgressBar(progressBar_);
  progressBar_->setMinimumWidth(160);  // as wide busy (no text) as with a percentage
  progressBar_->setMaximumWidth(220);
  cancelButton_ = new QToolButton(this);
  cancelButton_->setText(tr("Cancel"));
  cancelButton_->setObjectName("CancelJobButton");
  statusBar()->addPermanentWidget(busyNotice_);
  statusBar()->addPermanentWidget(jobLabel_);
  statusBar()->addPermanentWidget(progressBar_);
  statusBar()->addPermanentWidget(cancelButton_);
  busyNotice_->hide();
  jobLabel_->hide();
  progressBar_->hide();
  cancelButton_->hide();
  // Cancellation is cooperative: the job only sees a flag, so the bar switches to "canceling"
  // until the job's finished signal hides it.
  connect(cancelButton_, &QToolButton::clicked, this, [this] {
    if (!job_) return;
    job_->cancel();
    cancelButton_->setEnabled(false);  // pressed: the job stops at its next check
    showJobProgress(job_->progress().fraction(), true, {});
  });
}

void MainWindow::createMenus() {
  createFileMenu();

  QMenu* edit = menuBar()->addMenu(tr("&Edit"));
  QAction* undo = edit->addAction(
      tr("&Undo"), this, [this] { study_->undoStack().undo(); }, QKeySequence::Undo);
  QAction* redo = edit->addAction(
      tr("&Redo"), this, [this] { study_->undoStack().redo(); }, QKeySequence::Redo);
  // Stable ids for the key bindings: the texts name the command to undo.
  undo->setObjectName("edit:undo");
  redo->setObjectName("edit:redo");
  // The menu texts name the command that would be undone or redone ("Undo Paint").
  auto refreshUndo = [this, undo, redo] {
    const UndoStack& u = study_->undoStack();
    undo->setEnabled(u.canUndo());
    redo->setEnabled(u.canRedo());
    undo->setText(u.canUndo() ? tr("&Undo %1").arg(QString::fromStdString(u.undoText()))
                              : tr("&Undo"));
    redo->setText(u.canRedo() ? tr("&Redo %1").arg(QString::fromStdString(u.redoText()))
                              : tr("&Redo"));
  };
  connect(&study_->undoStack(), &UndoStack::changed, this, refreshUndo);
  refreshUndo();

  QMenu* view = menuBar()->addMenu(tr("&View"));
  layouts_->populateViewMenu(view);
  QMenu* wl = view->addMenu(tr("&Window/Level"));
  // CT window presets (W/L in HU) with their shortcuts.
  for (const auto& p : ctWindowPresets()) {
    QAction* a =
        wl->addAction(QString("%1  (W %2, L %3)").arg(p.name).arg(p.wl.window).arg(p.wl.level),
                      this, [this, w = p.wl] { viewer_->setWindowLevel(w); });
    a->setShortcut(QKeySequence(p.shortcut));
  }
  // Back to the window/level derived from the volume itself: a CT preset for CT-like data,
  // else the 1st to 99th percentile of its values.
  wl->addAction(tr("Automatic"), this, [this] {
    if (viewer_->volume()) viewer_->setWindowLevel(defaultWindowLevel(*viewer_->volume()));
  });
  QAction* anonymize = view->addAction(tr("&Anonymize Display"));
  anonymize->setObjectName("AnonymizeDisplay");
  anonymize->setCheckable(true);
  anonymize->setToolTip(
      tr("Hide the patient's name, ID, birth date and the institution in the "
         "views and the window title (for screenshots and teaching)."));
  connect(anonymize, &QAction::toggled, viewer_.get(), &SliceViewerModel::setAnonymized);
  // The title also shows the patient's name, so it follows the anonymize switch.
  connect(viewer_.get(), &SliceViewerModel::displayChanged, this, &MainWindow::updateTitle);
  QAction* interp = view->addAction(tr("Smooth (linear) interpolation"));
  interp->setCheckable(true);
  interp->setChecked(viewer_->linearInterpolation());
  connect(interp, &QAction::toggled, viewer_.get(), &SliceViewerModel::setLinearInterpolation);
  view->addAction(
      tr("Reset Zoom and Pan"), this,
      [this] {
        for (auto* v : views_)
          if (v) v->resetCamera();
      },
      QKeySequence(tr("Ctrl+0")));
  view->addAction(tr("Centre Crosshair"), this, [this] {
    if (viewer_->volume()) viewer_->setCrosshair(viewer_->volume()->geometry().worldCenter());
  });
  new SliceNavigationKeys(*this, view, views_);
  // The views' own arrow keys give way to the rebindable actions (SliceView::keyPressEvent).
  for (SliceView* v : views_)
    if (v) v->setProperty("viren.keysFromBindings", true);

  // Tools: crosshair navigation plus what modules registered (menu, tool bar, status bar
  // indicator, Esc), then module actions by menu.
  QMenu* tools = menuBar()->addMenu(tr("&Tools"));
  auto* toolActions = new ToolActions(*this, *viewer_, tools_, tools);
  // First of the permanent widgets (index 0 is the cursor readout, which stretches).
  statusBar()->insertPermanentWidget(1, toolActions->indicator());
  // Module actions by menu path ("Tools/Centerline"): each menu and submenu once, however many
  // actions a module puts in it.
  // Compares titles without the '&' mnemonic marker, so "&Tools" matches "Tools".
  auto childMenu = [](const QList<QAction*>& actions, const QString& title) -> QMenu* {
    for (QAction* a : actions)
      if (a->menu() && a->text().remove('&') == title) return a->menu();
    return nullptr;
  };
  // An empty menu path puts the action in Tools; an unknown top menu is appended in
  // registration order (Help is added after all of them, so it stays last).
  for (auto* entry : actions_.all()) {
    const QStringList parts = entry->menuPath.split('/', Qt::SkipEmptyParts);
    const QString top = parts.value(0, tr("Tools"));
    QMenu* menu = childMenu(menuBar()->actions(), top);
    if (!menu) menu = menuBar()->addMenu(top);
    for (int i = 1; i < parts.size(); ++i) {
      QMenu* sub = childMenu(menu->actions(), parts[i]);
      menu = sub ? sub : menu->addMenu(parts[i]);
    }
    toolActions->addModuleAction(menu, *entry, *ui_);
  }

  QMenu* help = menuBar()->addMenu(tr("&Help"));
  help->addAction(tr("&Keyboard Shortcuts..."), this, [this] {
    ShortcutsDialog d(menuBar(), keyHelp_.all(), this);
    d.exec();
  });
  help->addAction(tr("&Modules..."), this, [this] {
    ModulesDialog d(plugins_, modules_, *ui_, this);
    d.exec();
  });
  help->addAction(tr("&About VirEn"), this, [this] {
    QMessageBox::about(this, tr("About VirEn Workstation"),
                       tr("<b>VirEn Workstation %1</b><p>Virtual endoscopy after Vilanova, "
                          "K&ouml;nig and Gr&ouml;ller.<p>Mouse in slice views: wheel = slices, "
                          "left = crosshair, right-drag = window/level, middle-drag = pan, "
                          "Ctrl+wheel = zoom.")
                           .arg(VIREN_VERSION));
  });
  makeShortcutsApplicationWide(menuBar());
  // Every menu action (the modules' too, they are in the menus now) and tool as a rebindable
  // command; Open Recent's entries come and go with the files.
  registerMenuKeyBindings(keyBindings_, menuBar(), toolActions->toolBar(), {recentMenu_});
  // Two modules (or a module and the window) that claim one key: said on the console, the Input
  // settings' key editor shows them too. The workstation's own defaults have none (tested).
  for (const KeyBindings::Conflict& c : keyBindings_.conflicts())
    qWarning("viren: the key %s is bound to both %s and %s",
             qPrintable(c.key.toString(QKeySequence::PortableText)), qPrintable(c.first),
             qPrintable(c.second));
}

// The single place where background work starts. The window owns the job (Qt parent) from
// here on; the job lives on the GUI thread and emits its signals there (it polls the worker's
// progress with a timer), so the lambdas below may touch widgets.
void MainWindow::runJob(BackgroundJob* job) {
  // An ended job (its finished() handlers still running) does not refuse the next one: the command
  // line chains --labelmap then --path from those handlers.
  if (job_ && job_->isRunning()) {
    // One job at a time. The refusal is a notice in the status bar, never a box: a modal box
    // would block the Cancel button of the running job that the notice points to.
    const QString why = tr("\"%1\" was not started: \"%2\" is still running. Wait for it to "
                           "finish or press Cancel, then try again.")
                            .arg(job->title(), job_->title());
    job->setParent(this);
    job->refuse(why);  // its starter hears why (finished as canceled, with the reason)
    job->deleteLater();
    showBusyNotice(why);
    return;
  }
  job_ = job;
  job->setParent(this);
  busyNotice_->hide();
  showJobProgress(0.0, false, {});
  jobLabel_->show();
  progressBar_->show();
  cancelButton_->show();
  cancelButton_->setEnabled(true);
  // The `job == job_` check ignores a report from a job that is no longer the running one.
  connect(job, &BackgroundJob::progressChanged, this, [this, job](double f, const QString& msg) {
    if (job == job_) showJobProgress(f, job->progress().isBusy(), msg);
  });
  // deleteLater, not delete: we are inside one of the job's own signal emissions.
  connect(job, &BackgroundJob::finished, this, [this, job] {
    // Unless a job chained from an earlier handler of this signal has taken the slot already.
    if (job_ == job) {
      jobLabel_->hide();
      progressBar_->hide();
      cancelButton_->hide();
      busyNotice_->hide();
      job_ = nullptr;
    }
    job->deleteLater();
  });
  // Connected before start, so no early progress or a fast finish is missed.
  job->start();
}

void MainWindow::showJobProgress(double fraction, bool busy, QString message) {
  if (!job_) return;
  if (!cancelButton_->isEnabled()) {  // Cancel was pressed: the job is stopping
    busy = true;
    message = tr("canceling...");
  }
  // A stage that cannot say how far it is: a busy bar with its message, not a full one; a
  // fraction otherwise, truncated, so the bar reads 100 % only when the work reported its end.
  showJobFraction(progressBar_, fraction, busy);
  const QString text = message.isEmpty() ? job_->title() : tr("%1: %2").arg(job_->title(), message);
  // Elided in the middle so both the job's title and the end of the message stay readable; the
  // tooltip has the full text.
  jobLabel_->setText(jobLabel_->fontMetrics().elidedText(text, Qt::ElideMiddle, 560));
  jobLabel_->setToolTip(text);
  progressBar_->setToolTip(text);
}

void MainWindow::showBusyNotice(const QString& why) {
  // The reason where status messages go (after whatever the refused job's starter showed), and
  // a short notice beside the running job's progress bar and Cancel button.
  statusBar()->showMessage(why, 10000);
  busyNotice_->setText(tr("Busy: not started"));
  busyNotice_->setToolTip(why);
  busyNotice_->show();
  busyNoticeTimer_->start();
  // Without a user (scripts, screenshots) the refusal would go unseen in the status bar.
  if (!options_.interactive) std::cerr << "viren: busy: " << why.toStdString() << "\n";
}

// The viewer holds a shared pointer to the volume, so removing the item elsewhere cannot
// free the voxels under a view that still draws them.
void MainWindow::onActiveVolumeChanged(ItemId id) {
  auto item = study_->itemAs<VolumeItem>(id);
  viewer_->setVolume(item ? item->volume() : nullptr);
  syncOverlays();  // the active volume's label maps and seeds
  updateTitle();
}

void MainWindow::syncOverlays() {
  // With several volumes of the patient open, the views draw the active volume's label maps
  // and seeds only (an item that names no source volume is drawn with any).
  // Derived volumes (e.g. an enhanced copy) count as their source, so a label map made on the
  // source stays visible while a derived volume is shown.
  const ItemId active = study_->sourceVolumeOf(study_->activeVolume());
  auto shown = [this, active](ItemId id) {
    const ItemId source = study_->sourceVolumeOf(id);
    return source == 0 || source == active;
  };
  std::vector<std::shared_ptr<const LabelMapItem>> maps;
  for (const auto& lm : study_->itemsOf<LabelMapItem>())
    if (shown(lm->id())) maps.push_back(lm);
  viewer_->setLabelMaps(std::move(maps));
  std::vector<Vec3> seeds;
  for (const auto& s : study_->itemsOf<SeedsItem>())
    if (shown(s->id())) seeds.insert(seeds.end(), s->points().begin(), s->points().end());
  viewer_->setSeeds(std::move(seeds));
}

// Status bar readout for the mouse position: world coordinates in LPS millimetres, plus the
// nearest voxel's index and value when the point lies inside the volume.
void MainWindow::updateCursorReadout(const Vec3& w, bool inside) {
  const auto& v = viewer_->volume();
  if (!v) {
    cursorLabel_->clear();
    return;
  }
  QString text = QString("x %1  y %2  z %3 mm (LPS)")
                     .arg(w[0], 0, 'f', 1)
                     .arg(w[1], 0, 'f', 1)
                     .arg(w[2], 0, 'f', 1);
  if (inside) {
    const Index3 i = v->geometry().worldToNearestIndex(w);
    // Rounding a point on the volume's outer half-voxel border can give an index one past the
    // edge; clamp so valueAt is never asked for a voxel that does not exist.
    const Index3 c{std::clamp<std::int64_t>(i[0], 0, v->geometry().dimensions[0] - 1),
                   std::clamp<std::int64_t>(i[1], 0, v->geometry().dimensions[1] - 1),
                   std::clamp<std::int64_t>(i[2], 0, v->geometry().dimensions[2] - 1)};
    const double value = v->valueAt(c[0], c[1], c[2]);
    // Volumes without a modality (raw, NRRD, MetaImage files) are taken for CT: they get HU too.
    const bool ct = v->metadata().modality == "CT" || v->metadata().modality.empty();
    // Integer voxels print without decimals; float volumes (filtered results) with one.
    text += QString("   voxel (%1, %2, %3)   %4 %5")
                .arg(c[0])
                .arg(c[1])
                .arg(c[2])
                .arg(value, 0, 'f', v->scalarType() == ScalarType::Float32 ? 1 : 0)
                .arg(ct ? "HU" : "");
  } else {
    text += tr("   outside the volume");
  }
  cursorLabel_->setText(text);
}

// Non-interactive runs must never block on a dialog nobody will click.
void MainWindow::showError(const QString& title, const QString& text) {
  if (options_.interactive)
    QMessageBox::critical(this, title, text);
  else
    std::cerr << "viren: " << title.toStdString() << ": " << text.toStdString() << "\n";
}

void MainWindow::updateTitle() {
  // Whose study this is, first: several windows or a screenshot must not leave it in doubt.
  QString title = "VirEn Workstation";
  if (auto item = study_->itemAs<VolumeItem>(study_->activeVolume())) {
    title = QString::fromStdString(item->name()) + " - " + title;
    const QString who = patientTitle(item->volume()->metadata(), viewer_->anonymized());
    if (!who.isEmpty()) title = who + " - " + title;
  }
  if (study_->isModified()) title.prepend("* ");
  setWindowTitle(title);
}

// Quit asks, in order: cancel the running job? save the unsaved work? Both outcomes may
// arrive later (a job that stops, a save that runs in a job), so the event is ignored and the
// window calls close() again once they are in; after Save or Discard, closeAfterSave_ skips
// the questions.
void MainWindow::closeEvent(QCloseEvent* e) {
  if (!closeAfterSave_ && options_.interactive) {
    if (job_ && QMessageBox::question(
                    this, tr("Quit"),
                    tr("\"%1\" is still running. Cancel it and quit?").arg(job_->title())) !=
                    QMessageBox::Yes) {
      e->ignore();
      return;
    }
    if (study_->isModified()) {
      // Save / Discard / Cancel, as for closing the study; Save writes in a job, so the window
      // closes itself once the files are written.
      e->ignore();
      if (job_) {  // the user agreed to cancel it; ask about the study once it has stopped
        // Close from the event loop, not from inside the finished handler of the job being
        // deleted.
        connect(job_, &BackgroundJob::finished, this,
                [this] { QTimer::singleShot(0, this, &QWidget::close); });
        job_->cancel();
        return;
      }
      whenStudyMayClose(
          tr("Quit"),
          [this] {
            closeAfterSave_ = true;
            QTimer::singleShot(0, this, &QWidget::close);
          },
          [] {});
      return;
    }
  }
  if (job_) {
    job_->cancel();
    job_->wait();
  }
  // The layout is saved only on a close that really happens.
  if (options_.useSettings) layouts_->saveUserLayout();
  e->accept();
}

// Files and folders dropped from a file manager arrive as URLs; anything else is refused.
void MainWindow::dragEnterEvent(QDragEnterEvent* e) {
  if (e->mimeData()->hasUrls()) e->acceptProposedAction();
}

// A plugin's drop handler (the DICOM database's import of folders) comes first; otherwise the
// first local file opens as a study.
void MainWindow::dropEvent(QDropEvent* e) {
  QStringList paths;
  for (const QUrl& url : e->mimeData()->urls())
    if (url.isLocalFile()) paths << url.toLocalFile();
  if (paths.isEmpty()) return;
  for (DropHandler* handler : dropHandlers_.all())
    if (handler->accepts && handler->accepts(paths)) {
      handler->handle(*ui_, paths);
      return;
    }
  openPath(paths.front());  // one load at a time
}

}  // namespace viren
