/// \file EndoscopicFullScreen.cpp
/// The endoscopic view full screen: the pane hands its EndoscopicView to a frameless window that
/// covers one screen and takes it back, into the same place of its layout, when the reader
/// leaves (F11 again, Esc, or the window closed). Only the view moves, so the docks and the
/// main window's layout stay exactly as they were.
///
/// The view is a QOpenGLWidget: moved into another top-level window it gets a new OpenGL context
/// (Qt destroys the old one and calls initializeGL again, which QVTKOpenGLNativeWidget answers by
/// setting VTK's render window up anew), so the first frame after a move is a full render; the
/// GUI tests check that frames are drawn after entering and after leaving.
#include <QCloseEvent>
#include <QGuiApplication>
#include <QInputDialog>
#include <QKeyEvent>
#include <QMessageBox>
#include <QScreen>
#include <QVBoxLayout>
#include <QWindow>

#include "EndoscopicPane.h"
#include "EndoscopicView.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

namespace {

/// The frameless full-screen window: Esc (from the view, which has the focus) and closing it
/// both ask the pane to take the view back.
class FullScreenWindow : public QWidget {
 public:
  FullScreenWindow(QWidget* parent, std::function<void()> leave)
      : QWidget(parent, Qt::Window | Qt::FramelessWindowHint), leave_(std::move(leave)) {
    setObjectName("EndoscopicFullScreen");
    setWindowTitle(tr("Endoscopic view"));
    // The workstation's application-wide Esc ("back to navigate", app/workstation/Shortcuts.h)
    // leaves this window's Esc alone.
    setProperty("viren.keepsEscape", true);
    setStyleSheet("background: black;");
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
  }

  /// Esc from the view (it has the focus and passes unhandled keys on to its base class, which
  /// does not propagate them reliably): filtered on the view itself.
  bool eventFilter(QObject* watched, QEvent* event) override {
    if (event->type() == QEvent::KeyPress &&
        static_cast<QKeyEvent*>(event)->key() == Qt::Key_Escape &&
        static_cast<QKeyEvent*>(event)->modifiers() == Qt::NoModifier) {
      // After the event: leaving reparents the widget that is handling it.
      QMetaObject::invokeMethod(
          this, [this] { leave_(); }, Qt::QueuedConnection);
      return true;
    }
    return QWidget::eventFilter(watched, event);
  }

 protected:
  void closeEvent(QCloseEvent* e) override {
    e->ignore();  // the pane takes the view back and then deletes the window
    QMetaObject::invokeMethod(
        this, [this] { leave_(); }, Qt::QueuedConnection);
  }

 private:
  std::function<void()> leave_;
};

void place(QWidget* window, QScreen* screen) {
  window->winId();  // the native window, so that it can be put on `screen`
  if (QWindow* handle = window->windowHandle()) handle->setScreen(screen);
  window->setGeometry(screen->geometry());
}

}  // namespace

void EndoscopicPane::enterFullScreen(QScreen* screen) {
  if (!screen) screen = window()->screen();
  if (!screen) screen = QGuiApplication::primaryScreen();
  if (!screen) return;  // no screen at all (a headless platform without one)
  if (fullScreen_) {
    // Another screen: the window moves, the view stays in it.
    fullScreen_->showNormal();
    place(fullScreen_, screen);
    fullScreen_->showFullScreen();
    return;
  }
  auto* layout = qobject_cast<QVBoxLayout*>(this->layout());
  viewIndex_ = layout ? layout->indexOf(view_) : -1;
  auto* w = new FullScreenWindow(this, [this] { leaveFullScreen(); });
  fullScreen_ = w;
  w->layout()->addWidget(view_);  // reparents the view into the window
  view_->installEventFilter(w);
  view_->setFullScreenMode(true);
  place(w, screen);
  // The screen unplugged while the view is on it: back into the pane (Qt would move the window
  // to another screen, not full size there).
  connect(qApp, &QGuiApplication::screenRemoved, w, [this, w](QScreen* gone) {
    if (w->screen() == gone) leaveFullScreen();
  });
  w->showFullScreen();
  w->raise();
  w->activateWindow();
  view_->setFocus(Qt::OtherFocusReason);
}

void EndoscopicPane::leaveFullScreen() {
  if (!fullScreen_) return;
  QWidget* w = fullScreen_;
  fullScreen_ = nullptr;
  view_->removeEventFilter(w);
  view_->setFullScreenMode(false);
  auto* layout = qobject_cast<QVBoxLayout*>(this->layout());
  if (layout)
    layout->insertWidget(viewIndex_, view_, 1);  // where it was, with its stretch
  else
    view_->setParent(this);
  view_->show();
  w->hide();
  w->deleteLater();
  window()->activateWindow();
  view_->setFocus(Qt::OtherFocusReason);
}

namespace {

/// "1: HDMI-1, 1920 x 1080 at 0, 0 (the main window's)".
QString screenLabel(const QScreen* screen, int index, const QScreen* current) {
  const QRect g = screen->geometry();
  QString text = QCoreApplication::translate("EndoscopicPane", "%1: %2, %3 x %4 at %5, %6")
                     .arg(index + 1)
                     .arg(screen->name())
                     .arg(g.width())
                     .arg(g.height())
                     .arg(g.x())
                     .arg(g.y());
  if (screen == current)
    text += QCoreApplication::translate("EndoscopicPane", " (the main window's)");
  return text;
}

}  // namespace

void registerFullScreenActions(UiContext& ui, const std::string& name,
                               std::function<EndoscopicPane*()> pane) {
  auto missing = [](UiContext& c) {
    if (c.interactive)
      QMessageBox::warning(
          c.mainWindow, QCoreApplication::translate("EndoscopicPane", "Full screen"),
          QCoreApplication::translate("EndoscopicPane", "There is no endoscopic view to show."));
  };
  ui.actions.add(
      name,
      std::make_unique<ActionEntry>(ActionEntry{
          "View", QCoreApplication::translate("EndoscopicPane", "Endoscopic view full screen"),
          QKeySequence(Qt::Key_F11), [pane, missing](UiContext& c) {
            EndoscopicPane* p = pane();
            if (!p) return missing(c);
            if (p->isViewFullScreen())
              p->leaveFullScreen();
            else
              p->enterFullScreen(c.mainWindow ? c.mainWindow->screen() : nullptr);
          }}));
  ui.actions.add(
      name,
      std::make_unique<ActionEntry>(ActionEntry{
          "View",
          QCoreApplication::translate("EndoscopicPane", "Endoscopic view full screen on screen..."),
          QKeySequence(), [pane, missing](UiContext& c) {
            EndoscopicPane* p = pane();
            if (!p) return missing(c);
            const QList<QScreen*> screens = QGuiApplication::screens();
            const QScreen* current = c.mainWindow ? c.mainWindow->screen() : nullptr;
            if (p->isViewFullScreen() && p->fullScreenWindow())
              current = p->fullScreenWindow()->screen();
            QStringList items;
            int at = 0;
            for (int i = 0; i < screens.size(); ++i) {
              items << screenLabel(screens[i], i, current);
              if (screens[i] == current) at = i;
            }
            if (items.isEmpty()) return missing(c);
            bool ok = false;
            const QString chosen = QInputDialog::getItem(
                c.mainWindow, QCoreApplication::translate("EndoscopicPane", "Full screen"),
                QCoreApplication::translate("EndoscopicPane",
                                            "Show the endoscopic view full screen on:"),
                items, at, false, &ok);
            if (!ok) return;
            const int index = static_cast<int>(items.indexOf(chosen));
            // The list is the one shown: a screen unplugged meanwhile is no longer in screens().
            if (index >= 0 && QGuiApplication::screens().contains(screens[index]))
              p->enterFullScreen(screens[index]);
          }}));
}

}  // namespace viren
