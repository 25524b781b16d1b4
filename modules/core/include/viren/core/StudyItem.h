#pragma once
/// \file StudyItem.h
/// Base of everything a Study holds. Later modules derive their own items (label maps, surfaces,
/// skeletons, paths, markups, findings, camera poses) and add them through the same Study API.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace viren {

class Volume;

using ItemId = std::uint64_t;  ///< unique within a Study; 0 means "none"

/// Where an item came from: the items it was derived from and how.
struct Provenance {
  std::vector<ItemId> sources;  ///< items this one was computed from (empty for loaded data)
  std::string operation;        ///< e.g. "read NRRD", "median filter radius=2"
  std::string parameters;       ///< free text or JSON of the parameters
};

/// An item of a study. Ids are assigned by the Study when the item is added.
class StudyItem {
 public:
  virtual ~StudyItem() = default;
  /// Type name, stable across versions ("volume", "labelmap", ...).
  virtual std::string typeName() const = 0;

  ItemId id() const { return id_; }
  const std::string& name() const { return name_; }
  void setName(const std::string& n) { name_ = n; }
  const Provenance& provenance() const { return provenance_; }
  void setProvenance(const Provenance& p) { provenance_ = p; }

 private:
  friend class Study;
  ItemId id_ = 0;
  std::string name_;
  Provenance provenance_;
};

/// A volume item (CT/MR intensities, enhanced volumes).
class VolumeItem : public StudyItem {
 public:
  explicit VolumeItem(std::shared_ptr<Volume> v) : volume_(std::move(v)) {}
  std::string typeName() const override { return "volume"; }
  const std::shared_ptr<Volume>& volume() const { return volume_; }

 private:
  std::shared_ptr<Volume> volume_;
};

}  // namespace viren
