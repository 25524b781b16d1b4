#include "viren/core/PluginManager.h"

#include <QCoreApplication>
#include <QDir>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonParseError>
#include <QLibrary>
#include <QPluginLoader>
#include <QRegularExpression>
#include <QSet>
#include <functional>

#include "viren/core/ModuleInterface.h"

namespace viren {

QString pluginStateName(PluginState s) {
  switch (s) {
    case PluginState::Discovered:
      return "discovered";
    case PluginState::Resolved:
      return "resolved";
    case PluginState::Loaded:
      return "loaded";
    case PluginState::Running:
      return "running";
    case PluginState::Stopped:
      return "stopped";
    case PluginState::Error:
      return "error";
  }
  return "unknown";
}

// Numeric, component by component ("1.10" > "1.9", which a string compare gets wrong);
// missing components count as 0, so "1.2" == "1.2.0".
int compareVersions(const QString& a, const QString& b) {
  const QStringList pa = a.split('.'), pb = b.split('.');
  for (int i = 0; i < std::max(pa.size(), pb.size()); ++i) {
    const int va = i < pa.size() ? pa[i].toInt() : 0;
    const int vb = i < pb.size() ? pb[i].toInt() : 0;
    if (va != vb) return va < vb ? -1 : 1;
  }
  return 0;
}

namespace {
// Up to four dotted numeric components; anything else (suffixes like "-beta") is rejected
// up front, because compareVersions would silently read it as 0.
bool validVersion(const QString& v) {
  static const QRegularExpression re(QStringLiteral("^\\d+(\\.\\d+){0,3}$"));
  return re.match(v).hasMatch();
}

/// Fills spec from the "MetaData" object; sets state Error with a message when invalid.
void parseMetaData(PluginSpec& spec, const QJsonObject& md) {
  auto fail = [&](const QString& why) {
    spec.state = PluginState::Error;
    spec.errorString = why;
  };
  spec.name = md.value("Name").toString();
  spec.version = md.value("Version").toString();
  // Without a CompatVersion a plugin is compatible only with its own version.
  spec.compatVersion = md.value("CompatVersion").toString(spec.version);
  spec.description = md.value("Description").toString();
  spec.vendor = md.value("Vendor").toString();
  // Command line subcommands the plugin provides (see pluginForCommand): known from the
  // metadata alone, so the CLI can find the plugin without loading every library.
  for (const auto& c : md.value("Commands").toArray()) spec.commands << c.toString();
  // The first problem found is the one reported; the spec keeps what was parsed so far, so the
  // Modules dialog can still show it.
  if (spec.name.isEmpty()) return fail("metadata has no \"Name\"");
  if (!validVersion(spec.version))
    return fail(QString("metadata \"Version\" '%1' is not a dotted version").arg(spec.version));
  if (!validVersion(spec.compatVersion))
    return fail(
        QString("metadata \"CompatVersion\" '%1' is not a dotted version").arg(spec.compatVersion));
  const QJsonValue deps = md.value("Dependencies");
  if (!deps.isUndefined() && !deps.isArray()) return fail("\"Dependencies\" must be an array");
  for (const QJsonValue& d : deps.toArray()) {
    PluginDependency dep;
    // A dependency is either "Name" or {"Name": ..., "Version": ...} (a minimum version).
    if (d.isString()) {
      dep.name = d.toString();
    } else if (d.isObject()) {
      dep.name = d.toObject().value("Name").toString();
      dep.version = d.toObject().value("Version").toString();
    }
    if (dep.name.isEmpty()) return fail("a dependency has no name");
    if (!dep.version.isEmpty() && !validVersion(dep.version))
      return fail(QString("dependency %1 has an invalid version '%2'").arg(dep.name, dep.version));
    spec.dependencies.push_back(dep);
  }
}
}  // namespace

PluginManager::PluginManager(QObject* parent) : QObject(parent) {}
PluginManager::~PluginManager() = default;

// VIREN_PLUGIN_PATH first (colon-separated, for development and tests), then the folders
// relative to the executable for a build tree, a /usr/local and a Debian multiarch install.
// Relative to the binary, not to the current directory, so the install is relocatable.
QStringList PluginManager::defaultSearchPaths() {
  QStringList paths;
  const QByteArray env = qgetenv("VIREN_PLUGIN_PATH");
  if (!env.isEmpty())
    for (const QString& p : QString::fromLocal8Bit(env).split(':', Qt::SkipEmptyParts)) paths << p;
  const QString bin = QCoreApplication::applicationDirPath();
  for (const QString& rel : {QStringLiteral("../plugins"), QStringLiteral("../lib/viren/plugins"),
                             QStringLiteral("../lib/x86_64-linux-gnu/viren/plugins")}) {
    const QString p = QDir::cleanPath(bin + "/" + rel);
    if (QDir(p).exists() && !paths.contains(p)) paths << p;
  }
  return paths;
}

// Only reads each library's embedded metadata; no plugin code runs until loadOnly, so a
// broken or incompatible plugin can be listed with its error instead of crashing the start.
void PluginManager::discover() {
  for (const QString& dirPath : searchPaths_) {
    QDir dir(dirPath);
    // Sorted by name, so which of two same-named plugins wins is reproducible.
    const QStringList files = dir.entryList(QDir::Files, QDir::Name);
    for (const QString& f : files) {
      const QString path = dir.absoluteFilePath(f);
      if (!QLibrary::isLibrary(path)) continue;
      QPluginLoader loader(path);
      const QJsonObject meta = loader.metaData();  // reads the embedded JSON, loads nothing
      if (meta.isEmpty()) continue;                // not a Qt plugin
      addSpec(meta, path);
    }
  }
}

// Every library found is kept as a spec, valid or not; an invalid one gets state Error and a
// reason, which is what errors() and the Modules dialog report.
PluginSpec& PluginManager::addSpec(const QJsonObject& pluginMetaData, const QString& libraryPath) {
  auto spec = std::make_unique<PluginSpec>();
  spec->libraryPath = libraryPath;
  spec->iid = pluginMetaData.value("IID").toString();
  const QString base = QStringLiteral(VIREN_MODULE_IID_BASE);
  parseMetaData(*spec, pluginMetaData.value("MetaData").toObject());
  if (spec->state != PluginState::Error) {
    // The IID carries the module interface version after the base: a plugin built against
    // another interface version would call virtual functions that do not match, so it is
    // refused with both versions named rather than loaded.
    if (!spec->iid.startsWith(base + "/")) {
      spec->state = PluginState::Error;
      spec->errorString = QString("not a VirEn module (interface '%1')").arg(spec->iid);
    } else if (spec->iid != QStringLiteral(VIREN_MODULE_IID)) {
      spec->state = PluginState::Error;
      spec->errorString = QString("built for module interface %1, this VirEn provides %2")
                              .arg(spec->iid.mid(base.size() + 1),
                                   QStringLiteral(VIREN_MODULE_IID).mid(base.size() + 1));
    }
  }
  // An unnamed (broken) plugin still needs a name to be listed under.
  if (spec->name.isEmpty()) spec->name = QFileInfo(libraryPath).baseName();
  // First found wins; search path order is the precedence (VIREN_PLUGIN_PATH first).
  for (const auto& s : specs_)
    if (s->name == spec->name && s->state != PluginState::Error) {
      spec->state = PluginState::Error;
      spec->errorString =
          QString("another plugin named %1 was found first (%2)").arg(spec->name, s->libraryPath);
    }
  // A broken library found first must not hide a valid one of the same name found later:
  // plugin(name) returns the first spec of a name, so the valid one goes before the broken one.
  if (spec->state != PluginState::Error) {
    for (auto it = specs_.begin(); it != specs_.end(); ++it)
      if ((*it)->name == spec->name) return **specs_.insert(it, std::move(spec));
  }
  specs_.push_back(std::move(spec));
  return *specs_.back();
}

// For metadata that does not come from a library (tests, static registration): wraps it as
// QPluginLoader would present it, with this build's IID.
PluginSpec& PluginManager::addSpecFromJson(const QByteArray& json, const QString& libraryPath) {
  QJsonParseError err;
  const QJsonDocument doc = QJsonDocument::fromJson(json, &err);
  if (err.error != QJsonParseError::NoError || !doc.isObject()) {
    auto spec = std::make_unique<PluginSpec>();
    spec->libraryPath = libraryPath;
    spec->name = QFileInfo(libraryPath).baseName();
    spec->state = PluginState::Error;
    spec->errorString = err.error != QJsonParseError::NoError
                            ? QString("broken JSON metadata at offset %1: %2")
                                  .arg(err.offset)
                                  .arg(err.errorString())
                            : QString("JSON metadata is not an object");
    specs_.push_back(std::move(spec));
    return *specs_.back();
  }
  QJsonObject wrapper;
  wrapper["IID"] = QStringLiteral(VIREN_MODULE_IID);
  wrapper["MetaData"] = doc.object();
  return addSpec(wrapper, libraryPath);
}

const PluginSpec* PluginManager::plugin(const QString& name) const {
  for (const auto& s : specs_)
    if (s->name == name) return s.get();
  return nullptr;
}

QStringList PluginManager::errors() const {
  QStringList out;
  for (const auto& s : specs_)
    if (s->state == PluginState::Error) out << s->name + ": " + s->errorString;
  return out;
}

// Two passes: first every direct dependency must exist (and not be in error) with a
// compatible version; then a depth-first walk orders the survivors so that each plugin comes
// after its dependencies, marking cycles and plugins whose dependencies failed.
void PluginManager::resolve() {
  QHash<QString, PluginSpec*> byName;
  // Only plugins without an error can satisfy a dependency.
  for (const auto& s : specs_)
    if (s->state != PluginState::Error && !byName.contains(s->name)) byName[s->name] = s.get();

  // Missing dependencies and version mismatches.
  for (const auto& s : specs_) {
    if (s->state == PluginState::Error) continue;
    for (const auto& d : s->dependencies) {
      const PluginSpec* dep = byName.value(d.name, nullptr);
      if (!dep) {
        const PluginSpec* broken = plugin(d.name);
        s->state = PluginState::Error;
        s->errorString = broken
                             ? QString("dependency %1 failed: %2").arg(d.name, broken->errorString)
                             : QString("missing dependency: %1 %2").arg(d.name, d.version);
        break;
      }
      // Compatible when the required version lies within [compatVersion, version] of the
      // dependency, the Qt Creator convention.
      if (!d.version.isEmpty() && (compareVersions(dep->version, d.version) < 0 ||
                                   compareVersions(dep->compatVersion, d.version) > 0)) {
        s->state = PluginState::Error;
        s->errorString = QString("needs %1 version %2, found %3 (compatible back to %4)")
                             .arg(d.name, d.version, dep->version, dep->compatVersion);
        break;
      }
    }
  }

  // Depth-first topological order; cycles are reported with their path.
  enum Mark { None, Visiting, Done };
  QHash<PluginSpec*, Mark> mark;
  QStringList stack;
  loadOrder_.clear();
  std::function<bool(PluginSpec*)> visit = [&](PluginSpec* s) -> bool {
    if (s->state == PluginState::Error) return false;
    if (mark[s] == Done) return true;
    // Back edge: everything on the stack from the first visit of `s` is part of the cycle, and
    // each member gets the whole cycle in its error text.
    if (mark[s] == Visiting) {
      const int from = stack.indexOf(s->name);
      QStringList cycle = stack.mid(from);
      cycle << s->name;
      for (const QString& n : stack.mid(from)) {
        PluginSpec* c = byName.value(n);
        c->state = PluginState::Error;
        c->errorString = "circular dependency: " + cycle.join(" -> ");
      }
      return false;
    }
    mark[s] = Visiting;
    stack << s->name;
    bool ok = true;
    for (const auto& d : s->dependencies) {
      PluginSpec* dep = byName.value(d.name);
      if (!visit(dep)) {
        if (s->state != PluginState::Error) {
          s->state = PluginState::Error;
          s->errorString = QString("dependency %1 failed: %2").arg(d.name, dep->errorString);
        }
        ok = false;
        break;
      }
    }
    stack.removeLast();
    mark[s] = Done;
    if (ok && s->state != PluginState::Error) {
      s->state = PluginState::Resolved;
      loadOrder_ << s->name;
    }
    return ok && s->state != PluginState::Error;
  };
  // Visited in discovery order, so the load order is stable between runs.
  for (const auto& s : specs_) visit(s.get());
}

void PluginManager::loadAll(ModuleContext& context) { loadOnly(context, {}); }

// Lets the CLI load only the plugin that provides a subcommand (and its dependencies).
const PluginSpec* PluginManager::pluginForCommand(const QString& command) const {
  for (const auto& s : specs_)
    if (s->state != PluginState::Error && s->commands.contains(command)) return s.get();
  return nullptr;
}

// Loads the resolved plugins in dependency order and calls initialize on each, then, once
// all are in, extensionsInitialized (where a plugin may use what later plugins registered).
// loadOrder_ is rebuilt to hold only the plugins that are really running.
void PluginManager::loadOnly(ModuleContext& context, const QStringList& names) {
  resolve();
  // The closure of the names under dependencies (all plugins when no names are given).
  QSet<QString> wanted;
  std::function<void(const QString&)> want = [&](const QString& n) {
    if (wanted.contains(n)) return;
    wanted.insert(n);
    if (const PluginSpec* s = plugin(n))
      for (const auto& d : s->dependencies) want(d.name);
  };
  for (const QString& n : names) want(n);
  const QStringList order = loadOrder_;
  loadOrder_.clear();
  for (const QString& name : order) {
    if (!names.isEmpty() && !wanted.contains(name)) continue;
    PluginSpec* s = const_cast<PluginSpec*>(plugin(name));
    // A dependency may have failed while loading.
    for (const auto& d : s->dependencies) {
      const PluginSpec* dep = plugin(d.name);
      if (!dep || dep->state != PluginState::Running) {
        s->state = PluginState::Error;
        s->errorString = QString("dependency %1 failed: %2")
                             .arg(d.name, dep ? dep->errorString : QString("not loaded"));
        break;
      }
    }
    if (s->state == PluginState::Error) continue;
    if (s->libraryPath.isEmpty()) {
      s->state = PluginState::Error;
      s->errorString = "no library to load";
      continue;
    }
    QPluginLoader loader(s->libraryPath);
    // The QPluginLoader goes out of scope, but the library stays loaded: Qt keeps plugin
    // instances alive until the application ends, and instanceObject points into it.
    QObject* obj = loader.instance();
    if (!obj) {
      s->state = PluginState::Error;
      s->errorString = "cannot load library: " + loader.errorString();
      continue;
    }
    auto* module = qobject_cast<ModuleInterface*>(obj);
    if (!module) {
      s->state = PluginState::Error;
      s->errorString = "library does not implement " + QStringLiteral(VIREN_MODULE_IID);
      continue;
    }
    s->instanceObject = obj;
    s->instance = module;
    s->state = PluginState::Loaded;
    try {
      module->initialize(context, s->name.toStdString());
      s->state = PluginState::Running;
      loadOrder_ << s->name;
    } catch (const std::exception& e) {
      // A plugin that threw half-way may have registered some readers or actions; remove them so
      // no half-initialised plugin's code can be reached.
      context.removeOwnedBy(s->name.toStdString());
      s->state = PluginState::Error;
      s->errorString = QString("initialize failed: %1").arg(QString::fromUtf8(e.what()));
    }
  }
  for (const QString& name : loadOrder_) {
    PluginSpec* s = const_cast<PluginSpec*>(plugin(name));
    try {
      s->instance->extensionsInitialized(context);
    } catch (const std::exception& e) {
      context.removeOwnedBy(s->name.toStdString());
      s->state = PluginState::Error;
      s->errorString = QString("extensionsInitialized failed: %1").arg(e.what());
    }
  }
  // A plugin whose extensionsInitialized failed leaves the load order (the workstation would
  // otherwise call its initializeUi, its registrations already gone), and so does every plugin
  // that depends on it; the order is topological, so one pass sees dependencies first.
  QStringList running;
  for (const QString& name : loadOrder_) {
    PluginSpec* s = const_cast<PluginSpec*>(plugin(name));
    for (const auto& d : s->dependencies) {
      const PluginSpec* dep = plugin(d.name);
      if (s->state == PluginState::Running && (!dep || dep->state != PluginState::Running)) {
        context.removeOwnedBy(s->name.toStdString());
        s->state = PluginState::Error;
        s->errorString = QString("dependency %1 failed: %2")
                             .arg(d.name, dep ? dep->errorString : QString("not loaded"));
      }
    }
    if (s->state == PluginState::Running) running << name;
  }
  loadOrder_ = running;
}

// Reverse load order: a plugin stops before the plugins it depends on.
void PluginManager::shutdown(ModuleContext& context) {
  for (auto it = loadOrder_.rbegin(); it != loadOrder_.rend(); ++it) {
    PluginSpec* s = const_cast<PluginSpec*>(plugin(*it));
    if (!s || !s->instance) continue;
    if (s->state == PluginState::Running) {
      try {
        s->instance->aboutToShutdown();
      } catch (...) {
        // A plugin failing during shutdown must not stop the others from shutting down.
      }
      s->state = PluginState::Stopped;
    }
    // Registered objects' code lives in the plugin library: drop them before it goes.
    context.removeOwnedBy(s->name.toStdString());
  }
  loadOrder_.clear();
}

}  // namespace viren
