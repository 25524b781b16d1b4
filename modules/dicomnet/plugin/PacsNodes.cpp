#include "PacsNodes.h"

namespace viren::dicomnet {

namespace {
constexpr const char* kGroup = "dicomnet";
}

QString validateAeTitle(const QString& aet) {
  if (aet.isEmpty()) return QStringLiteral("the AE title is empty");
  if (aet.size() > 16)
    return QStringLiteral("the AE title \"%1\" is longer than 16 characters").arg(aet);
  for (const QChar c : aet) {
    const ushort u = c.unicode();
    if (u < 0x20 || u > 0x7E || c == '\\')
      return QStringLiteral("the AE title \"%1\" has a character DICOM does not allow (%2)")
          .arg(aet, u < 0x20 ? QStringLiteral("a control character") : QString(c));
  }
  if (aet.trimmed().isEmpty()) return QStringLiteral("the AE title is only spaces");
  return {};
}

QString validatePort(int port) {
  if (port < 1 || port > 65535) return QStringLiteral("port %1 is not in 1..65535").arg(port);
  return {};
}

QString validateNode(const NodeConfig& n, const std::vector<NodeConfig>& all, int index) {
  const QString name = QString::fromStdString(n.node.name).trimmed();
  if (name.isEmpty()) return QStringLiteral("the node has no name");
  if (QString e = validateAeTitle(QString::fromStdString(n.node.calledAet)); !e.isEmpty()) return e;
  if (QString::fromStdString(n.node.host).trimmed().isEmpty())
    return QStringLiteral("the host is empty");
  if (QString::fromStdString(n.node.host).contains(' '))
    return QStringLiteral("the host \"%1\" contains a space")
        .arg(QString::fromStdString(n.node.host));
  if (QString e = validatePort(n.node.port); !e.isEmpty()) return e;
  for (int i = 0; i < static_cast<int>(all.size()); ++i)
    if (i != index && QString::fromStdString(all[i].node.name).trimmed() == name)
      return QStringLiteral("another node is called \"%1\"").arg(name);
  return {};
}

QString validateSettings(const NodeSettings& s) {
  if (QString e = validateAeTitle(QString::fromStdString(s.local.aet)); !e.isEmpty())
    return QStringLiteral("Workstation: %1").arg(e);
  if (QString e = validatePort(s.local.port); !e.isEmpty())
    return QStringLiteral("Workstation: incoming %1").arg(e);
  for (int i = 0; i < static_cast<int>(s.nodes.size()); ++i)
    if (QString e = validateNode(s.nodes[i], s.nodes, i); !e.isEmpty())
      return QStringLiteral("Node %1 (%2): %3")
          .arg(i + 1)
          .arg(QString::fromStdString(s.nodes[i].node.name), e);
  return {};
}

NodeSettings loadNodeSettings(QSettings& settings) {
  NodeSettings s;
  settings.beginGroup(kGroup);
  const QString aet = settings.value("localAet", QString::fromStdString(s.local.aet)).toString();
  if (validateAeTitle(aet).isEmpty()) s.local.aet = aet.toStdString();
  const int port = settings.value("localPort", s.local.port).toInt();
  if (validatePort(port).isEmpty()) s.local.port = port;
  const int n = settings.beginReadArray("nodes");
  for (int i = 0; i < n; ++i) {
    settings.setArrayIndex(i);
    NodeConfig c;
    c.node.name = settings.value("name").toString().toStdString();
    c.node.calledAet = settings.value("calledAet").toString().toStdString();
    c.node.host = settings.value("host").toString().toStdString();
    c.node.port = settings.value("port", 104).toInt();
    c.useMove = settings.value("retrieve").toString() == "move";
    // A hand-edited entry that does not validate is left out rather than failing later.
    if (validateNode(c, s.nodes, -1).isEmpty()) s.nodes.push_back(c);
  }
  settings.endArray();
  settings.endGroup();
  return s;
}

bool saveNodeSettings(QSettings& settings, const NodeSettings& s, QString* why) {
  settings.remove(kGroup);
  settings.beginGroup(kGroup);
  settings.setValue("localAet", QString::fromStdString(s.local.aet));
  settings.setValue("localPort", s.local.port);
  settings.beginWriteArray("nodes", static_cast<int>(s.nodes.size()));
  for (int i = 0; i < static_cast<int>(s.nodes.size()); ++i) {
    settings.setArrayIndex(i);
    const NodeConfig& c = s.nodes[i];
    settings.setValue("name", QString::fromStdString(c.node.name));
    settings.setValue("calledAet", QString::fromStdString(c.node.calledAet));
    settings.setValue("host", QString::fromStdString(c.node.host));
    settings.setValue("port", c.node.port);
    settings.setValue("retrieve", c.useMove ? "move" : "get");
  }
  settings.endArray();
  settings.endGroup();
  settings.sync();
  if (settings.status() != QSettings::NoError) {
    if (why)
      *why = QStringLiteral("the settings file %1 could not be written").arg(settings.fileName());
    return false;
  }
  return true;
}

const NodeSettings& NodeStore::get() {
  if (!loaded_) {
    loaded_ = true;
    if (useSettings_) {
      QSettings settings;
      settings_ = loadNodeSettings(settings);
    }
  }
  return settings_;
}

bool NodeStore::set(const NodeSettings& s, QString* why) {
  loaded_ = true;
  settings_ = s;
  if (!useSettings_) return true;
  QSettings settings;
  return saveNodeSettings(settings, s, why);
}

const NodeConfig* NodeStore::find(const QString& name) {
  for (const NodeConfig& c : get().nodes)
    if (QString::fromStdString(c.node.name) == name) return &c;
  return nullptr;
}

}  // namespace viren::dicomnet
