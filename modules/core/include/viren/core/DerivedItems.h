#pragma once
/// \file DerivedItems.h
/// Study items computed from a label map, shared by the modules that need them instead of each
/// preparing its own copy (as MITK's DataStorage keeps derived nodes under their source):
/// - LumenItem: the lumen a centerline was computed in (the mask's object with enclosed cavities
///   filled and small handles closed, cropped to its box), with the parameters that made it. The
///   navigation's collision field, the measurement and the coverage modules take it as it is.
/// - SurfaceItem: the triangle mesh of a lumen (marching cubes, world LPS mm), with its area and
///   the volume it encloses.
/// Their provenance names the item they were derived from (label map -> lumen -> surface), so the
/// study pane can show the derivation tree and closing a study removes them with their source.

#include <memory>
#include <string>

#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include "viren/core/StudyItem.h"
#include "viren/core/Volume.h"

namespace viren {

/// How a lumen was prepared from its mask (PATH.json "preparation").
struct LumenParameters {
  bool fillCavities = true;  ///< enclosed background filled
  double closeMm = 0;        ///< morphological closing radius in mm (0 = off)
  bool operator==(const LumenParameters& o) const {
    return fillCavities == o.fillCavities && closeMm == o.closeMm;
  }
};

class LumenItem : public StudyItem {
 public:
  LumenItem(std::shared_ptr<const Volume> lumen, LumenParameters parameters)
      : lumen_(std::move(lumen)), parameters_(parameters) {}
  std::string typeName() const override { return "lumen"; }
  /// 0/1 uint8 mask in world LPS mm (cropped: its geometry's origin is the box's corner).
  const std::shared_ptr<const Volume>& lumen() const { return lumen_; }
  const LumenParameters& parameters() const { return parameters_; }
  /// Object voxels times the voxel volume, in ml (what "lumen volume" means everywhere).
  double volumeMl() const;

 private:
  std::shared_ptr<const Volume> lumen_;
  LumenParameters parameters_;
};

class SurfaceItem : public StudyItem {
 public:
  SurfaceItem(vtkSmartPointer<vtkPolyData> mesh, double areaMm2, double enclosedVolumeMl)
      : mesh_(std::move(mesh)), areaMm2_(areaMm2), enclosedVolumeMl_(enclosedVolumeMl) {}
  std::string typeName() const override { return "surface"; }
  /// Triangles in world LPS mm. Shared, never modified once published.
  vtkPolyData* mesh() const { return mesh_; }
  double areaMm2() const { return areaMm2_; }
  /// Volume the closed mesh encloses (divergence theorem), in ml.
  double enclosedVolumeMl() const { return enclosedVolumeMl_; }

 private:
  vtkSmartPointer<vtkPolyData> mesh_;
  double areaMm2_ = 0;
  double enclosedVolumeMl_ = 0;
};

}  // namespace viren
