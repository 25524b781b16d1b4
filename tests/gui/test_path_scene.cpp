// The Centerline 3D view's VTK pipeline (PathScene3D) without its widget: a tube's lumen surface,
// its path and the end spheres rendered offscreen into a plain vtkRenderWindow (as a test or a
// report would), the colours of path, start and target where they belong, the parts listed, and
// the camera looking from anterior with superior up.
#include <gtest/gtest.h>

#include <vtkCamera.h>
#include <vtkImageData.h>
#include <vtkRenderWindow.h>
#include <vtkSmartPointer.h>
#include <vtkWindowToImageFilter.h>

#include <cmath>

#include "PathPresenter.h"
#include "PathScene3D.h"
#include "viren/core/Volume.h"
#include "viren/surface/Surface.h"

using namespace viren;

namespace {

/// Cyan-ish pixels: the path tube seen through the semi-transparent surface (its colour blended
/// with the surface's, as the GUI test counts it).
int countCyan(vtkImageData* img) {
  int dims[3];
  img->GetDimensions(dims);
  const auto* p = static_cast<const unsigned char*>(img->GetScalarPointer());
  int n = 0;
  for (int i = 0; i < dims[0] * dims[1]; ++i)
    n += p[3 * i] < 110 && p[3 * i + 1] > 120 && p[3 * i + 2] > 140;
  return n;
}

/// A straight tube of radius 4 mm along z from -20 to 20 mm, its path on the axis.
std::shared_ptr<PathComputation> tubeComputation() {
  ImageGeometry g;
  g.dimensions = {24, 24, 50};
  g.origin = {-11.5, -11.5, -24.5};
  auto mask = std::make_shared<Volume>(g, ScalarType::UInt8);
  for (int k = 4; k < 45; ++k)
    for (int j = 0; j < 24; ++j)
      for (int i = 0; i < 24; ++i) {
        const Vec3 w = g.indexToWorld({double(i), double(j), double(k)});
        mask->dataAs<std::uint8_t>()[(std::int64_t(k) * 24 + j) * 24 + i] =
            w[0] * w[0] + w[1] * w[1] <= 16.0;
      }
  auto c = std::make_shared<PathComputation>();
  c->mask = mask;
  c->surface = surface::extractSurface(*mask);
  for (double z = -18; z <= 18; z += 1) {
    c->result.path.pointsMm.push_back({0, 0, z});
    c->result.path.radiusMm.push_back(4);
  }
  c->result.path.lengthMm = 36;
  return c;
}

}  // namespace

TEST(PathScene3D, RendersSurfacePathAndEndsOffscreen) {
  PathScene3D scene;
  const auto c = tubeComputation();
  EXPECT_TRUE(scene.setScene(c, true, true, Vec3{0, 0, -18}, Vec3{0, 0, 18}));
  // No skeleton in this computation: not listed.
  EXPECT_EQ(scene.parts(), (QStringList{"surface", "path", "start", "target"}));
  // The same computation again: no camera reset.
  EXPECT_FALSE(scene.setScene(c, true, true, Vec3{0, 0, -18}, Vec3{0, 0, 18}));

  // Looking from anterior (-y) towards +y, superior (+z) up.
  double pos[3], focal[3], up[3];
  vtkCamera* cam = scene.renderer()->GetActiveCamera();
  cam->GetPosition(pos);
  cam->GetFocalPoint(focal);
  cam->GetViewUp(up);
  EXPECT_LT(pos[1], focal[1]);
  EXPECT_NEAR(up[2], 1.0, 1e-9);

  auto window = vtkSmartPointer<vtkRenderWindow>::New();
  window->SetOffScreenRendering(1);
  window->AddRenderer(scene.renderer());
  window->SetSize(200, 300);
  window->Render();
  auto grab = vtkSmartPointer<vtkWindowToImageFilter>::New();
  grab->SetInput(window);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  grab->Update();
  vtkImageData* img = grab->GetOutput();
  int dims[3];
  img->GetDimensions(dims);
  ASSERT_EQ(dims[0], 200) << "no OpenGL context for offscreen rendering (is a display set?)";
  ASSERT_EQ(dims[1], 300);

  // The path tube (cyan) through the middle, the start (green) below the target (red): superior
  // is up on the screen.
  const int cyan = countCyan(img);
  EXPECT_GT(cyan, 50);
  auto rowOf = [&](const QColor& colour) {
    const auto* p = static_cast<const unsigned char*>(img->GetScalarPointer());
    double sum = 0;
    int n = 0;
    for (int y = 0; y < dims[1]; ++y)
      for (int x = 0; x < dims[0]; ++x) {
        const unsigned char* q = p + 3 * (y * dims[0] + x);
        if (std::abs(q[0] - colour.red()) <= 50 && std::abs(q[1] - colour.green()) <= 50 &&
            std::abs(q[2] - colour.blue()) <= 50) {
          sum += y;
          ++n;
        }
      }
    return n ? sum / n : -1.0;
  };
  const double startRow = rowOf(pathOverlayColor(PathPresenter::kStartOverlay));
  const double targetRow = rowOf(pathOverlayColor(PathPresenter::kTargetOverlay));
  ASSERT_GE(startRow, 0);
  ASSERT_GE(targetRow, 0);
  EXPECT_LT(startRow, targetRow);  // VTK's rows start at the bottom: the start is lower
  // The lumen surface: semi-transparent, brighter than the background beside the tube.
  const auto* p = static_cast<const unsigned char*>(img->GetScalarPointer());
  const unsigned char* centreLeft = p + 3 * (150 * dims[0] + 100 - 12);
  const unsigned char* corner = p + 3 * (150 * dims[0] + 2);
  EXPECT_GT(centreLeft[0] + centreLeft[1], corner[0] + corner[1] + 20);

  // Hiding the path removes it.
  scene.setScene(c, true, false, Vec3{0, 0, -18}, Vec3{0, 0, 18});
  EXPECT_FALSE(scene.parts().contains("path"));
  window->Render();
  grab->Modified();
  grab->Update();
  EXPECT_LT(countCyan(grab->GetOutput()), cyan / 10);
}
