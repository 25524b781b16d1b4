#include "viren/surface/Surface.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include <vtkCellArray.h>
#include <vtkFlyingEdges3D.h>
#include <vtkImageData.h>
#include <vtkImageShrink3D.h>
#include <vtkMassProperties.h>
#include <vtkMatrix4x4.h>
#include <vtkOBJReader.h>
#include <vtkPLYReader.h>
#include <vtkPointData.h>
#include <vtkPolyDataNormals.h>
#include <vtkQuadricDecimation.h>
#include <vtkSTLReader.h>
#include <vtkTransform.h>
#include <vtkTransformPolyDataFilter.h>
#include <vtkTriangleFilter.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowedSincPolyDataFilter.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLPolyDataWriter.h>

#include "viren/core/AtomicFile.h"
#include "viren/core/Error.h"

namespace viren::surface {

namespace {

/// index -> world: origin + D diag(spacing) index.
/// The full index-to-world affine, direction included. The mesh is built in index space and
/// mapped with this afterwards rather than handing VTK the geometry: not every VTK image filter
/// honours vtkImageData's direction matrix, and origin and spacing alone would put the mesh of
/// an oblique or mirrored volume in the wrong place.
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

// A new mesh: the filter does not modify its input.
vtkSmartPointer<vtkPolyData> transformed(vtkPolyData* in, vtkTransform* t) {
  auto f = vtkSmartPointer<vtkTransformPolyDataFilter>::New();
  f->SetInputData(in);
  f->SetTransform(t);
  f->Update();
  vtkSmartPointer<vtkPolyData> out = f->GetOutput();
  return out;
}

// Lower-case text after the last '.', "" when there is none.
std::string extensionOf(const std::string& path) {
  const auto dot = path.find_last_of('.');
  std::string e = dot == std::string::npos ? "" : path.substr(dot + 1);
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

}  // namespace

// Mask -> binary image -> optional box-average reduction -> flying edges at the half level ->
// world LPS mm -> windowed-sinc smoothing -> quadric decimation -> consistent normals. The
// option checks bound the run time (iterations) and keep decimation from collapsing the mesh.
// Runs on the caller's thread; the VTK objects are local, so separate calls share no
// state.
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
  // label 0 selects every object voxel (isObjectValue); another label selects only voxels of
  // that value, for multi-label masks.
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
  // Half way between 0 and 255: the surface runs through the voxel boundary of the binary mask
  // (and through partial voxels in proportion after a reduction). Normals, gradients and scalars
  // are not needed: the normals are computed at the end, on the final mesh.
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
    // Windowed sinc (Taubin) smoothing hardly shrinks the mesh, unlike Laplacian smoothing, so the
    // volume measured below stays close to the mask's. NormalizeCoordinates keeps the filter
    // numerically stable for coordinates of hundreds of mm. Boundary vertices stay fixed (a mask
    // cut by the volume's edge keeps its rim); feature edges are not detected, so the staircase
    // creases of the voxel surface are smoothed like the rest.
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
    // Keeps the enclosed volume while removing triangles, so decimation does not change the
    // reported volume much.
    dec->VolumePreservationOn();
    dec->Update();
    mesh = dec->GetOutput();
  }
  auto normals = vtkSmartPointer<vtkPolyDataNormals>::New();
  normals->SetInputData(mesh);
  // No splitting at sharp edges (one normal per point, for smooth shading); consistent ordering
  // and outward orientation so that lighting and STL facet normals point out of the organ.
  normals->SplittingOff();
  normals->ConsistencyOn();
  normals->AutoOrientNormalsOn();
  normals->Update();
  SurfaceResult r;
  r.mesh = normals->GetOutput();
  // vtkMassProperties needs triangles; area in mm^2 and volume in mm^3 (/ 1000 = ml) because the
  // mesh is in world mm here.
  auto mass = vtkSmartPointer<vtkMassProperties>::New();
  auto tri = vtkSmartPointer<vtkTriangleFilter>::New();
  tri->SetInputData(r.mesh);
  mass->SetInputConnection(tri->GetOutputPort());
  mass->Update();
  r.areaMm2 = mass->GetSurfaceArea();
  r.volumeMl = mass->GetVolume() / 1000.0;
  r.triangles = r.mesh->GetNumberOfPolys();
  // Measures above stay in mm; only the returned mesh goes back to voxel indices, for callers
  // that want it there.
  if (o.indexSpace) {
    auto back = vtkSmartPointer<vtkTransform>::New();
    back->DeepCopy(toWorld);
    back->Inverse();
    r.mesh = transformed(r.mesh, back);
  }
  progress.setFraction(1.0);
  return r;
}

namespace {

/// The mesh as triangles (flying edges and decimation give triangles; strips or quads of other
/// sources are split).
vtkSmartPointer<vtkPolyData> triangles(vtkPolyData* mesh) {
  auto tri = vtkSmartPointer<vtkTriangleFilter>::New();
  tri->SetInputData(mesh);
  tri->PassVertsOff();
  tri->PassLinesOff();
  tri->Update();
  return tri->GetOutput();
}

template <typename T>
// Appends the bytes of `v` in host order (the encoders assume a little-endian host).
void append(std::string& out, T v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}

/// Binary STL (little-endian: this code runs on little-endian hosts only, as VTK's does).
std::string encodeStl(vtkPolyData* mesh) {
  vtkSmartPointer<vtkPolyData> t = triangles(mesh);
  const vtkIdType n = t->GetNumberOfPolys();
  std::string out(80, '\0');
  const char title[] = "VirEn Workstation surface (world LPS mm)";
  std::memcpy(out.data(), title, sizeof title - 1);
  // Binary STL: an 80-byte header (which must not start with "solid", or readers take it for
  // ASCII STL), a uint32 triangle count, then 50 bytes per triangle: normal, three vertices (12
  // floats) and a 16-bit attribute count.
  out.reserve(84 + 50 * static_cast<std::size_t>(n));
  append<std::uint32_t>(out, static_cast<std::uint32_t>(n));
  vtkCellArray* polys = t->GetPolys();
  vtkIdType npts = 0;
  const vtkIdType* ids = nullptr;
  for (polys->InitTraversal(); polys->GetNextCell(npts, ids);) {
    double p[3][3];
    for (int k = 0; k < 3; ++k) t->GetPoint(ids[k], p[k]);
    const double u[3] = {p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]};
    const double w[3] = {p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]};
    double nrm[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
                     u[0] * w[1] - u[1] * w[0]};
    const double len = std::sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
    // The facet normal from the winding (right-hand rule); degenerate triangles get a zero normal,
    // which STL readers accept.
    for (double& c : nrm) c = len > 0 ? c / len : 0;
    for (double c : nrm) append<float>(out, static_cast<float>(c));
    for (auto& q : p)
      for (double c : q) append<float>(out, static_cast<float>(c));
    append<std::uint16_t>(out, 0);
  }
  return out;
}

/// Wavefront OBJ: vertices, normals when the mesh has them, triangles (1-based indices).
std::string encodeObj(vtkPolyData* mesh) {
  vtkSmartPointer<vtkPolyData> t = triangles(mesh);
  std::string out = "# VirEn Workstation surface (world LPS mm)\n";
  char line[160];
  for (vtkIdType i = 0; i < t->GetNumberOfPoints(); ++i) {
    double p[3];
    t->GetPoint(i, p);
    std::snprintf(line, sizeof line, "v %.9g %.9g %.9g\n", p[0], p[1], p[2]);
    out += line;
  }
  // Point normals share the vertex indices, hence the "f v//vn" form below.
  vtkDataArray* normals = t->GetPointData()->GetNormals();
  if (normals)
    for (vtkIdType i = 0; i < normals->GetNumberOfTuples(); ++i) {
      double n[3];
      normals->GetTuple(i, n);
      std::snprintf(line, sizeof line, "vn %.6g %.6g %.6g\n", n[0], n[1], n[2]);
      out += line;
    }
  vtkCellArray* polys = t->GetPolys();
  vtkIdType npts = 0;
  const vtkIdType* ids = nullptr;
  for (polys->InitTraversal(); polys->GetNextCell(npts, ids);) {
    const long long a = ids[0] + 1, b = ids[1] + 1, c = ids[2] + 1;
    if (normals)
      std::snprintf(line, sizeof line, "f %lld//%lld %lld//%lld %lld//%lld\n", a, a, b, b, c, c);
    else
      std::snprintf(line, sizeof line, "f %lld %lld %lld\n", a, b, c);
    out += line;
  }
  return out;
}

/// Binary little-endian PLY: float vertices (and normals when present), uchar/int triangles.
std::string encodePly(vtkPolyData* mesh) {
  vtkSmartPointer<vtkPolyData> t = triangles(mesh);
  vtkDataArray* normals = t->GetPointData()->GetNormals();
  const vtkIdType np = t->GetNumberOfPoints(), nf = t->GetNumberOfPolys();
  std::string out =
      "ply\nformat binary_little_endian 1.0\ncomment VirEn Workstation surface "
      "(world LPS mm)\nelement vertex " +
      std::to_string(np) + "\nproperty float x\nproperty float y\nproperty float z\n";
  if (normals) out += "property float nx\nproperty float ny\nproperty float nz\n";
  out += "element face " + std::to_string(nf) +
         "\nproperty list uchar int vertex_indices\nend_header\n";
  // 12 bytes per vertex (24 with normals) and 13 per face: a uchar count of 3 and three int32
  // indices.
  out.reserve(out.size() + static_cast<std::size_t>(np) * (normals ? 24 : 12) +
              static_cast<std::size_t>(nf) * 13);
  for (vtkIdType i = 0; i < np; ++i) {
    double p[3];
    t->GetPoint(i, p);
    for (double c : p) append<float>(out, static_cast<float>(c));
    if (normals) {
      double n[3];
      normals->GetTuple(i, n);
      for (double c : n) append<float>(out, static_cast<float>(c));
    }
  }
  vtkCellArray* polys = t->GetPolys();
  vtkIdType npts = 0;
  const vtkIdType* ids = nullptr;
  for (polys->InitTraversal(); polys->GetNextCell(npts, ids);) {
    append<std::uint8_t>(out, 3);
    for (int k = 0; k < 3; ++k) append<std::int32_t>(out, static_cast<std::int32_t>(ids[k]));
  }
  return out;
}

}  // namespace

// The format follows the extension. The whole file is held in memory once, which for a
// surface mesh is small compared with the volume it came from.
void writeSurface(vtkPolyData* mesh, const std::string& path) {
  // Every format is encoded in memory and written through AtomicFile: VTK's file writers do
  // not check their writes (a full disk gave a short .obj and .ply with success) and its XML
  // writer crashes when the disk fills.
  const std::string e = extensionOf(path);
  std::string bytes;
  if (e == "stl") {
    bytes = encodeStl(mesh);
  } else if (e == "obj") {
    bytes = encodeObj(mesh);
  } else if (e == "ply") {
    bytes = encodePly(mesh);
  } else if (e == "vtp") {
    auto w = vtkSmartPointer<vtkXMLPolyDataWriter>::New();
    w->WriteToOutputStringOn();
    w->SetInputData(mesh);
    w->SetDataModeToBinary();
    if (!w->Write()) throw Error("surface: encoding '" + path + "' failed");
    bytes = w->GetOutputString();
  } else {
    throw Error("surface: cannot write '" + path + "': use .stl, .obj, .ply or .vtp");
  }
  if (bytes.empty()) throw Error("surface: encoding '" + path + "' gave no data");
  writeFileAtomically(path, bytes);
}

// VTK's readers report failures through the error output rather than exceptions: an empty
// result is the only reliable sign of an unreadable file, hence the check after Update().
vtkSmartPointer<vtkPolyData> readSurface(const std::string& path) {
  const std::string e = extensionOf(path);
  vtkSmartPointer<vtkPolyData> out;
  auto run = [&](auto reader) {
    reader->SetFileName(path.c_str());
    reader->Update();
    out = reader->GetOutput();
  };
  if (e == "stl")
    run(vtkSmartPointer<vtkSTLReader>::New());
  else if (e == "obj")
    run(vtkSmartPointer<vtkOBJReader>::New());
  else if (e == "ply")
    run(vtkSmartPointer<vtkPLYReader>::New());
  else if (e == "vtp")
    run(vtkSmartPointer<vtkXMLPolyDataReader>::New());
  else
    throw Error("surface: cannot read '" + path + "'");
  if (!out || out->GetNumberOfPoints() == 0) throw Error("surface: '" + path + "' holds no mesh");
  return out;
}

}  // namespace viren::surface
