// The Enhance pane: live preview, apply makes a derived volume (original kept, provenance
// recorded) in a background job, undo removes it.
#include <gtest/gtest.h>

#include <QComboBox>
#include <QLabel>
#include <QPushButton>
#include <QTest>

#include "GuiTestSupport.h"
#include "MainWindow.h"
#include "TestData.h"
#include "viren/core/ModuleInterface.h"
#include "viren/core/PluginManager.h"
#include "viren/core/Study.h"
#include "viren/core/Volume.h"
#include "viren/core/VolumeIO.h"
#include "viren/io/Phantoms.h"

using namespace viren;

TEST(EnhancementGui, PreviewApplyUndo) {
  PluginManager plugins;
  ModuleContext modules;
  test::loadPlugins(plugins, modules);
  ASSERT_NE(plugins.plugin("enhancement"), nullptr);
  ASSERT_EQ(plugins.plugin("enhancement")->state, PluginState::Running);
  const auto dir = test::scratchDir("gui_enhancement");
  PhantomOptions o;
  o.dimensions = {48, 48, 24};
  o.spacing = {2, 2, 4};
  const std::string path = (dir / "head.nrrd").string();
  writeVolume(modules.writers, makePhantom(o), path, nullProgress().range());
  {
    MainWindow w(modules, plugins, {false, false});
    w.resize(1400, 800);
    w.show();
    ASSERT_TRUE(test::openAndWait(w, QString::fromStdString(path)).first);
    QWidget* pane = w.findChild<QWidget*>("EnhancementPane");
    ASSERT_NE(pane, nullptr);
    auto* combo = pane->findChild<QComboBox*>("FilterCombo");
    ASSERT_NE(combo, nullptr);
    const int idx = combo->findData("gaussian3d");
    ASSERT_GE(idx, 0);
    combo->setCurrentIndex(idx);
    QTest::qWait(400);  // the preview is debounced
    bool previewShown = false;
    for (QLabel* l : pane->findChildren<QLabel*>())
      if (l->text().contains("before (left), after (right)")) previewShown = true;
    EXPECT_TRUE(previewShown);

    const ItemId original = w.study().activeVolume();
    QTest::mouseClick(pane->findChild<QPushButton*>("ApplyFilterButton"), Qt::LeftButton);
    for (int i = 0; i < 500 && w.isBusy(); ++i) QTest::qWait(20);
    auto vols = w.study().itemsOf<VolumeItem>();
    ASSERT_EQ(vols.size(), 2u);
    const ItemId derived = w.study().activeVolume();
    EXPECT_NE(derived, original);
    EXPECT_EQ(w.study().item(derived)->provenance().sources, std::vector<ItemId>{original});
    EXPECT_NE(w.study().item(derived)->provenance().operation.find("gaussian3d"),
              std::string::npos);
    EXPECT_EQ(w.study().derivedFrom(original), std::vector<ItemId>{derived});
    w.study().undoStack().undo();
    EXPECT_EQ(w.study().itemsOf<VolumeItem>().size(), 1u);
    EXPECT_EQ(w.study().activeVolume(), original);
  }
  plugins.shutdown(modules);
}
