// The report's images: PNG encoding, the lumen profile plot (QPainter), the slices through a
// finding (world orientation, windowed), the overview (VTK offscreen) and the endoscopic view
// (EndoscopicRenderer), and renderMissingImages, which makes the ones a finding lacks.

#include <QBuffer>
#include <QGuiApplication>
#include <QPainter>
#include <QPainterPath>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <optional>

#include <vtkActor.h>
#include <vtkActorCollection.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkImageData.h>
#include <vtkPoints.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>

#include "ReportPrivate.h"
#include "viren/core/Error.h"
#include "viren/measure/Sampling.h"
#include "viren/nav/Camera.h"
#include "viren/path/Centerline.h"
#include "viren/render/EndoscopicRenderer.h"
#include "viren/surface/Surface.h"

namespace viren::report {
namespace detail {

std::string encodePng(const QImage& image) {
  QByteArray bytes;
  QBuffer buffer(&bytes);
  buffer.open(QIODevice::WriteOnly);
  if (image.isNull() || !image.save(&buffer, "PNG")) throw Error("cannot encode a report image");
  return bytes.toStdString();
}

QImage decodePng(const std::string& png) {
  QImage img;
  img.loadFromData(reinterpret_cast<const uchar*>(png.data()), static_cast<int>(png.size()), "PNG");
  return img;
}

void requireGuiApplication(const char* what) {
  if (!qobject_cast<QGuiApplication*>(QCoreApplication::instance()))
    throw Error(std::string(what) + " needs a QGuiApplication (fonts for its text)");
}

QImage profilePlot(const measure::LumenProfile& profile, const std::vector<FindingRow>& findings,
                   int width, int height) {
  requireGuiApplication("the lumen profile plot");
  QImage img(width, height, QImage::Format_RGB32);
  img.fill(Qt::white);
  QPainter p(&img);
  p.setRenderHint(QPainter::Antialiasing);
  QFont font = p.font();
  font.setPixelSize(12);
  p.setFont(font);
  const QRectF plot(60, 20, width - 130, height - 60);
  double maxD = 1, maxA = 1;
  for (const auto& s : profile.samples) {
    maxD = std::max(maxD, s.section.equivalentDiameterMm);
    maxA = std::max(maxA, s.section.areaMm2);
  }
  maxD *= 1.1;
  maxA *= 1.1;
  const double length = std::max(profile.lengthMm, 1e-6);
  auto x = [&](double s) { return plot.left() + plot.width() * s / length; };
  auto yD = [&](double d) { return plot.bottom() - plot.height() * d / maxD; };
  auto yA = [&](double a) { return plot.bottom() - plot.height() * a / maxA; };
  // The stenoses' extents, shaded, with the narrowing's percentage.
  for (const auto& st : profile.stenoses) {
    const QRectF band(QPointF(x(st.startMm), plot.top()), QPointF(x(st.endMm), plot.bottom()));
    p.fillRect(band, QColor(220, 40, 40, 60));
    p.setPen(QColor(180, 20, 20));
    p.drawText(QPointF(band.left() + 2, plot.top() + 14),
               QString("%1 %").arg(st.diameterStenosisPercent, 0, 'f', 0));
  }
  p.setPen(QPen(Qt::black, 1));
  p.drawRect(plot);
  for (int i = 0; i <= 5; ++i) {
    const double s = length * i / 5, d = maxD * i / 5, a = maxA * i / 5;
    p.drawText(QRectF(x(s) - 30, plot.bottom() + 4, 60, 16), Qt::AlignCenter,
               QString::number(s, 'f', 1));
    p.drawText(QRectF(0, yD(d) - 8, plot.left() - 4, 16), Qt::AlignRight | Qt::AlignVCenter,
               QString::number(d, 'f', 1));
    p.drawText(QRectF(plot.right() + 4, yA(a) - 8, 60, 16), Qt::AlignLeft | Qt::AlignVCenter,
               QString::number(a, 'f', 0));
  }
  p.drawText(QRectF(plot.left(), height - 18, plot.width(), 16), Qt::AlignCenter,
             "arc length (mm)");
  auto curve = [&](auto value, auto y, const QColor& colour) {
    QPainterPath path;
    for (std::size_t i = 0; i < profile.samples.size(); ++i) {
      const QPointF q(x(profile.samples[i].sMm), y(value(profile.samples[i].section)));
      if (i == 0)
        path.moveTo(q);
      else
        path.lineTo(q);
    }
    p.setPen(QPen(colour, 2));
    p.drawPath(path);
  };
  curve([](const measure::CrossSection& c) { return c.equivalentDiameterMm; }, yD,
        QColor(30, 90, 200));
  curve([](const measure::CrossSection& c) { return c.areaMm2; }, yA, QColor(230, 130, 20));
  p.setPen(QColor(30, 90, 200));
  p.drawText(QPointF(4, 14), "diameter (mm)");
  p.setPen(QColor(230, 130, 20));
  p.drawText(QRectF(width - 120, 2, 116, 16), Qt::AlignRight, "area (mm2)");
  // The findings along the path.
  p.setPen(QPen(QColor(0, 140, 0), 1, Qt::DashLine));
  for (const auto& f : findings) {
    if (f.locationMm < 0) continue;
    p.drawLine(QPointF(x(f.locationMm), plot.top()), QPointF(x(f.locationMm), plot.bottom()));
    p.drawText(QPointF(x(f.locationMm) + 3, plot.bottom() - 4), QString::number(f.number));
  }
  return img;
}

QImage sliceImage(const Volume& ct, const Vec3& pointMm, int axis, int size, double window,
                  double level) {
  // The volume's world bounding box: the slice covers its extent in the two in-plane axes.
  const auto& g = ct.geometry();
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (int c = 0; c < 8; ++c) {
    const Vec3 idx{c & 1 ? g.dimensions[0] - 1.0 : 0.0, c & 2 ? g.dimensions[1] - 1.0 : 0.0,
                   c & 4 ? g.dimensions[2] - 1.0 : 0.0};
    const Vec3 w = g.indexToWorld(idx);
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], w[a]), hi[a] = std::max(hi[a], w[a]);
  }
  // Columns and rows in world axes, as radiologists view them (LPS): axial x right-to-left
  // across, y anterior-to-posterior down; coronal x across, z superior at the top; sagittal y
  // across, z superior at the top.
  const int colAxis = axis == 2 ? 1 : 0, rowAxis = axis == 0 ? 1 : 2;
  const bool rowDown = axis == 0;  // rows run along +y (axial) or -z
  const double extent = std::max({hi[colAxis] - lo[colAxis], hi[rowAxis] - lo[rowAxis], 1.0});
  const double step = extent / size;
  const double c0 = 0.5 * (lo[colAxis] + hi[colAxis]), r0 = 0.5 * (lo[rowAxis] + hi[rowAxis]);
  const measure::LinearSampler sampler(ct, -1024);
  QImage img(size, size, QImage::Format_RGB32);
  const double black = level - window / 2, scale = 255.0 / std::max(1e-6, window);
  for (int y = 0; y < size; ++y) {
    auto* line = reinterpret_cast<QRgb*>(img.scanLine(y));
    for (int xx = 0; xx < size; ++xx) {
      Vec3 w = pointMm;
      w[colAxis] = c0 + (xx + 0.5 - size / 2.0) * step;
      const double r = (y + 0.5 - size / 2.0) * step;
      w[rowAxis] = rowDown ? r0 + r : r0 - r;
      const int v = static_cast<int>(std::clamp((sampler.at(w) - black) * scale, 0.0, 255.0));
      line[xx] = qRgb(v, v, v);
    }
  }
  // The cross at the point.
  QPainter p(&img);
  p.setRenderHint(QPainter::Antialiasing);
  const double px = (pointMm[colAxis] - c0) / step + size / 2.0;
  const double py = (rowDown ? pointMm[rowAxis] - r0 : r0 - pointMm[rowAxis]) / step + size / 2.0;
  p.setPen(QPen(QColor(255, 220, 0), 2));
  const double gap = size / 40.0, arm = size / 12.0;
  p.drawLine(QPointF(px - arm, py), QPointF(px - gap, py));
  p.drawLine(QPointF(px + gap, py), QPointF(px + arm, py));
  p.drawLine(QPointF(px, py - arm), QPointF(px, py - gap));
  p.drawLine(QPointF(px, py + gap), QPointF(px, py + arm));
  return img;
}

void requireOpenGl(const char* what) {
  // VTK's X11 window aborts the process when it cannot open the display: ask first.
  auto probe = vtkSmartPointer<vtkRenderWindow>::New();
  const char* display = std::getenv("DISPLAY");
  if (std::string(probe->GetClassName()) == "vtkXOpenGLRenderWindow" && (!display || !*display))
    throw Error(std::string(what) +
                " needs an OpenGL context: set DISPLAY (a display or Xvfb, e.g. xvfb-run)");
}

struct OverviewRenderer::Impl {
  vtkSmartPointer<vtkRenderer> renderer;
  vtkSmartPointer<vtkRenderWindow> window;
  std::vector<vtkSmartPointer<vtkSphereSource>> spheres;
  std::vector<vtkSmartPointer<vtkActor>> sphereActors;
  std::vector<Vec3> markers;
  bool empty = true;
};

OverviewRenderer::OverviewRenderer(vtkPolyData* surface, const std::vector<Vec3>& path,
                                   const std::vector<Vec3>& markers)
    : impl_(std::make_unique<Impl>()) {
  requireGuiApplication("the overview image");
  requireOpenGl("the overview image");
  impl_->markers = markers;
  auto& renderer = impl_->renderer;
  renderer = vtkSmartPointer<vtkRenderer>::New();
  renderer->SetBackground(1, 1, 1);
  if (surface && surface->GetNumberOfPoints() > 0) {
    auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
    mapper->SetInputData(surface);
    mapper->ScalarVisibilityOff();
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    actor->GetProperty()->SetColor(0.85, 0.6, 0.5);
    actor->GetProperty()->SetOpacity(0.35);
    renderer->AddActor(actor);
  }
  if (path.size() >= 2) {
    auto points = vtkSmartPointer<vtkPoints>::New();
    auto line = vtkSmartPointer<vtkCellArray>::New();
    line->InsertNextCell(static_cast<vtkIdType>(path.size()));
    for (const Vec3& q : path) line->InsertCellPoint(points->InsertNextPoint(q[0], q[1], q[2]));
    auto poly = vtkSmartPointer<vtkPolyData>::New();
    poly->SetPoints(points);
    poly->SetLines(line);
    auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
    mapper->SetInputData(poly);
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    actor->GetProperty()->SetColor(0.1, 0.4, 0.9);
    actor->GetProperty()->SetLineWidth(3);
    renderer->AddActor(actor);
  }
  for (const Vec3& m : markers) {
    auto sphere = vtkSmartPointer<vtkSphereSource>::New();
    sphere->SetCenter(m[0], m[1], m[2]);
    sphere->SetRadius(3);
    auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
    mapper->SetInputConnection(sphere->GetOutputPort());
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    actor->GetProperty()->SetColor(0.9, 0.1, 0.1);
    renderer->AddActor(actor);
    impl_->spheres.push_back(sphere);
    impl_->sphereActors.push_back(actor);
  }
  impl_->empty = renderer->GetActors()->GetNumberOfItems() == 0;
  if (impl_->empty) return;
  // Seen from anterior (LPS: the camera on -y looking along +y), superior (+z) up.
  vtkCamera* cam = renderer->GetActiveCamera();
  cam->SetFocalPoint(0, 0, 0);
  cam->SetPosition(0, -1, 0);
  cam->SetViewUp(0, 0, 1);
  renderer->ResetCamera();
  impl_->window = vtkSmartPointer<vtkRenderWindow>::New();
  impl_->window->SetOffScreenRendering(1);
  impl_->window->AddRenderer(renderer);
}

OverviewRenderer::~OverviewRenderer() = default;

QImage OverviewRenderer::render(int highlight, int size) {
  if (impl_->empty) return {};
  for (std::size_t i = 0; i < impl_->spheres.size(); ++i) {
    const bool h = static_cast<int>(i) == highlight;
    impl_->spheres[i]->SetRadius(h ? 4.5 : 3);
    impl_->sphereActors[i]->GetProperty()->SetColor(h ? 1.0 : 0.9, h ? 0.8 : 0.1, 0.1);
  }
  vtkRenderer* renderer = impl_->renderer;
  impl_->window->SetSize(size, size);
  impl_->window->Render();
  auto grab = vtkSmartPointer<vtkWindowToImageFilter>::New();
  grab->SetInput(impl_->window);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  grab->Update();
  vtkImageData* out = grab->GetOutput();
  int dims[3];
  out->GetDimensions(dims);
  if (dims[0] != size || dims[1] != size)
    throw Error("overview image: no OpenGL context for offscreen rendering (is a display set?)");
  QImage img(size, size, QImage::Format_RGB888);
  const auto* src = static_cast<const std::uint8_t*>(out->GetScalarPointer());
  for (int y = 0; y < size; ++y)  // VTK's rows start at the bottom
    std::memcpy(img.scanLine(y), src + static_cast<std::size_t>(size - 1 - y) * size * 3,
                static_cast<std::size_t>(size) * 3);
  // The markers' numbers beside them, projected with the render's camera.
  QPainter p(&img);
  p.setRenderHint(QPainter::Antialiasing);
  QFont font = p.font();
  font.setPixelSize(std::max(10, size / 32));
  font.setBold(true);
  p.setFont(font);
  for (std::size_t i = 0; i < impl_->markers.size(); ++i) {
    const Vec3& m = impl_->markers[i];
    renderer->SetWorldPoint(m[0], m[1], m[2], 1);
    renderer->WorldToDisplay();
    double d[3];
    renderer->GetDisplayPoint(d);
    const QPointF at(d[0] + 6, size - 1 - d[1] - 6);
    p.setPen(QPen(Qt::white, 3));
    p.drawText(at, QString::number(i + 1));
    p.setPen(static_cast<int>(i) == highlight ? QColor(200, 0, 0) : QColor(20, 20, 20));
    p.drawText(at, QString::number(i + 1));
  }
  p.end();
  return img.convertToFormat(QImage::Format_RGB32);
}

}  // namespace detail

namespace {

// Whether the lumen is contrast-filled (bright) rather than air: the CT's median along the path.
render::LumenPreset presetFor(const Volume& ct, const std::vector<Vec3>& path) {
  if (path.empty()) return render::LumenPreset::Air;
  const measure::LinearSampler sampler(ct, -1024);
  std::vector<double> v;
  for (const Vec3& q : path) v.push_back(sampler.at(q));
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2] > 0 ? render::LumenPreset::Contrast : render::LumenPreset::Air;
}

}  // namespace

int renderMissingImages(ReportInput& in, const ReportOptions& o, const Progress::Range& progress) {
  using detail::encodePng;
  // The surface for the overview: the study's, else extracted from the lumen (or the mask).
  if (!in.surface && (in.lumen || in.mask)) {
    progress.setMessage("extracting the organ's surface");
    surface::SurfaceOptions so;
    const Volume* source = in.lumen.get();
    Volume selected;
    if (!source) {
      selected = measure::selectLabel(*in.mask, in.label);
      source = &selected;
    }
    // Every second voxel of a large grid: the overview is a small picture, not a measurement.
    so.reduction =
        std::max<std::int64_t>({source->geometry().dimensions[0], source->geometry().dimensions[1],
                                source->geometry().dimensions[2]}) > 200
            ? 2
            : 1;
    in.surface = surface::extractSurface(*source, so, progress.sub(0, 0.2)).mesh;
  }
  std::vector<Vec3> markers;
  for (const auto& f : in.findings) markers.push_back(f.pointMm);
  const std::vector<Vec3> path = in.hasPath ? in.path.pointsMm : std::vector<Vec3>{};
  progress.setMessage("rendering the overview");
  // One scene for the report's overview and every finding's (its marker enlarged).
  detail::OverviewRenderer overviews(in.surface, path, markers);
  // Nothing to show (no surface, path or finding): no overview.
  if (const QImage overview = overviews.render(-1, o.overviewSize); !overview.isNull())
    in.overviewPng = encodePng(overview);
  std::unique_ptr<render::EndoscopicRenderer> endoscope;
  int added = 0;
  for (std::size_t i = 0; i < in.findings.size(); ++i) {
    progress.throwIfCanceled();
    progress.setFraction(0.2 + 0.8 * i / in.findings.size());
    FindingData& f = in.findings[i];
    if (!f.keyImages.empty() || !in.ct) continue;
    progress.setMessage("rendering the key images of finding " + std::to_string(i + 1));
    const int size = o.keyImageSize;
    if (f.hasCamera) {
      if (!endoscope) detail::requireOpenGl("the endoscopic key image");
      if (!endoscope) endoscope = std::make_unique<render::EndoscopicRenderer>(*in.ct);
      render::FrameOptions fo;
      fo.width = fo.height = size;
      fo.fieldOfViewDeg = std::clamp(f.camera.fieldOfViewDeg, 30.0, 140.0);
      fo.preset = presetFor(*in.ct, path);
      std::optional<nav::Camera> cam;
      try {
        cam = nav::Camera::looking(nav::toGlm(f.camera.positionMm), nav::toGlm(f.camera.forward),
                                   nav::toGlm(f.camera.up));
      } catch (const Error&) {
        // A degenerate pose (up along the view): the finding keeps its other key images.
      }
      if (cam) {
        const render::Frame frame = endoscope->render(*cam, fo);
        const QImage img(frame.rgb.data(), frame.width, frame.height, frame.width * 3,
                         QImage::Format_RGB888);
        f.keyImages.push_back({"endoscopic", encodePng(img.copy())});
      }
    }
    const char* views[] = {"axial", "coronal", "sagittal"};
    for (int a = 0; a < 3; ++a)
      f.keyImages.push_back(
          {views[a], encodePng(detail::sliceImage(*in.ct, f.pointMm, a, size, o.window, o.level))});
    if (const QImage overview = overviews.render(static_cast<int>(i), size); !overview.isNull())
      f.keyImages.push_back({"overview", encodePng(overview)});
    added += static_cast<int>(f.keyImages.size());
  }
  progress.setFraction(1);
  return added;
}

}  // namespace viren::report
