// The PACS nodes as the nodes dialog validates and the settings keep them (PacsNodes.h):
// AE titles, ports and hosts, the QSettings round trip of group "dicomnet", entries that do not
// validate left out when read, and a store that keeps the nodes in memory only without
// settings.
#include <gtest/gtest.h>

#include <QCoreApplication>
#include <QFile>
#include <QSettings>
#include <QStandardPaths>
#include <filesystem>

#include "PacsNodes.h"
#include "TestData.h"

using namespace viren::dicomnet;

namespace {

NodeConfig node(const std::string& name, const std::string& aet, const std::string& host, int port,
                bool move = false) {
  NodeConfig c;
  c.node.name = name;
  c.node.calledAet = aet;
  c.node.host = host;
  c.node.port = port;
  c.useMove = move;
  return c;
}

}  // namespace

TEST(PacsNodes, AeTitleRules) {
  EXPECT_TRUE(validateAeTitle("ORTHANC").isEmpty());
  EXPECT_TRUE(validateAeTitle("VIREN_WS-1 2").isEmpty());
  EXPECT_TRUE(validateAeTitle("ABCDEFGHIJKLMNOP").isEmpty());  // 16
  EXPECT_NE(validateAeTitle(""), QString());
  EXPECT_TRUE(validateAeTitle("ABCDEFGHIJKLMNOPQ").contains("16"));  // 17
  EXPECT_TRUE(validateAeTitle("A\\B").contains("does not allow"));
  EXPECT_TRUE(validateAeTitle("A\tB").contains("control"));
  EXPECT_NE(validateAeTitle(QString::fromUtf8("ÄRZTE")), QString());
  EXPECT_TRUE(validateAeTitle("    ").contains("spaces"));
}

TEST(PacsNodes, PortsHostsAndNames) {
  EXPECT_TRUE(validatePort(104).isEmpty());
  EXPECT_TRUE(validatePort(65535).isEmpty());
  EXPECT_NE(validatePort(0), QString());
  EXPECT_NE(validatePort(65536), QString());
  std::vector<NodeConfig> all{node("A", "PACS", "pacs.example", 104), node("B", "PACS", "", 104),
                              node("A", "OTHER", "h", 11112), node("", "X", "h", 1),
                              node("C", "PACS", "a host", 104)};
  EXPECT_TRUE(validateNode(all[0], all, 0).contains("another node"));  // "A" twice
  EXPECT_TRUE(validateNode(all[1], all, 1).contains("host is empty"));
  EXPECT_TRUE(validateNode(all[3], all, 3).contains("no name"));
  EXPECT_TRUE(validateNode(all[4], all, 4).contains("space"));
  all.erase(all.begin() + 2);
  EXPECT_TRUE(validateNode(all[0], all, 0).isEmpty());
  NodeSettings s;
  s.nodes = {node("A", "PACS", "h", 104), node("B", "", "h", 104)};
  EXPECT_TRUE(validateSettings(s).startsWith("Node 2 (B)"));
  s.nodes.pop_back();
  EXPECT_TRUE(validateSettings(s).isEmpty());
  s.local.aet = "";
  EXPECT_TRUE(validateSettings(s).startsWith("Workstation"));
}

TEST(PacsNodes, SettingsRoundTripAndBadEntriesLeftOut) {
  const auto dir = viren::test::scratchDir("pacs_nodes");
  const QString file = QString::fromStdString((dir / "settings.ini").string());
  NodeSettings s;
  s.local = {"MYWS", 11113};
  s.nodes = {node("Orthanc", "ORTHANC", "localhost", 4242),
             node("Archive", "ARCH", "10.0.0.5", 104, true)};
  {
    QSettings settings(file, QSettings::IniFormat);
    settings.setValue("other/key", 7);  // what is not ours stays
    QString why;
    ASSERT_TRUE(saveNodeSettings(settings, s, &why)) << why.toStdString();
  }
  QSettings settings(file, QSettings::IniFormat);
  const NodeSettings back = loadNodeSettings(settings);
  EXPECT_EQ(back.local.aet, "MYWS");
  EXPECT_EQ(back.local.port, 11113);
  ASSERT_EQ(back.nodes.size(), 2u);
  EXPECT_EQ(back.nodes[0].node.name, "Orthanc");
  EXPECT_EQ(back.nodes[0].node.calledAet, "ORTHANC");
  EXPECT_EQ(back.nodes[0].node.host, "localhost");
  EXPECT_EQ(back.nodes[0].node.port, 4242);
  EXPECT_FALSE(back.nodes[0].useMove);
  EXPECT_TRUE(back.nodes[1].useMove);
  EXPECT_EQ(settings.value("other/key").toInt(), 7);
  // A hand-edited entry with a bad port is left out; a bad local AE falls back to the default.
  settings.setValue("dicomnet/nodes/2/port", 70000);  // QSettings arrays count from 1
  settings.setValue("dicomnet/localAet", "WAY_TOO_LONG_AE_TITLE");
  const NodeSettings edited = loadNodeSettings(settings);
  ASSERT_EQ(edited.nodes.size(), 1u);
  EXPECT_EQ(edited.nodes[0].node.name, "Orthanc");
  EXPECT_EQ(edited.local.aet, LocalAe{}.aet);
  std::filesystem::remove_all(dir);
}

TEST(PacsNodes, StoreWithoutSettingsKeepsNodesInMemoryOnly) {
  QStandardPaths::setTestModeEnabled(true);
  QCoreApplication::setOrganizationName("VirEnTest");
  QCoreApplication::setApplicationName("DicomnetNodes");
  QSettings().remove("dicomnet");
  NodeSettings s;
  s.nodes = {node("Orthanc", "ORTHANC", "localhost", 4242)};
  NodeStore memory(false);
  EXPECT_TRUE(memory.get().nodes.empty());
  ASSERT_TRUE(memory.set(s));
  EXPECT_NE(memory.find("Orthanc"), nullptr);
  EXPECT_FALSE(QSettings().contains("dicomnet/nodes/size"));
  NodeStore saved(true);
  ASSERT_TRUE(saved.set(s));
  EXPECT_EQ(QSettings().value("dicomnet/nodes/size").toInt(), 1);
  NodeStore reread(true);
  ASSERT_EQ(reread.get().nodes.size(), 1u);
  EXPECT_EQ(reread.get().nodes[0].node.port, 4242);
  EXPECT_EQ(reread.find("Nope"), nullptr);
  QFile::remove(QSettings().fileName());
}
