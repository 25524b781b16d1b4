#pragma once
// Shared by the report logic's sources: PNG encoding, the plot and the images rendered for a
// report (ReportImages.cpp), the HTML body used by both the HTML page and the PDF.

#include <QImage>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "viren/core/Vec3.h"
#include "viren/core/Volume.h"
#include "viren/measure/Profile.h"
#include "viren/report/Report.h"

namespace viren::report::detail {

/// PNG bytes of `image` (viren::Error when it cannot be encoded).
std::string encodePng(const QImage& image);
/// The image of PNG bytes (null when they do not decode).
QImage decodePng(const std::string& png);

/// Throws viren::Error when no QGuiApplication exists (text layout needs its fonts).
void requireGuiApplication(const char* what);

/// The lumen profile plot: equivalent diameter (left axis) and area (right axis) against arc
/// length, the stenoses' extents shaded, the findings' locations marked with their numbers.
QImage profilePlot(const measure::LumenProfile& profile, const std::vector<FindingRow>& findings,
                   int width = 900, int height = 340);

/// The slice through `pointMm` in world orientation (axis 0: axial, the plane of constant z;
/// 1: coronal, constant y; 2: sagittal, constant x) over the volume's whole extent, windowed,
/// with a cross at the point, in a square image of `size` pixels.
QImage sliceImage(const Volume& ct, const Vec3& pointMm, int axis, int size, double window,
                  double level);

/// Throws viren::Error when offscreen OpenGL cannot work here (an X11 build without DISPLAY).
void requireOpenGl(const char* what);

/// The overview: the organ's surface, the path and numbered markers, seen from anterior; one
/// scene rendered as often as asked (the report's overview, each finding's). Needs an OpenGL
/// context (viren::Error otherwise).
class OverviewRenderer {
 public:
  OverviewRenderer(vtkPolyData* surface, const std::vector<Vec3>& path,
                   const std::vector<Vec3>& markers);
  ~OverviewRenderer();
  /// The image of `size` pixels with the marker at `highlight` enlarged (-1: none); a null image
  /// when there is nothing to show.
  QImage render(int highlight, int size);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The report's body (no <html> or <head>): `imageSource` gives an image's src attribute from its
/// PNG bytes (a data URI for the page, a resource name for the PDF).
std::string htmlBody(const ReportContent& content,
                     const std::function<std::string(const std::string& png)>& imageSource);

/// `text` with &, <, >, " and ' escaped, line breaks as <br>.
std::string escapeHtml(const std::string& text);

}  // namespace viren::report::detail
