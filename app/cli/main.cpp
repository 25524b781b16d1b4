// viren-cli: runs VirEn's pipeline without a display. Sub-commands come from the module plugins.
#include <QCoreApplication>
#include <QGuiApplication>
#include <atomic>
#include <csignal>
#include <iostream>
#include <map>
#include <memory>
#include <string_view>

#include <vtkOutputWindow.h>

#include "ProgressPrinter.h"
#include "viren/core/Error.h"
#include "viren/core/ModuleInterface.h"
#include "viren/core/PluginManager.h"

using namespace viren;

namespace {
// The running command's Progress, for the signal handler; an atomic pointer because a
// handler may read nothing but lock-free atomics and volatile sig_atomic_t.
std::atomic<Progress*> g_progress{nullptr};
volatile std::sig_atomic_t g_signal = 0;

/// Async-signal-safe: sets the cancel flag (a lock-free atomic) of the running command, or
/// remembers the signal while none runs yet; a second signal kills at once.
extern "C" void onSignal(int sig) {
  g_signal = sig;
  if (Progress* p = g_progress.load()) p->cancel();
  // Restoring the default disposition makes a second Ctrl-C terminate at once, for a command
  // that does not reach its next cancel check.
  std::signal(sig, SIG_DFL);
}

void printHelp(const ModuleContext& ctx) {
  std::cout << "usage: viren-cli [--allow-external-data] COMMAND [ARGS...]\n"
               "       viren-cli COMMAND --help\n\ncommands:\n";
  // Sorted by name for the listing; "modules" is built in, not a plugin's command.
  std::map<std::string, const CliCommand*> sorted;
  for (auto* c : ctx.commands.all()) sorted[c->name()] = c;
  sorted.emplace("modules", nullptr);
  // Names padded to a 12-column field; a longer name still gets one space.
  for (const auto& [name, c] : sorted)
    std::cout << "  " << name << std::string(name.size() < 12 ? 12 - name.size() : 1, ' ')
              << (c ? c->summary() : "list the module plugins with their state and errors") << "\n";
}

// Every plugin found, failed ones included, so a user can see why a command is missing.
int listModules(const PluginManager& pm) {
  for (const auto& s : pm.plugins()) {
    std::cout << s->name.toStdString() << " " << s->version.toStdString() << "  "
              << pluginStateName(s->state).toStdString();
    if (!s->errorString.isEmpty()) std::cout << "  (" << s->errorString.toStdString() << ")";
    std::cout << "\n    " << s->libraryPath.toStdString() << "\n";
  }
  return kExitOk;
}
QtMessageHandler g_qtHandler = nullptr;
// QtGui's start without XDG_RUNTIME_DIR (a batch job, a container) says so on stderr, though
// nothing of the command needs that folder: that one line is dropped, every other message kept.
void filterQtMessages(QtMsgType type, const QMessageLogContext& context, const QString& text) {
  if (text.startsWith("QStandardPaths: XDG_RUNTIME_DIR not set")) return;
  if (g_qtHandler) g_qtHandler(type, context, text);
}

// The command (the first argument that is not the global --allow-external-data) lays out text.
bool needsGuiApplication(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (a == "--allow-external-data") continue;
    return a == "report";
  }
  return false;
}
}  // namespace

int main(int argc, char** argv) {
  // From the start: a signal during start-up is remembered and the command is not run.
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  // A QCoreApplication, not a QApplication: no display is needed, and the plugins' Qt code
  // (metadata, JSON, files) still works. The commands that lay out text (the report's PDF and
  // plots: QTextDocument, QPainter's fonts) get a QGuiApplication on Qt's offscreen platform,
  // which needs no display either.
  std::unique_ptr<QCoreApplication> application;
  if (needsGuiApplication(argc, argv)) {
    if (!qEnvironmentVariableIsSet("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
    g_qtHandler = qInstallMessageHandler(filterQtMessages);
    application = std::make_unique<QGuiApplication>(argc, argv);
  } else {
    application = std::make_unique<QCoreApplication>(argc, argv);
  }
  QCoreApplication::setApplicationName("viren-cli");
  QCoreApplication::setApplicationVersion(VIREN_VERSION);
  // VTK's errors and warnings go to stderr (never to stdout, which carries the CLI's JSON), so a
  // problem in a VTK filter or reader is seen instead of silenced.
  vtkOutputWindow::GetInstance()->SetDisplayModeToAlwaysStdErr();

  ModuleContext context;
  PluginManager plugins;
  plugins.setSearchPaths(PluginManager::defaultSearchPaths());
  // Only metadata is read here; which libraries are actually loaded depends on the command.
  plugins.discover();
  std::vector<std::string> args(argv + 1, argv + argc);
  // A global option, accepted anywhere on the line: detached data files outside the header's
  // folder may be read.
  const bool allowExternalData = std::erase(args, std::string("--allow-external-data")) > 0;
  // A command a plugin declares in its metadata needs only that plugin and its dependencies
  // (starting costs: the rendering plugin alone pulls in OpenGL, VTK rendering and FFmpeg).
  const PluginSpec* owner =
      args.empty() ? nullptr : plugins.pluginForCommand(QString::fromStdString(args[0]));
  if (owner)
    plugins.loadOnly(context, {owner->name});
  else
    plugins.loadAll(context);
  for (const QString& e : plugins.errors())
    std::cerr << "viren-cli: warning: module " << e.toStdString() << "\n";

  int rc = kExitOk;
  // No command at all is a usage error (exit code for bad input); asking for help is not.
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    printHelp(context);
    rc = args.empty() ? kExitBadInput : kExitOk;
  } else if (args[0] == "--version") {
    std::cout << "viren-cli " << VIREN_VERSION << "\n";
  } else if (args[0] == "modules") {
    rc = listModules(plugins);
  } else {
    const CliCommand* cmd = nullptr;
    // The last command registered under a name wins.
    for (auto* c : context.commands.all())
      if (c->name() == args[0]) cmd = c;
    if (!cmd) {
      std::cerr << "viren-cli: unknown command '" << args[0] << "' (see viren-cli --help)\n";
      rc = kExitBadInput;
    } else {
      const std::vector<std::string> rest(args.begin() + 1, args.end());
      if (!rest.empty() && (rest[0] == "--help" || rest[0] == "-h")) {
        std::cout << cmd->usage();
      } else {
        Progress progress;
        // Ctrl-C and SIGTERM cancel the command like a Cancel button: the work stops at its
        // next check and unwinds, so no temporary file of an output is left behind.
        g_progress.store(&progress);
        if (g_signal) progress.cancel();  // interrupted while starting
        CliContext ctx{std::cout, std::cerr, context, progress, args[0], allowExternalData};
        try {
          // Prints the command's progress on stderr while it runs (stdout carries its output), and
          // stops when it goes out of scope.
          ProgressPrinter printer(progress);
          rc = cmd->run(rest, ctx);
        } catch (const Error& e) {
          std::cerr << "viren-cli " << args[0] << ": error: " << e.what() << "\n";
          // 128 + signal number is the shell's convention for a process ended by a signal.
          rc = g_signal ? 128 + g_signal : kExitBadInput;
        } catch (const std::bad_alloc&) {
          // An input too large for memory: a problem of the input, not a bug of the program.
          std::cerr << "viren-cli " << args[0] << ": error: out of memory\n";
          rc = kExitBadInput;
        } catch (const std::exception& e) {
          std::cerr << "viren-cli " << args[0] << ": internal error: " << e.what() << "\n";
          rc = kExitInternal;
        }
        g_progress.store(nullptr);
      }
    }
  }
  // Before the libraries' code goes away: plugins stop in reverse order and their registered
  // objects are dropped while their code is still loaded.
  plugins.shutdown(context);
  return rc;
}
