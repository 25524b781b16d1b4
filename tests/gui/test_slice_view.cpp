// Slice view behaviour: radiological orientation, linked crosshair, wheel, window/level, zoom,
// pan, and the rendered axial view against a baseline.
#include <gtest/gtest.h>

#include <QTest>
#include <QWheelEvent>
#include <cmath>

#include "ImageCompare.h"
#include "viren/core/Volume.h"
#include "viren/io/Phantoms.h"
#include "viren/ui/SliceView.h"
#include "viren/ui/SliceViewerModel.h"
#include "viren/ui/WindowLevel.h"

using namespace viren;

namespace {
/// A dark volume with one bright block at the patient's left, anterior, superior corner, in an
/// oblique, anisotropic grid.
std::shared_ptr<Volume> cornerVolume() {
  ImageGeometry g;
  g.dimensions = {40, 50, 30};
  g.spacing = {1.0, 0.8, 1.5};
  const double a = 0.2;
  g.direction = {std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1};
  g.origin = {-20, -20, -22};
  auto v = std::make_shared<Volume>(g, ScalarType::Int16);
  auto* p = v->dataAs<std::int16_t>();
  for (std::int64_t k = 0; k < 30; ++k)
    for (std::int64_t j = 0; j < 50; ++j)
      for (std::int64_t i = 0; i < 40; ++i) {
        const Vec3 w = g.indexToWorld({double(i), double(j), double(k)});
        const Vec3 c = g.worldCenter();
        // Left = +x, anterior = -y, superior = +z of the centre.
        const bool bright = w[0] > c[0] + 5 && w[1] < c[1] - 5 && w[2] > c[2] + 5;
        p[i + 40 * (j + 50 * k)] = bright ? 1000 : -1000;
      }
  v->metadata().modality = "CT";
  return v;
}

/// Centroid of bright pixels (the block) in a rendered view.
QPointF brightCentroid(const QImage& img) {
  double sx = 0, sy = 0, n = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x)
      if (qGray(img.pixel(x, y)) > 200) {
        sx += x;
        sy += y;
        ++n;
      }
  return n ? QPointF(sx / n, sy / n) : QPointF(-1, -1);
}

struct Views {
  SliceViewerModel model;
  std::unique_ptr<SliceView> axial, coronal, sagittal;
  explicit Views(std::shared_ptr<Volume> v) {
    model.setVolume(v);
    model.setWindowLevel({400, 40});
    // Through the block, so every view cuts it.
    const Vec3 c = v->geometry().worldCenter();
    model.setCrosshair({c[0] + 10, c[1] - 10, c[2] + 10});
    axial = std::make_unique<SliceView>(model, SliceOrientation::Axial);
    coronal = std::make_unique<SliceView>(model, SliceOrientation::Coronal);
    sagittal = std::make_unique<SliceView>(model, SliceOrientation::Sagittal);
    for (SliceView* s : {axial.get(), coronal.get(), sagittal.get()}) {
      s->resize(300, 300);
      s->show();
    }
  }
};

QImage renderOnly(const SliceView& v) {
  return SliceRenderer::renderSlice(*v.model().volume(), v.frame(), v.model().windowLevel(), false);
}
}  // namespace

TEST(SliceView, RadiologicalOrientation) {
  Views views(cornerVolume());
  // Axial: patient's left on screen right, anterior at the top.
  const QPointF a = brightCentroid(renderOnly(*views.axial));
  EXPECT_GT(a.x(), 150);
  EXPECT_LT(a.y(), 150);
  EXPECT_GT(a.y(), 0);
  // Coronal: left on screen right, superior at the top.
  const QPointF c = brightCentroid(renderOnly(*views.coronal));
  EXPECT_GT(c.x(), 150);
  EXPECT_LT(c.y(), 150);
  EXPECT_GT(c.y(), 0);
  // Sagittal: anterior on screen left, superior at the top.
  const QPointF s = brightCentroid(renderOnly(*views.sagittal));
  EXPECT_LT(s.x(), 150);
  EXPECT_GT(s.x(), 0);
  EXPECT_LT(s.y(), 150);
}

TEST(SliceView, ScreenWorldRoundTripAndLinkedCrosshair) {
  Views views(cornerVolume());
  const SliceFrame f = views.axial->frame();
  const Vec3 w = f.screenToWorld({100, 120});
  const QPointF back = f.worldToScreen(w);
  EXPECT_NEAR(back.x(), 100, 1e-9);
  EXPECT_NEAR(back.y(), 120, 1e-9);
  // A click in the axial view moves the shared crosshair in x and y, keeps z.
  const double z = views.model.crosshair()[2];
  QTest::mouseClick(views.axial.get(), Qt::LeftButton, Qt::NoModifier, QPoint(100, 120));
  const Vec3 c = views.model.crosshair();
  const Vec3 expected = f.screenToWorld({100, 120});
  EXPECT_NEAR(c[0], expected[0], 1e-6);
  EXPECT_NEAR(c[1], expected[1], 1e-6);
  EXPECT_DOUBLE_EQ(c[2], z);
  // The coronal view now shows the plane through the clicked y.
  EXPECT_NEAR(views.coronal->frame().slice, c[1], 1e-9);
  EXPECT_NEAR(views.sagittal->frame().slice, c[0], 1e-9);
}

TEST(SliceView, WheelStepsOneSliceAlongTheNormal) {
  Views views(cornerVolume());
  const Vec3 before = views.model.crosshair();
  QWheelEvent wheel(QPointF(150, 150), views.axial->mapToGlobal(QPoint(150, 150)), QPoint(),
                    QPoint(0, 120), Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
  QApplication::sendEvent(views.axial.get(), &wheel);
  const Vec3 after = views.model.crosshair();
  EXPECT_NEAR(after[2] - before[2], 1.5, 1e-9);  // the z spacing
  EXPECT_DOUBLE_EQ(after[0], before[0]);
  // Keys: Down goes back one slice.
  QTest::keyClick(views.axial.get(), Qt::Key_Down);
  EXPECT_NEAR(views.model.crosshair()[2], before[2], 1e-9);
  // Sagittal wheel moves in x by the spacing of the grid axis nearest x, projected on x.
  QApplication::sendEvent(views.sagittal.get(), &wheel);
  EXPECT_NEAR(views.model.crosshair()[0] - before[0], 1.0 * std::cos(0.2), 1e-9);
}

TEST(SliceView, WindowLevelZoomAndPan) {
  Views views(cornerVolume());
  SliceView* v = views.axial.get();
  const WindowLevel wl0 = views.model.windowLevel();
  QTest::mousePress(v, Qt::RightButton, Qt::NoModifier, QPoint(100, 100));
  QMouseEvent move(QEvent::MouseMove, QPointF(160, 80), Qt::RightButton, Qt::RightButton,
                   Qt::NoModifier);
  QApplication::sendEvent(v, &move);
  QTest::mouseRelease(v, Qt::RightButton, Qt::NoModifier, QPoint(160, 80));
  const WindowLevel wl1 = views.model.windowLevel();
  EXPECT_GT(wl1.window, wl0.window);  // drag right widens the window
  EXPECT_GT(wl1.level, wl0.level);    // drag up raises the level
  const double ppm = v->frame().pixelsPerMm;
  QWheelEvent zoom(QPointF(150, 150), v->mapToGlobal(QPoint(150, 150)), QPoint(), QPoint(0, 120),
                   Qt::NoButton, Qt::ControlModifier, Qt::NoScrollPhase, false);
  QApplication::sendEvent(v, &zoom);
  EXPECT_NEAR(v->frame().pixelsPerMm / ppm, 1.15, 1e-9);
  const double cu = v->frame().centerU;
  QTest::mousePress(v, Qt::MiddleButton, Qt::NoModifier, QPoint(100, 100));
  QMouseEvent pan(QEvent::MouseMove, QPointF(130, 100), Qt::MiddleButton, Qt::MiddleButton,
                  Qt::NoModifier);
  QApplication::sendEvent(v, &pan);
  QTest::mouseRelease(v, Qt::MiddleButton, Qt::NoModifier, QPoint(130, 100));
  EXPECT_NEAR(v->frame().centerU, cu - 30 / v->frame().pixelsPerMm, 1e-9);  // content follows
  QTest::keyClick(v, Qt::Key_Home);
  EXPECT_NEAR(v->frame().pixelsPerMm, ppm, 1e-12);
}

TEST(WindowLevelDefault, NonFiniteVoxelsDoNotMakeTheWindowNaN) {
  // A float MR-like volume (0..1000) with a NaN slab and infinities: the percentiles of the
  // finite values, as if those voxels were not there.
  ImageGeometry g;
  g.dimensions = {20, 20, 20};
  Volume v(g, ScalarType::Float32);
  float* p = v.dataAs<float>();
  for (int n = 0; n < 8000; ++n) p[n] = static_cast<float>(n % 1001);
  for (int n = 0; n < 2000; ++n) p[n] = NAN;
  p[5000] = INFINITY;
  p[5001] = -INFINITY;
  const WindowLevel wl = defaultWindowLevel(v);
  EXPECT_TRUE(std::isfinite(wl.window) && std::isfinite(wl.level));
  EXPECT_GT(wl.window, 900);
  EXPECT_NEAR(wl.level, 500, 20);
}

TEST(SliceView, CrosshairClampedToVolume) {
  Views views(cornerVolume());
  views.model.setCrosshair({1e6, -1e6, 0});
  const Vec3 c = views.model.crosshair();
  EXPECT_LT(c[0], 100);
  EXPECT_GT(c[1], -100);
}

TEST(SliceViewRendering, AxialHeadPhantomMatchesBaseline) {
  PhantomOptions o;
  o.dimensions = {96, 96, 64};
  o.spacing = {1.6, 1.6, 2.5};
  o.oblique = true;
  auto v = std::make_shared<Volume>(makePhantom(o));
  SliceViewerModel model;
  model.setVolume(v);
  // Through the sinuses.
  model.setCrosshair({0, -45, -25});
  SliceView view(model, SliceOrientation::Axial);
  view.resize(320, 320);
  const QImage img = view.grab().toImage();
  const std::string why = test::checkBaseline(img, "slice_axial_head_phantom", 24, 0.01);
  EXPECT_TRUE(why.empty()) << why;
}
