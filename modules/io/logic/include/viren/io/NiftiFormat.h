#pragma once
/// \file NiftiFormat.h
/// NIfTI-1 and NIfTI-2 volumes (.nii, .nii.gz, .hdr/.img pairs). NIfTI world coordinates are
/// RAS; VirEn's are LPS, so x and y change sign on the way in and out.

#include <string>
#include <vector>

#include "viren/core/VolumeIO.h"

namespace viren::io {

/// Reads NIfTI-1 (348-byte header) and NIfTI-2 (540-byte header) in either byte order, single
/// file (.nii, .nii.gz) or header/image pair (.hdr + .img, optionally gzipped). Geometry comes
/// from the sform when sform_code > 0, else from the qform when qform_code > 0, else from pixdim
/// alone (as RAS axes, like ITK and 3D Slicer). scl_slope/scl_inter are applied (slope 0 means
/// none). Only 3D scalar volumes are read: axes beyond the third must have size 1.
class NiftiReader : public VolumeReader {
 public:
  std::string formatName() const override { return "NIfTI"; }
  std::vector<std::string> fileFilters() const override { return {"*.nii", "*.nii.gz", "*.hdr"}; }
  /// 2 when the (possibly gzipped) file holds a NIfTI-1/2 header with its magic, 1 for a
  /// .nii / .nii.gz / .hdr name, else 0.
  int canRead(const std::string& path) const override;
  Volume read(const std::string& path, const Progress::Range& progress,
              const ReadOptions& options = {}) const override;

  /// Reads a single-file NIfTI held in memory, gzipped or not (the fuzzing entry point). For a
  /// header of a .hdr/.img pair, `pairedImagePath` names the image file; when it is empty such
  /// headers are refused.
  static Volume readFromBuffer(const std::string& bytes, const std::string& pairedImagePath = {},
                               const Progress::Range& progress = nullProgress().range());
};

/// Writes NIfTI-1 single files: .nii, or .nii.gz (gzip). Both the sform and the qform are set
/// (code 1, scanner anatomical) from the volume's geometry, spatial units mm, slope 1.
/// Dimensions above 32767 cannot be stored in NIfTI-1 and are refused.
class NiftiWriter : public VolumeWriter {
 public:
  std::string formatName() const override { return "NIfTI"; }
  std::vector<std::string> extensions() const override { return {".nii", ".nii.gz"}; }
  void write(const Volume& volume, const std::string& path,
             const Progress::Range& progress) const override;

  /// The uncompressed .nii file (header, 4 empty extension bytes, voxels little-endian).
  static std::string encode(const Volume& volume);
  /// The 352-byte header (with the 4 extension bytes) that encode() starts with.
  static std::string encodeHeader(const Volume& volume);
};

}  // namespace viren::io
