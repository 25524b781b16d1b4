#include "logic/Surface.h"

#include <algorithm>
#include <cctype>
#include <cmath>

#include <vtkFlyingEdges3D.h>
#include <vtkImageData.h>
#include <vtkImageShrink3D.h>
#include <vtkMassProperties.h>
#include <vtkMatrix4x4.h>
#include <vtkOBJReader.h>
#include <vtkOBJWriter.h>
#include <vtkPLYReader.h>
#include <vtkPLYWriter.h>
#include <vtkPointData.h>
#include <vtkPolyDataNormals.h>
#include <vtkQuadricDecimation.h>
#include <vtkSTLReader.h>
#include <vtkSTLWriter.h>
#include <vtkTransform.h>
#include <vtkTransformPolyDataFilter.h>
#include <vtkTriangleFilter.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowedSincPolyDataFilter.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLPolyDataWriter.h>

#include "viren/core/Error.h"

namespace viren::surface {

namespace {

/// index -> world: origin + D diag(spacing) index.
vtkSmartPointer<vtkTransform> indexToWorld(const ImageGeometry& g) {
  auto m = vtkSmartPointer<vtkMatrix4x4>::New();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m->SetElement(r, c, g.direction[r * 3 + c] * g.spacing[c]);
    m->SetElement(r, 3, g.origin[r]);
  }
  auto t = vtkSmartPointer<vtkTransform>::New();
  t->SetMatrix(m);
  return t;
}

vtkSmartPointer<vtkPolyData> transformed(vtkPolyData* in, vtkTransform* t) {
  auto f = vtkSmartPointer<vtkTransformPolyDataFilter>::New();
  f->SetInputData(in);
  f->SetTransform(t);
  f->Update();
  vtkSmartPointer<vtkPolyData> out = f->GetOutput();
  return out;
}

std::string extensionOf(const std::string& path) {
  const auto dot = path.find_last_of('.');
  std::string e = dot == std::string::npos ? "" : path.substr(dot + 1);
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

}  // namespace

SurfaceResult extractSurface(const Volume& mask, const SurfaceOptions& o,
                             const Progress::Range& progress) {
  const ImageGeometry& g = mask.geometry();
  if (!mask.data() || g.voxelCount() <= 0) throw Error("surface: the mask is empty");
  if (o.reduction < 1 || o.reduction > 16) throw Error("surface: the reduction must be 1 to 16");
  if (o.smoothingIterations < 0 || o.smoothingIterations > 500)
    throw Error("surface: smoothing iterations must be 0 to 500");
  if (!(o.decimation >= 0 && o.decimation <= 0.95))
    throw Error("surface: the decimation must be between 0 and 0.95");
  // The organ as a 0/255 image in index space (spacing 1, origin 0).
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(static_cast<int>(g.dimensions[0]), static_cast<int>(g.dimensions[1]),
                       static_cast<int>(g.dimensions[2]));
  image->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  auto* dst = static_cast<std::uint8_t*>(image->GetScalarPointer());
  const std::int64_t n = g.voxelCount();
  std::int64_t voxels = 0;
  dispatchScalar(mask.scalarType(), const_cast<void*>(mask.data()), [&](auto* p) {
    for (std::int64_t v = 0; v < n; ++v) {
      // 0 / 255: a reduction's box average keeps the partial voxels (0..255), the level is 127.5.
      const bool in = o.label == 0 ? isObjectValue(p[v]) : static_cast<double>(p[v]) == o.label;
      dst[v] = in ? 255 : 0;
      voxels += in;
    }
  });
  if (voxels == 0)
    throw Error(o.label == 0 ? "surface: the mask has no object voxels"
                             : "surface: label " + std::to_string(o.label) + " is not in the mask");
  progress.setFraction(0.1);
  progress.throwIfCanceled();

  vtkSmartPointer<vtkImageData> input = image;
  if (o.reduction > 1) {
    auto shrink = vtkSmartPointer<vtkImageShrink3D>::New();
    shrink->SetInputData(image);
    shrink->SetShrinkFactors(o.reduction, o.reduction, o.reduction);
    shrink->AveragingOn();
    shrink->Update();
    input = shrink->GetOutput();
  }
  auto iso = vtkSmartPointer<vtkFlyingEdges3D>::New();
  iso->SetInputData(input);
  iso->SetValue(0, 127.5);
  iso->ComputeNormalsOff();
  iso->ComputeGradientsOff();
  iso->ComputeScalarsOff();
  iso->Update();
  progress.setFraction(0.4);
  progress.throwIfCanceled();

  // To world mm before smoothing and decimating (so both see true shapes on anisotropic grids).
  const auto toWorld = indexToWorld(g);
  vtkSmartPointer<vtkPolyData> mesh = transformed(iso->GetOutput(), toWorld);
  if (o.smoothingIterations > 0) {
    auto smooth = vtkSmartPointer<vtkWindowedSincPolyDataFilter>::New();
    smooth->SetInputData(mesh);
    smooth->SetNumberOfIterations(o.smoothingIterations);
    smooth->SetPassBand(o.passBand);
    smooth->NonManifoldSmoothingOn();
    smooth->NormalizeCoordinatesOn();
    smooth->BoundarySmoothingOff();
    smooth->FeatureEdgeSmoothingOff();
    smooth->Update();
    mesh = smooth->GetOutput();
  }
  progress.setFraction(0.7);
  progress.throwIfCanceled();
  if (o.decimation > 0) {
    auto dec = vtkSmartPointer<vtkQuadricDecimation>::New();
    dec->SetInputData(mesh);
    dec->SetTargetReduction(o.decimation);
    dec->VolumePreservationOn();
    dec->Update();
    mesh = dec->GetOutput();
  }
  auto normals = vtkSmartPointer<vtkPolyDataNormals>::New();
  normals->SetInputData(mesh);
  normals->SplittingOff();
  normals->ConsistencyOn();
  normals->AutoOrientNormalsOn();
  normals->Update();
  SurfaceResult r;
  r.mesh = normals->GetOutput();
  auto mass = vtkSmartPointer<vtkMassProperties>::New();
  auto tri = vtkSmartPointer<vtkTriangleFilter>::New();
  tri->SetInputData(r.mesh);
  mass->SetInputConnection(tri->GetOutputPort());
  mass->Update();
  r.areaMm2 = mass->GetSurfaceArea();
  r.volumeMl = mass->GetVolume() / 1000.0;
  r.triangles = r.mesh->GetNumberOfPolys();
  if (o.indexSpace) {
    auto back = vtkSmartPointer<vtkTransform>::New();
    back->DeepCopy(toWorld);
    back->Inverse();
    r.mesh = transformed(r.mesh, back);
  }
  progress.setFraction(1.0);
  return r;
}

void writeSurface(vtkPolyData* mesh, const std::string& path) {
  const std::string e = extensionOf(path);
  int ok = 0;
  if (e == "stl") {
    auto w = vtkSmartPointer<vtkSTLWriter>::New();
    w->SetFileName(path.c_str());
    w->SetInputData(mesh);
    w->SetFileTypeToBinary();
    ok = w->Write();
  } else if (e == "obj") {
    auto w = vtkSmartPointer<vtkOBJWriter>::New();
    w->SetFileName(path.c_str());
    w->SetInputData(mesh);
    ok = w->Write();
  } else if (e == "ply") {
    auto w = vtkSmartPointer<vtkPLYWriter>::New();
    w->SetFileName(path.c_str());
    w->SetInputData(mesh);
    w->SetFileTypeToBinary();
    ok = w->Write();
  } else if (e == "vtp") {
    auto w = vtkSmartPointer<vtkXMLPolyDataWriter>::New();
    w->SetFileName(path.c_str());
    w->SetInputData(mesh);
    w->SetDataModeToBinary();
    ok = w->Write();
  } else {
    throw Error("surface: cannot write '" + path + "': use .stl, .obj, .ply or .vtp");
  }
  if (!ok) throw Error("surface: writing '" + path + "' failed");
}

vtkSmartPointer<vtkPolyData> readSurface(const std::string& path) {
  const std::string e = extensionOf(path);
  vtkSmartPointer<vtkPolyData> out;
  auto run = [&](auto reader) {
    reader->SetFileName(path.c_str());
    reader->Update();
    out = reader->GetOutput();
  };
  if (e == "stl") run(vtkSmartPointer<vtkSTLReader>::New());
  else if (e == "obj") run(vtkSmartPointer<vtkOBJReader>::New());
  else if (e == "ply") run(vtkSmartPointer<vtkPLYReader>::New());
  else if (e == "vtp") run(vtkSmartPointer<vtkXMLPolyDataReader>::New());
  else throw Error("surface: cannot read '" + path + "'");
  if (!out || out->GetNumberOfPoints() == 0) throw Error("surface: '" + path + "' holds no mesh");
  return out;
}

}  // namespace viren::surface
