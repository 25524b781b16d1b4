#include "viren/render/EndoscopicRenderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>

#include <vtkCamera.h>
#include <vtkColorTransferFunction.h>
#include <vtkExtractVOI.h>
#include <vtkGPUVolumeRayCastMapper.h>
#include <vtkImageData.h>
#include <vtkMatrix4x4.h>
#include <vtkPNGWriter.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>
#include <vtkWindowToImageFilter.h>

#include <vtkUnsignedCharArray.h>
#include "viren/core/AtomicFile.h"
#include "viren/core/Error.h"

namespace viren::render {

// The renderer's VTK objects stay behind the pimpl so that the public header need not pull in
// VTK's rendering headers.
struct EndoscopicRenderer::Impl {
  std::unique_ptr<EndoscopicVolume> volume;
  vtkSmartPointer<vtkRenderer> renderer;
  vtkSmartPointer<vtkRenderWindow> window;
};

namespace {

// Transfer functions over CT values in HU. The lumen (air or contrast blood) must be
// transparent and the wall opaque, the opposite of an overview rendering: the camera sits inside
// the lumen.
void applyPreset(vtkVolumeProperty* p, LumenPreset preset) {
  auto color = vtkSmartPointer<vtkColorTransferFunction>::New();
  auto opacity = vtkSmartPointer<vtkPiecewiseFunction>::New();
  // The ramp's ends are the preset's (LumenPreset.h, shared with the unfolded views).
  const LumenWall wall = lumenWall(preset);
  if (preset == LumenPreset::Air) {
    // Air (below about -700 HU) transparent; the mucosa and wall (-500 HU and up) opaque,
    // coloured like tissue.
    opacity->AddPoint(-1024, 0.0);
    opacity->AddPoint(wall.lumenHu, 0.0);
    opacity->AddPoint(wall.wallHu, 0.6);
    opacity->AddPoint(3000, 0.9);
    color->AddRGBPoint(-1024, 0.0, 0.0, 0.0);
    color->AddRGBPoint(-600, 0.75, 0.45, 0.40);
    color->AddRGBPoint(0, 0.90, 0.62, 0.55);
    color->AddRGBPoint(400, 1.0, 0.95, 0.85);
  } else {
    // Contrast blood (about 200 HU and more) transparent; the vessel wall and soft tissue
    // (below about 150 HU) opaque.
    opacity->AddPoint(-1024, 0.9);
    opacity->AddPoint(wall.wallHu, 0.9);
    opacity->AddPoint(wall.lumenHu, 0.0);
    opacity->AddPoint(3000, 0.0);
    color->AddRGBPoint(-1024, 0.3, 0.2, 0.2);
    color->AddRGBPoint(40, 0.85, 0.45, 0.40);
    color->AddRGBPoint(150, 0.95, 0.75, 0.65);
  }
  // Shading (lit by the scalar gradient) is what shows the wall's folds from inside; without it a
  // wall of uniform density would render as a flat colour.
  p->SetColor(color);
  p->SetScalarOpacity(opacity);
  p->SetInterpolationTypeToLinear();
  p->ShadeOn();
  p->SetAmbient(0.25);
  p->SetDiffuse(0.7);
  p->SetSpecular(0.3);
  p->SetSpecularPower(20);
}

}  // namespace

EndoscopicVolume::EndoscopicVolume(const Volume& ct) : geometry_(ct.geometry()) {
  const ImageGeometry& g = geometry_;
  if (!ct.data() || g.voxelCount() <= 0) throw Error("endoscopic view: the volume is empty");
  // The voxels (shared, not copied) with the spacing; origin and direction go to the matrix.
  image_ = vtkSmartPointer<vtkImageData>::New();
  image_->ShallowCopy(ct.image());
  // The prop's matrix carries origin and direction, so the image itself stays axis-aligned at 0
  // with its spacing, a subvolume cut from it needs no transform of its own, and oblique or
  // mirrored grids still land in world LPS mm.
  image_->SetOrigin(0, 0, 0);
  image_->SetSpacing(g.spacing.data());
  image_->SetDirectionMatrix(1, 0, 0, 0, 1, 0, 0, 0, 1);
  // The fine ray step is half the smallest spacing (Nyquist along the finest axis).
  minSpacing_ = std::min({g.spacing[0], g.spacing[1], g.spacing[2]});
  auto m = vtkSmartPointer<vtkMatrix4x4>::New();
  // Row-major direction from ImageGeometry (column c is index axis c in world), then the origin as
  // translation: index * spacing -> world LPS mm.
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m->SetElement(r, c, g.direction[r * 3 + c]);
    m->SetElement(r, 3, g.origin[r]);
  }
  mapper_ = vtkSmartPointer<vtkGPUVolumeRayCastMapper>::New();
  mapper_->SetInputData(image_);
  // The sample distance is chosen by the view (fine at rest, coarse while moving); VTK's automatic
  // adjustment would change it behind the adaptive refinement's back.
  mapper_->AutoAdjustSampleDistancesOff();
  mapper_->SetSampleDistance(static_cast<float>(fineSampleDistance()));
  property_ = vtkSmartPointer<vtkVolumeProperty>::New();
  applyPreset(property_, preset_);
  volume_ = vtkSmartPointer<vtkVolume>::New();
  volume_->SetMapper(mapper_);
  volume_->SetProperty(property_);
  volume_->SetUserMatrix(m);
}

EndoscopicVolume::~EndoscopicVolume() = default;
vtkVolume* EndoscopicVolume::prop() const { return volume_; }
vtkGPUVolumeRayCastMapper* EndoscopicVolume::mapper() const { return mapper_; }

void EndoscopicVolume::setPreset(LumenPreset p) {
  if (p == preset_) return;
  preset_ = p;
  applyPreset(property_, p);
}

void EndoscopicVolume::setSampleDistance(double mm) {
  // 0 or a negative step means "the fine default", as in FrameOptions.
  mapper_->SetSampleDistance(static_cast<float>(mm > 0 ? mm : fineSampleDistance()));
}

void EndoscopicVolume::setSubvolumeSize(double edgeMm) {
  edgeMm = std::max(0.0, edgeMm);
  if (edgeMm == subEdge_) return;
  subEdge_ = edgeMm;
  subValid_ = false;
  // Back to the whole image; a later non-zero edge extracts a new box on the next followCamera.
  if (subEdge_ == 0) {
    sub_ = nullptr;
    mapper_->SetInputData(image_);
  }
}

bool EndoscopicVolume::followCamera(const nav::dvec3& p) {
  if (subEdge_ <= 0) return false;
  // Hysteresis: the box is only moved once the camera has gone a quarter edge from its centre, so
  // it still reaches at least a quarter edge ahead and the extraction does not run on every frame.
  if (subValid_) {
    const nav::dvec3 d = glm::abs(p - subCentre_);
    if (std::max({d.x, d.y, d.z}) < 0.25 * subEdge_) return false;
  }
  // The index box of the world cube around p (any direction matrix: the cube's 8 corners).
  const auto& dims = geometry_.dimensions;
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  const double h = 0.5 * subEdge_;
  // A world-axis cube maps to an oblique box in index space; the bounds of its eight corners give
  // the index box that contains it.
  for (int c = 0; c < 8; ++c) {
    const Vec3 w{p.x + ((c & 1) ? h : -h), p.y + ((c & 2) ? h : -h), p.z + ((c & 4) ? h : -h)};
    const Vec3 ijk = geometry_.worldToIndex(w);
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], ijk[a]);
      hi[a] = std::max(hi[a], ijk[a]);
    }
  }
  int ext[6];
  // Index extent, widened outwards to whole voxels and clamped to the grid.
  for (int a = 0; a < 3; ++a) {
    ext[2 * a] = static_cast<int>(std::clamp<double>(std::floor(lo[a]), 0, dims[a] - 1));
    ext[2 * a + 1] = static_cast<int>(std::clamp<double>(std::ceil(hi[a]), 0, dims[a] - 1));
  }
  // vtkExtractVOI keeps the voxels' indices (the extent is not shifted to 0), so the subvolume sits
  // in the same place under the prop's matrix as the whole image did.
  auto voi = vtkSmartPointer<vtkExtractVOI>::New();
  voi->SetInputData(image_);
  voi->SetVOI(ext);
  voi->Update();
  sub_ = voi->GetOutput();
  mapper_->SetInputData(sub_);
  subCentre_ = p;
  subValid_ = true;
  return true;
}

std::int64_t EndoscopicVolume::voxelsSent() const {
  vtkImageData* in = sub_ ? sub_.Get() : image_.Get();
  int d[3];
  in->GetDimensions(d);
  return static_cast<std::int64_t>(d[0]) * d[1] * d[2];
}

void placeCamera(vtkCamera* c, const nav::Camera& camera, double fov) {
  // The focal point's distance matters only for stereo (VTK derives the eye separation from it);
  // 20 mm is about the scale of a lumen, not a measured value.
  const nav::dvec3 p = camera.position, f = camera.position + 20.0 * camera.forward(),
                   u = camera.up();
  c->SetPosition(p.x, p.y, p.z);
  c->SetFocalPoint(f.x, f.y, f.z);
  c->SetViewUp(u.x, u.y, u.z);
  c->SetViewAngle(fov);
  c->SetClippingRange(0.1, 2000.0);  // the camera is inside the volume
}

EndoscopicRenderer::EndoscopicRenderer(const Volume& ct) : impl_(std::make_unique<Impl>()) {
  impl_->volume = std::make_unique<EndoscopicVolume>(ct);
  impl_->renderer = vtkSmartPointer<vtkRenderer>::New();
  impl_->renderer->AddVolume(impl_->volume->prop());
  impl_->renderer->SetBackground(0, 0, 0);
  // Offscreen: the CLI renders without a window on the screen (Xvfb or a headless GL context).
  impl_->window = vtkSmartPointer<vtkRenderWindow>::New();
  impl_->window->SetOffScreenRendering(1);
  impl_->window->AddRenderer(impl_->renderer);
}

EndoscopicRenderer::~EndoscopicRenderer() = default;

Frame EndoscopicRenderer::render(const nav::Camera& camera, const FrameOptions& o) {
  // Limits on the options: below 16 pixels a frame is useless, above 8192 the offscreen buffer
  // may exceed what the GL implementation allocates; past 140 degrees a perspective projection
  // stretches the rim of the image too much to read.
  if (o.width < 16 || o.height < 16 || o.width > 8192 || o.height > 8192)
    throw Error("endoscopic view: the size must be 16 to 8192 pixels per side");
  if (!(o.fieldOfViewDeg >= 30 && o.fieldOfViewDeg <= 140))
    throw Error("endoscopic view: the field of view must be 30 to 140 degrees");
  impl_->volume->setPreset(o.preset);
  impl_->volume->setSampleDistance(o.sampleDistanceMm);
  // Rays every n pixels; below 1 would cast more rays than there are pixels.
  impl_->volume->mapper()->SetImageSampleDistance(
      static_cast<float>(std::max(1.0, o.imageSampleDistance)));
  impl_->volume->setSubvolumeSize(o.subvolumeMm);
  placeCamera(impl_->renderer->GetActiveCamera(), camera, o.fieldOfViewDeg);
  impl_->window->SetSize(o.width, o.height);
  // The timing starts after the setup so it measures the subvolume extraction, the ray casting and
  // the read-back.
  const auto t0 = std::chrono::steady_clock::now();
  impl_->volume->followCamera(camera.position);  // the subvolume's extraction counts too
  impl_->window->Render();
  // Reading back the back buffer after Render() waits for the GPU to finish, so lastSeconds_ covers
  // the GPU's work, not just its submission.
  auto grab = vtkSmartPointer<vtkWindowToImageFilter>::New();
  grab->SetInput(impl_->window);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  grab->Update();
  lastSeconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  vtkImageData* img = grab->GetOutput();
  int dims[3];
  img->GetDimensions(dims);
  // Without an OpenGL context VTK logs an error rather than throwing and the grab does not come
  // back at the requested size; that mismatch is what is checked.
  if (dims[0] != o.width || dims[1] != o.height)
    throw Error("endoscopic view: no OpenGL context for offscreen rendering (is a display set?)");
  Frame out;
  out.width = dims[0];
  out.height = dims[1];
  out.rgb.resize(static_cast<std::size_t>(out.width) * out.height * 3);
  const auto* src = static_cast<const std::uint8_t*>(img->GetScalarPointer());
  // VTK's rows start at the bottom.
  for (int y = 0; y < out.height; ++y)
    std::memcpy(out.rgb.data() + static_cast<std::size_t>(y) * out.width * 3,
                src + static_cast<std::size_t>(out.height - 1 - y) * out.width * 3,
                static_cast<std::size_t>(out.width) * 3);
  return out;
}

void writePng(const Frame& frame, const std::string& path) {
  // Frame rows run from the top; vtkImageData's from the bottom, so the copy flips them back.
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetDimensions(frame.width, frame.height, 1);
  img->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  auto* dst = static_cast<std::uint8_t*>(img->GetScalarPointer());
  for (int y = 0; y < frame.height; ++y)
    std::memcpy(dst + static_cast<std::size_t>(frame.height - 1 - y) * frame.width * 3,
                frame.rgb.data() + static_cast<std::size_t>(y) * frame.width * 3,
                static_cast<std::size_t>(frame.width) * 3);
  // Encoded in memory, then written through AtomicFile (vtkPNGWriter does not report a full
  // disk).
  auto w = vtkSmartPointer<vtkPNGWriter>::New();
  w->WriteToMemoryOn();
  w->SetInputData(img);
  w->Write();
  vtkUnsignedCharArray* png = w->GetResult();
  if (w->GetErrorCode() != 0 || !png || png->GetNumberOfValues() == 0)
    throw Error("cannot encode the frame for " + path);
  writeFileAtomically(path, std::string_view(reinterpret_cast<const char*>(png->GetPointer(0)),
                                             static_cast<std::size_t>(png->GetNumberOfValues())));
}

}  // namespace viren::render
