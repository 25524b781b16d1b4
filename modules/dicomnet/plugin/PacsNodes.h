#pragma once
/// \file PacsNodes.h
/// The PACS nodes the workstation knows and its own application entity, as the PACS Nodes
/// dialog edits them and QSettings keeps them (group "dicomnet"): validation of AE titles, hosts
/// and ports, and the settings round trip. QtCore only (headless tests).

#include <QSettings>
#include <QString>
#include <vector>

#include "viren/dicomnet/Dimse.h"

namespace viren::dicomnet {

/// One configured node: where it is and how the workstation retrieves from it.
struct NodeConfig {
  PacsNode node;
  bool useMove = false;  ///< retrieve by C-MOVE to LocalAe (else C-GET, no incoming port)
};

/// Everything the dialog edits.
struct NodeSettings {
  LocalAe local;
  std::vector<NodeConfig> nodes;
};

/// Empty when `aet` is a valid AE title (1 to 16 characters of the DICOM default repertoire
/// without backslash and control characters, not only spaces), else why not.
QString validateAeTitle(const QString& aet);
/// Empty when the port is 1..65535, else why not.
QString validatePort(int port);
/// Empty when `node` may be saved: a name, a valid called AE title, a host, a valid port, and
/// its name unique among `all` (which may contain `node` itself at `index`).
QString validateNode(const NodeConfig& node, const std::vector<NodeConfig>& all, int index);
/// Empty when the local AE and every node are valid, else the first problem ("Node 2: ...").
QString validateSettings(const NodeSettings& settings);

/// Reads the group "dicomnet" of `settings` (defaults where absent; invalid entries dropped).
NodeSettings loadNodeSettings(QSettings& settings);
/// Writes them to the group "dicomnet" (replacing what was there) and syncs; false with `why`
/// when QSettings could not write (a read-only file).
bool saveNodeSettings(QSettings& settings, const NodeSettings& nodes, QString* why = nullptr);

/// The workstation's node list: read from the user's settings on first use and written back on
/// every change when settings are allowed, else kept in memory only (`viren --no-settings`,
/// `--screenshot` and tests).
class NodeStore {
 public:
  explicit NodeStore(bool useSettings) : useSettings_(useSettings) {}
  /// Whether changes go to QSettings (decided before first use; the launcher knows it late).
  void setUseSettings(bool use) { useSettings_ = use; }
  const NodeSettings& get();
  /// Replaces the settings (already validated); false with `why` when they could not be
  /// written (they are kept in memory all the same).
  bool set(const NodeSettings& settings, QString* why = nullptr);
  /// The node called `name`, or null.
  const NodeConfig* find(const QString& name);

 private:
  bool useSettings_;
  bool loaded_ = false;
  NodeSettings settings_;
};

}  // namespace viren::dicomnet
