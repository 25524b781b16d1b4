// The NIfTI-1 writer (split from NiftiFormat.cpp, the reader): a single-file .nii(.gz) with
// the qform and sform of the volume's geometry, written through AtomicFile.
#include "viren/io/NiftiFormat.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>

#include <nifti2_io.h>
#include "viren/io/ByteSource.h"

#include "viren/core/AtomicFile.h"
#include "viren/core/Error.h"
#include "viren/io/GzipStream.h"
#include "viren/io/HeaderGeometry.h"
#include "viren/io/HeaderText.h"
#include "viren/io/Inflate.h"
#include "viren/io/RawVoxels.h"

namespace viren::io {

namespace {

// sizeof_hdr of a NIfTI-1 header (the reader in NiftiFormat.cpp checks the same value).
constexpr int kNifti1HeaderSize = 348;

// The NIFTI_TYPE_* code written for each ScalarType; the fall-back after the switch only
// silences the missing-return warning.
int niftiDatatype(ScalarType t) {
  switch (t) {
    case ScalarType::UInt8:
      return 2;
    case ScalarType::Int8:
      return 256;
    case ScalarType::UInt16:
      return 512;
    case ScalarType::Int16:
      return 4;
    case ScalarType::UInt32:
      return 768;
    case ScalarType::Int32:
      return 8;
    case ScalarType::Float32:
      return 16;
    case ScalarType::Float64:
      return 64;
  }
  return 4;
}

template <typename T>
// Stores a header field little-endian at a fixed byte offset, whatever the host order.
void put(std::string& b, std::size_t offset, T v) {
  if (!hostIsLittleEndian()) swapBytes(&v, 1, static_cast<int>(sizeof(T)));
  std::memcpy(b.data() + offset, &v, sizeof(T));
}

/// Unit quaternion (b, c, d) of a proper rotation matrix (row-major), with a >= 0.
/// Shepperd's method: divide by the largest of the four diagonal combinations, so the square
/// root never approaches zero. NIfTI stores only b, c, d and recovers a = sqrt(1 - b^2 - c^2 -
/// d^2), hence a is made non-negative.
std::array<double, 3> quaternionOf(const double r[9]) {
  double a, b, c, d;
  const double trace = r[0] + r[4] + r[8];
  if (trace > 0) {
    const double s = 0.5 / std::sqrt(trace + 1.0);
    a = 0.25 / s;
    b = (r[7] - r[5]) * s;
    c = (r[2] - r[6]) * s;
    d = (r[3] - r[1]) * s;
  } else if (r[0] > r[4] && r[0] > r[8]) {
    const double s = 2.0 * std::sqrt(1.0 + r[0] - r[4] - r[8]);
    a = (r[7] - r[5]) / s;
    b = 0.25 * s;
    c = (r[1] + r[3]) / s;
    d = (r[2] + r[6]) / s;
  } else if (r[4] > r[8]) {
    const double s = 2.0 * std::sqrt(1.0 + r[4] - r[0] - r[8]);
    a = (r[2] - r[6]) / s;
    b = (r[1] + r[3]) / s;
    c = 0.25 * s;
    d = (r[5] + r[7]) / s;
  } else {
    const double s = 2.0 * std::sqrt(1.0 + r[8] - r[0] - r[4]);
    a = (r[3] - r[1]) / s;
    b = (r[2] + r[6]) / s;
    c = (r[5] + r[7]) / s;
    d = 0.25 * s;
  }
  if (a < 0) {
    b = -b;
    c = -c;
    d = -d;
  }
  return {b, c, d};
}

}  // namespace

// Header and voxels in one buffer (tests, small volumes); write() streams instead.
std::string NiftiWriter::encode(const Volume& volume) {
  return encodeHeader(volume) + volumeBytesLittleEndian(volume);
}

// Always NIfTI-1 "n+1", the version every tool reads; dim is int16 there, hence the 32767
// limit. The header is 352 bytes: 348 plus the zero extension flag.
std::string NiftiWriter::encodeHeader(const Volume& volume) {
  const ImageGeometry& g = volume.geometry();
  for (int a = 0; a < 3; ++a)
    if (g.dimensions[a] < 1 || g.dimensions[a] > 32767)
      throw IoError("NIfTI-1 stores dimensions up to 32767; axis " + std::to_string(a) + " has " +
                    std::to_string(g.dimensions[a]));
  if (!volume.data()) throw IoError("NIfTI: cannot write an empty volume");
  const ScalarType t = volume.scalarType();
  std::string b(352, '\0');
  put<std::int32_t>(b, 0, kNifti1HeaderSize);
  put<std::int16_t>(b, 40, 3);
  for (int i = 0; i < 3; ++i)
    put<std::int16_t>(b, 42 + 2 * i, static_cast<std::int16_t>(g.dimensions[i]));
  for (int i = 4; i < 8; ++i) put<std::int16_t>(b, 40 + 2 * i, 1);
  put<std::int16_t>(b, 70, static_cast<std::int16_t>(niftiDatatype(t)));
  put<std::int16_t>(b, 72, static_cast<std::int16_t>(8 * scalarTypeSize(t)));

  // RAS rotation and steps: A = diag(-1,-1,1) * D * diag(spacing), translation likewise.
  double r[9];
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 3; ++col)
      r[row * 3 + col] = (row < 2 ? -1.0 : 1.0) * g.direction[row * 3 + col];
  const double ras[3] = {-g.origin[0], -g.origin[1], g.origin[2]};
  const double det = r[0] * (r[4] * r[8] - r[5] * r[7]) - r[1] * (r[3] * r[8] - r[5] * r[6]) +
                     r[2] * (r[3] * r[7] - r[4] * r[6]);
  double qfac = 1.0;
  double rq[9];
  std::copy(r, r + 9, rq);
  if (det < 0) {  // left-handed: the qform stores it as qfac = -1 on the third axis
    qfac = -1.0;
    for (int row = 0; row < 3; ++row) rq[row * 3 + 2] = -rq[row * 3 + 2];
  }
  put<float>(b, 76, static_cast<float>(qfac));
  for (int i = 0; i < 3; ++i) put<float>(b, 80 + 4 * i, static_cast<float>(g.spacing[i]));
  put<float>(b, 92, 1.0f);
  put<float>(b, 108, 352.0f);  // vox_offset
  put<float>(b, 112, 1.0f);    // scl_slope
  put<float>(b, 116, 0.0f);    // scl_inter
  b[123] = 2;                  // xyzt_units: mm
  const std::string desc = volume.metadata().seriesDescription.substr(0, 79);
  std::memcpy(b.data() + 148, desc.data(), desc.size());
  // Both qform and sform hold the same transform, so readers that prefer either agree.
  put<std::int16_t>(b, 252, 1);  // qform_code: scanner anatomical
  put<std::int16_t>(b, 254, 1);  // sform_code
  // The quaternion encodes the proper rotation rq; the mirror of a left-handed volume is in
  // qfac. The sform (srow) stores the full matrix r scaled by the spacing.
  const auto q = quaternionOf(rq);
  for (int i = 0; i < 3; ++i) put<float>(b, 256 + 4 * i, static_cast<float>(q[i]));
  for (int i = 0; i < 3; ++i) put<float>(b, 268 + 4 * i, static_cast<float>(ras[i]));
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col)
      put<float>(b, 280 + 16 * row + 4 * col,
                 static_cast<float>(r[row * 3 + col] * g.spacing[col]));
    put<float>(b, 280 + 16 * row + 12, static_cast<float>(ras[row]));
  }
  // The magic of a single-file NIfTI-1 (header and voxels in one .nii).
  std::memcpy(b.data() + 344, "n+1\0", 4);
  // Bytes 348..351: extension flag, all zero (no extensions).
  return b;
}

// Written through an AtomicFile: a failed or canceled write leaves an existing file intact.
// For .nii.gz the header and voxels share one gzip member stream, which
// writeVoxelsLittleEndian finishes; commit() syncs and renames.
void NiftiWriter::write(const Volume& volume, const std::string& path,
                        const Progress::Range& progress) const {
  progress.setMessage("Writing " + path);
  const std::string head = encodeHeader(volume);
  AtomicFile out(path);
  if (hasExtension(path, ".gz")) {
    GzipMemberWriter gz(out);
    gz.write(head.data(), head.size());
    writeVoxelsLittleEndian(volume, out, true, progress, &gz);
  } else {
    out.write(head);
    writeVoxelsLittleEndian(volume, out, false, progress);
  }
  out.commit();
  progress.setFraction(1.0);
}

}  // namespace viren::io
