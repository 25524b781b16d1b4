#pragma once
/// \file TubeFlight.h
/// The endoscopic flight the findings, key-binding and full-screen GUI tests start from.

#include <QApplication>
#include <filesystem>
#include <memory>
#include <string>

#include "GuiTestSupport.h"
#include "StenosisTube.h"
#include "viren/core/DerivedItems.h"
#include "viren/core/PathItem.h"
#include "viren/core/Study.h"
#include "viren/ui/LayoutManager.h"

namespace viren::test {

/// The stenosis tube written as tube.nrrd in `dir` and opened in `w` (1400 x 900, shown and
/// active, the Endoscopy layout), with its lumen and path added to the study. Returns the path
/// item's id (0 after a test failure); the view is w.findChild<QOpenGLWidget*>("EndoscopicView").
inline ItemId openTubeFlight(MainWindow& w, ModuleContext& modules,
                             const std::filesystem::path& dir, const StenosisTube& tube) {
  const std::string ctPath = (dir / "tube.nrrd").string();
  writeVolume(modules.writers, *tube.ct, ctPath, nullProgress().range());
  w.resize(1400, 900);
  w.show();
  QApplication::setActiveWindow(&w);
  EXPECT_TRUE(w.layouts().applyPreset("Endoscopy"));
  if (!openAndWait(w, QString::fromStdString(ctPath)).first) {
    ADD_FAILURE() << "cannot open " << ctPath;
    return 0;
  }
  PathData pd = StenosisTube::path();
  pd.lumenId = w.study().addItem(std::make_shared<LumenItem>(tube.lumen, LumenParameters{}));
  return w.study().addItem(std::make_shared<PathItem>(pd));
}

}  // namespace viren::test
