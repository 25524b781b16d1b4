#pragma once
/// \file Launcher.h
/// The workstation's command line: `viren [FILE_OR_DICOM_DIR_OR_SESSION] [--crosshair X,Y,Z]
/// [--layout NAME] [--screenshot OUT.png] [--size WxH] [--no-settings] [--recover] [--db FILE]`,
/// plus one `--<option> FILE` per item loader the plugins registered (`--labelmap MASK` from
/// the segmentation plugin, `--path PATH.json` from the pathfinding plugin). It offers the unsaved
/// work of a run that ended without saving (an interactive start; --recover takes the newest
/// without asking, also with --no-settings or --screenshot), opens the study (a `.viren`
/// session as a session, with --layout applied over its saved layout), loads the items in the
/// loaders' order, and for --screenshot grabs the window once every job has finished and exits.

#include <QCommandLineParser>
#include <QSize>
#include <QString>
#include <QStringList>
#include <functional>
#include <vector>

namespace viren {

class MainWindow;
struct ItemLoader;

class Launcher {
 public:
  explicit Launcher(MainWindow& window);
  /// Parses the arguments (exits on --help/--version as Qt does). Returns false, with the reason
  /// on stderr, for an argument that does not parse (exit code 2).
  bool parse(const QStringList& arguments);
  bool screenshot() const { return parser_.isSet(screenshot_); }
  bool useSettings() const { return !screenshot() && !parser_.isSet(noSettings_); }
  /// Applies --layout and --size, shows the window and starts loading; returns the exit code
  /// to use if it must stop now (unknown layout), else -1.
  int start();
  /// The exit code once the event loop ended (0, or 1/2 set by a failure on the way).
  int exitCode() const { return rc_; }

 private:
  void openStudy();
  /// Opens the positional argument (if any), then `then`.
  void openPositional(std::function<void()> then);
  /// --layout and --size again once a session restored its own layout and window geometry.
  void reapplyLayout();
  /// Loads the item options in order from `next`, then calls `finished`.
  void loadItems(std::size_t next, std::function<void()> finished);
  bool applyCrosshair();
  void fail(int code);
  /// Waits for background work, lets the layout settle, grabs the window and exits.
  void grabAndQuit();

  MainWindow& w_;
  QCommandLineParser parser_;
  QCommandLineOption screenshot_{
      "screenshot", "Open PATH, render the default layout, write OUT.png, exit.", "OUT.png"};
  QCommandLineOption size_{"size", "Window size for --screenshot (default 1400x900).", "WxH",
                           "1400x900"};
  QCommandLineOption layout_{"layout", "Layout preset to apply (default: Slices).", "NAME"};
  QCommandLineOption noSettings_{"no-settings", "Do not restore or save the user's layout."};
  QCommandLineOption crosshair_{"crosshair", "Crosshair position in world LPS mm.", "X,Y,Z"};
  QCommandLineOption recover_{"recover",
                              "Recover the newest unsaved work of a run that ended without saving "
                              "(from the recovery folder; VIREN_RECOVERY_DIR overrides it) "
                              "without asking."};
  QCommandLineOption db_{"db",
                         "The local study database of the DICOM browser (default: studies.sqlite "
                         "in the user's data folder).",
                         "FILE"};
  /// The plugins' item loaders with their options, in load order.
  std::vector<std::pair<const ItemLoader*, QCommandLineOption>> items_;
  QSize screenshotSize_;
  int rc_ = 0;
};

}  // namespace viren
