// File > Export report... through the workstation: the dialog (format, impression, anonymize,
// file) on a study with a volume, a label map, a path and two findings; the report is written
// as a background job and holds what the dialog said; a file in a folder that does not exist
// ends in an error box and no file.
#include <gtest/gtest.h>

#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QLineEdit>
#include <QMessageBox>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QRegularExpression>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "GuiTestSupport.h"
#include "MainWindow.h"
#include "StenosisTube.h"
#include "TestData.h"
#include "viren/core/Finding.h"
#include "viren/core/LabelMap.h"
#include "viren/core/PathItem.h"
#include "viren/core/Study.h"

using namespace viren;

namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// Fills the export dialog and presses OK.
void fill(QDialog* d, const QString& format, const QString& impression, bool anonymize,
          const QString& file) {
  auto* f = d->findChild<QComboBox*>("format");
  auto* i = d->findChild<QPlainTextEdit*>("impression");
  auto* a = d->findChild<QCheckBox*>("anonymize");
  auto* out = d->findChild<QLineEdit*>("file");
  ASSERT_TRUE(f && i && a && out);
  f->setCurrentIndex(f->findData(format));
  i->setPlainText(impression);
  a->setChecked(anonymize);
  out->setText(file);
  QTest::mouseClick(d->findChild<QDialogButtonBox*>()->button(QDialogButtonBox::Ok),
                    Qt::LeftButton);
}

}  // namespace

TEST(ReportGui, ExportReportWritesTheReportInTheBackground) {
  PluginManager plugins;
  ModuleContext modules;
  test::loadPlugins(plugins, modules);
  const PluginSpec* spec = plugins.plugin("report");
  ASSERT_NE(spec, nullptr);
  ASSERT_EQ(spec->state, PluginState::Running) << spec->errorString.toStdString();
  const auto dir = test::scratchDir("gui_report");
  const test::StenosisTube tube;
  const std::string ct = (dir / "tube.nrrd").string();
  tube.ct->metadata().patientName = "ROE^RICHARD";
  writeVolume(modules.writers, *tube.ct, ct, nullProgress().range());
  {
    MainWindow w(modules, plugins, {false, false});
    w.resize(1400, 900);
    w.show();
    ASSERT_TRUE(test::openAndWait(w, QString::fromStdString(ct)).first);
    Study& study = w.study();
    const ItemId volume = study.activeVolume();
    auto lm = std::make_shared<LabelMapItem>(std::make_shared<Volume>(tube.lumen->clone()));
    lm->setProvenance({{volume}, "test", ""});
    const ItemId mask = study.addItem(lm);
    auto p = std::make_shared<PathItem>(test::StenosisTube::path());
    p->setProvenance({{mask}, "test", ""});
    const ItemId path = study.addItem(p);
    for (double s : {60.0, 20.0}) {
      FindingData f;
      f.category = s > 30 ? "polyp" : "mass";
      f.pathId = path;
      f.arcLengthMm = s;
      f.pointMm = {5.5, 0, s - 40};
      f.hasCamera = true;
      f.camera.positionMm = {0, 0, s - 45};
      auto fi = std::make_shared<FindingItem>(f);
      fi->setProvenance({{volume}, "test", ""});
      study.addItem(fi);
    }

    QAction* action = test::findAction(&w, "Export report...");
    ASSERT_NE(action, nullptr) << "File > Export report... missing";
    const std::string html = (dir / "report.html").string();
    test::withDialog(action, [&](QDialog* d) {
      EXPECT_EQ(d->objectName(), "viren.report.exportDialog");
      fill(d, "html", "Two findings <see above>.", true, QString::fromStdString(html));
      EXPECT_FALSE(d->isVisible());
    });
    test::waitIdle(w);
    ASSERT_TRUE(std::filesystem::exists(html));
    const std::string text = slurp(html);
    EXPECT_NE(text.find("anonymized"), std::string::npos);
    // Not in the text (the images' base64 is left out: it holds any short text by chance).
    const std::string words =
        QString::fromStdString(text)
            .replace(QRegularExpression("data:image/png;base64,[A-Za-z0-9+/=]+"), "")
            .toStdString();
    EXPECT_EQ(words.find("RICHARD"), std::string::npos);
    EXPECT_NE(text.find("Two findings &lt;see above&gt;."), std::string::npos);
    EXPECT_NE(text.find("<td>1</td><td>mass</td><td>20.0</td>"), std::string::npos);
    EXPECT_NE(text.find("<td>2</td><td>polyp</td><td>60.0</td>"), std::string::npos);
    // 2 findings x 5 key images rendered, the profile plot, the overview.
    std::size_t images = 0;
    for (auto at = text.find("data:image/png;base64,"); at != std::string::npos;
         at = text.find("data:image/png;base64,", at + 1))
      ++images;
    EXPECT_EQ(images, 12u);

    // A PDF in a folder that does not exist: an error box, nothing written.
    const std::string bad = (dir / "missing" / "report.pdf").string();
    test::withDialog(action,
                     [&](QDialog* d) { fill(d, "pdf", "", false, QString::fromStdString(bad)); });
    test::waitIdle(w);
    QMessageBox* box = nullptr;
    for (int i = 0; i < 100 && !box; ++i) {
      for (QMessageBox* b : w.findChildren<QMessageBox*>("viren.report.exportError"))
        if (b->isVisible()) box = b;
      QTest::qWait(20);
    }
    ASSERT_NE(box, nullptr) << "no error box";
    EXPECT_TRUE(box->text().contains("missing")) << box->text().toStdString();
    box->close();
    EXPECT_FALSE(std::filesystem::exists(bad));
  }
  plugins.shutdown(modules);
}
