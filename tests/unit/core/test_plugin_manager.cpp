#include <gtest/gtest.h>

#include <QCoreApplication>

#include "viren/core/ModuleInterface.h"
#include "viren/core/PluginManager.h"

using namespace viren;

namespace {
const PluginSpec& spec(const PluginManager& m, const char* name) {
  const PluginSpec* s = m.plugin(name);
  if (!s) throw std::runtime_error(std::string("no plugin ") + name);
  return *s;
}
bool hasCommand(const ModuleContext& c, const std::string& name) {
  for (auto* cmd : c.commands.all())
    if (cmd->name() == name) return true;
  return false;
}
}  // namespace

TEST(Versions, Compare) {
  EXPECT_EQ(compareVersions("1.10", "1.9"), 1);
  EXPECT_EQ(compareVersions("1.0", "1"), 0);
  EXPECT_EQ(compareVersions("0.9.9", "1.0"), -1);
}

class FakePlugins : public ::testing::Test {
 protected:
  void SetUp() override {
    manager.setSearchPaths({QStringLiteral(VIREN_FAKE_PLUGIN_DIR)});
    manager.discover();
    manager.loadAll(context);
  }
  void TearDown() override { manager.shutdown(context); }
  PluginManager manager;
  ModuleContext context;
};

TEST_F(FakePlugins, DiscoversAllWithMetadata) {
  EXPECT_EQ(manager.plugins().size(), 10u);
  const PluginSpec& alpha = spec(manager, "alpha");
  EXPECT_EQ(alpha.version, "1.2.0");
  EXPECT_EQ(alpha.compatVersion, "1.0");
  EXPECT_EQ(alpha.description, "base");
}

TEST_F(FakePlugins, LoadsInDependencyOrder) {
  EXPECT_EQ(spec(manager, "alpha").state, PluginState::Running);
  EXPECT_EQ(spec(manager, "beta").state, PluginState::Running);
  const QStringList order = manager.loadOrder();
  EXPECT_LT(order.indexOf("alpha"), order.indexOf("beta"));
  EXPECT_TRUE(hasCommand(context, "fake-alpha"));
  EXPECT_TRUE(hasCommand(context, "fake-beta"));
}

TEST_F(FakePlugins, MissingDependency) {
  const PluginSpec& s = spec(manager, "needs_missing");
  EXPECT_EQ(s.state, PluginState::Error);
  EXPECT_TRUE(s.errorString.contains("missing dependency: nonexistent"))
      << s.errorString.toStdString();
  EXPECT_FALSE(hasCommand(context, "fake-needs_missing"));
}

TEST_F(FakePlugins, CircularDependency) {
  for (const char* n : {"cycle_a", "cycle_b"}) {
    const PluginSpec& s = spec(manager, n);
    EXPECT_EQ(s.state, PluginState::Error) << n;
    EXPECT_TRUE(s.errorString.contains("circular dependency")) << s.errorString.toStdString();
  }
}

TEST_F(FakePlugins, InterfaceVersionMismatch) {
  const PluginSpec& s = spec(manager, "old_iid");
  EXPECT_EQ(s.state, PluginState::Error);
  EXPECT_TRUE(s.errorString.contains("built for module interface 0"))
      << s.errorString.toStdString();
  EXPECT_EQ(s.instance, nullptr);  // refused from its metadata, never loaded
}

TEST_F(FakePlugins, DependencyVersionTooOld) {
  const PluginSpec& s = spec(manager, "needs_newer_alpha");
  EXPECT_EQ(s.state, PluginState::Error);
  EXPECT_TRUE(s.errorString.contains("needs alpha version 2.0, found 1.2.0"))
      << s.errorString.toStdString();
}

TEST_F(FakePlugins, InitializeThrows) {
  const PluginSpec& s = spec(manager, "throws_init");
  EXPECT_EQ(s.state, PluginState::Error);
  EXPECT_TRUE(s.errorString.contains("fake failure in initialize"));
  EXPECT_FALSE(hasCommand(context, "fake-throws_init"));
  // missing, 2 cycle, old iid, too old, throws, throws in extensionsInitialized and its dependent
  EXPECT_EQ(manager.errors().size(), 8);
}

TEST_F(FakePlugins, ExtensionsInitializedThrowsLeavesTheLoadOrderWithItsDependents) {
  const PluginSpec& s = spec(manager, "throws_extensions");
  EXPECT_EQ(s.state, PluginState::Error);
  EXPECT_TRUE(s.errorString.contains("fake failure in extensionsInitialized"))
      << s.errorString.toStdString();
  EXPECT_FALSE(hasCommand(context, "fake-throws_extensions"));
  const PluginSpec& d = spec(manager, "needs_throws_extensions");
  EXPECT_EQ(d.state, PluginState::Error);
  EXPECT_TRUE(d.errorString.contains("dependency throws_extensions failed"))
      << d.errorString.toStdString();
  EXPECT_FALSE(hasCommand(context, "fake-needs_throws_extensions"));
  // The workstation calls initializeUi in loadOrder(): neither may be in it.
  EXPECT_FALSE(manager.loadOrder().contains("throws_extensions"));
  EXPECT_FALSE(manager.loadOrder().contains("needs_throws_extensions"));
  EXPECT_TRUE(manager.loadOrder().contains("alpha"));
}

TEST_F(FakePlugins, ShutdownRemovesRegistrations) {
  manager.shutdown(context);
  EXPECT_EQ(context.commands.size(), 0u);
  EXPECT_EQ(spec(manager, "alpha").state, PluginState::Stopped);
}

TEST(PluginManagerJson, BrokenAndInvalidMetadata) {
  PluginManager m;
  const PluginSpec& broken = m.addSpecFromJson("{ \"Name\": \"x\", ", "/nowhere/libbroken.so");
  EXPECT_EQ(broken.state, PluginState::Error);
  EXPECT_TRUE(broken.errorString.contains("broken JSON")) << broken.errorString.toStdString();
  EXPECT_EQ(broken.name, "libbroken");

  const PluginSpec& noName = m.addSpecFromJson("{ \"Version\": \"1.0\" }", "/nowhere/libnn.so");
  EXPECT_TRUE(noName.errorString.contains("no \"Name\""));
  const PluginSpec& badVersion =
      m.addSpecFromJson("{ \"Name\": \"bv\", \"Version\": \"one\" }", "/nowhere/libbv.so");
  EXPECT_TRUE(badVersion.errorString.contains("not a dotted version"));
  const PluginSpec& badDeps = m.addSpecFromJson(
      "{ \"Name\": \"bd\", \"Version\": \"1\", \"Dependencies\": 3 }", "/nowhere/libbd.so");
  EXPECT_TRUE(badDeps.errorString.contains("must be an array"));
  // A good spec depending on a broken one fails with the reason, and a spec without library
  // cannot load.
  m.addSpecFromJson("{ \"Name\": \"child\", \"Version\": \"1\", \"Dependencies\": [\"bv\"] }", "");
  m.addSpecFromJson("{ \"Name\": \"lonely\", \"Version\": \"1\" }", "");
  ModuleContext ctx;
  m.loadAll(ctx);
  EXPECT_TRUE(m.plugin("child")->errorString.contains("dependency bv failed"))
      << m.plugin("child")->errorString.toStdString();
  EXPECT_EQ(m.plugin("lonely")->state, PluginState::Error);
  EXPECT_TRUE(m.plugin("lonely")->errorString.contains("no library"));
}

TEST(PluginManagerJson, DuplicateNamesFirstWins) {
  PluginManager m;
  m.addSpecFromJson("{ \"Name\": \"dup\", \"Version\": \"1\" }", "/a/libdup.so");
  const PluginSpec& second =
      m.addSpecFromJson("{ \"Name\": \"dup\", \"Version\": \"2\" }", "/b/libdup.so");
  EXPECT_EQ(second.state, PluginState::Error);
  EXPECT_TRUE(second.errorString.contains("found first"));
}

TEST(PluginManagerJson, ABrokenLibraryFoundFirstDoesNotHideAValidOneOfTheSameName) {
  PluginManager m;
  m.addSpecFromJson("{ \"Name\": \"twin\", \"Version\": \"one\" }", "/a/libtwin.so");
  const PluginSpec& valid =
      m.addSpecFromJson("{ \"Name\": \"twin\", \"Version\": \"2\" }", "/b/libtwin.so");
  EXPECT_NE(valid.state, PluginState::Error);
  ASSERT_NE(m.plugin("twin"), nullptr);
  EXPECT_EQ(m.plugin("twin")->libraryPath, "/b/libtwin.so");
  // Loading goes by that spec (it fails only because /b/libtwin.so does not exist).
  ModuleContext ctx;
  m.loadOnly(ctx, {"twin"});
  EXPECT_TRUE(m.plugin("twin")->errorString.contains("cannot load library"))
      << m.plugin("twin")->errorString.toStdString();
}

// Metadata "Commands" name a plugin's CLI commands; loadOnly touches that plugin and its
// dependencies only (here specs without libraries: those two fail with "no library", the
// unrelated one is left alone).
TEST(PluginManagerJson, CommandsAndLoadOnly) {
  PluginManager m;
  m.addSpecFromJson("{ \"Name\": \"base\", \"Version\": \"1\" }", "");
  m.addSpecFromJson(
      "{ \"Name\": \"tool\", \"Version\": \"1\", \"Dependencies\": [\"base\"], "
      "\"Commands\": [\"render\", \"flythrough\"] }",
      "");
  m.addSpecFromJson("{ \"Name\": \"other\", \"Version\": \"1\", \"Commands\": [\"info\"] }", "");
  ASSERT_NE(m.pluginForCommand("flythrough"), nullptr);
  EXPECT_EQ(m.pluginForCommand("flythrough")->name, "tool");
  EXPECT_EQ(m.pluginForCommand("info")->name, "other");
  EXPECT_EQ(m.pluginForCommand("nothing"), nullptr);
  ModuleContext ctx;
  m.loadOnly(ctx, {"tool"});
  EXPECT_TRUE(m.plugin("base")->errorString.contains("no library"));
  EXPECT_TRUE(m.plugin("tool")->errorString.contains("dependency base failed"));
  EXPECT_EQ(m.plugin("other")->state, PluginState::Resolved);  // not touched
}
