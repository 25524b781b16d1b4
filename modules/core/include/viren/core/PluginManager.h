#pragma once
/// \file PluginManager.h
/// Finds module plugins, reads their JSON metadata before loading, orders them by dependencies,
/// loads and initializes them, and keeps a state and an error string for each.

#include <QJsonObject>
#include <QObject>
#include <QString>
#include <QStringList>
#include <memory>
#include <vector>

namespace viren {

class ModuleContext;
class ModuleInterface;

struct PluginDependency {
  QString name;
  QString version;  ///< version required; empty means any
};

enum class PluginState {
  Discovered,  ///< metadata read
  Resolved,    ///< dependencies found and ordered
  Loaded,      ///< library loaded, instance created
  Running,     ///< initialize() succeeded
  Stopped,     ///< aboutToShutdown() done
  Error        ///< see errorString
};
QString pluginStateName(PluginState s);

struct PluginSpec {
  QString name;
  QString version;
  QString compatVersion;  ///< oldest version this one is compatible with
  QString description;
  QString vendor;
  QString libraryPath;  ///< empty for specs added from JSON without a library
  QString iid;
  std::vector<PluginDependency> dependencies;
  /// CLI commands the plugin registers, from its metadata's "Commands" (optional): viren-cli
  /// then loads only that plugin and its dependencies for one of them.
  QStringList commands;
  PluginState state = PluginState::Discovered;
  QString errorString;
  QObject* instanceObject = nullptr;
  ModuleInterface* instance = nullptr;
};

/// Compares dotted versions ("1.10" > "1.9"); returns <0, 0, >0.
int compareVersions(const QString& a, const QString& b);

class PluginManager : public QObject {
  Q_OBJECT
 public:
  explicit PluginManager(QObject* parent = nullptr);
  ~PluginManager() override;

  /// Folders searched by discover(), in order. The first plugin of a name wins.
  void setSearchPaths(const QStringList& paths) { searchPaths_ = paths; }
  const QStringList& searchPaths() const { return searchPaths_; }
  /// Default folders: $VIREN_PLUGIN_PATH, <bin>/../plugins (build tree),
  /// <bin>/../lib/viren/plugins (install).
  static QStringList defaultSearchPaths();

  /// Scans the search paths for libraries and reads their metadata (no loading).
  void discover();
  /// Adds a spec from a plugin's metadata object ({"IID":..., "MetaData":{...}}).
  PluginSpec& addSpec(const QJsonObject& pluginMetaData, const QString& libraryPath);
  /// Adds a spec from raw JSON text of the "MetaData" object (tests, side-car files).
  PluginSpec& addSpecFromJson(const QByteArray& json, const QString& libraryPath);

  /// Resolves dependencies, loads and initializes every plugin in dependency order. Plugins that
  /// fail (and those depending on them) get state Error with a message; the rest run.
  void loadAll(ModuleContext& context);
  /// The same for the named plugins and their dependencies only (the others stay unloaded).
  void loadOnly(ModuleContext& context, const QStringList& names);
  /// The plugin whose metadata declares CLI command `command`, or null.
  const PluginSpec* pluginForCommand(const QString& command) const;
  /// Calls aboutToShutdown() in reverse order, removes their registrations and unloads.
  void shutdown(ModuleContext& context);

  const std::vector<std::unique_ptr<PluginSpec>>& plugins() const { return specs_; }
  const PluginSpec* plugin(const QString& name) const;
  /// Names in the order they were initialized (dependencies first).
  const QStringList& loadOrder() const { return loadOrder_; }
  /// One line per plugin with an error, for logs.
  QStringList errors() const;

 private:
  void resolve();
  std::vector<std::unique_ptr<PluginSpec>> specs_;
  QStringList searchPaths_;
  QStringList loadOrder_;
};

}  // namespace viren
