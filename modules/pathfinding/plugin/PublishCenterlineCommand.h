#pragma once
/// \file PublishCenterlineCommand.h
/// Publishing a centerline as one undo step: the lumen it was computed in (LumenItem), the lumen's
/// surface (SurfaceItem) and the path (PathItem) are added, and the items of the result they
/// replace removed. Provenance: label map -> lumen -> path, lumen -> surface; the path's data
/// refers to the lumen and surface by id. The ids are assigned by the first redo and kept by
/// every redo after an undo, so references between the three stay valid.

#include <memory>
#include <string>
#include <vector>

#include "PathPresenter.h"
#include "viren/core/StudyCommands.h"

namespace viren {

class LumenItem;
class PathItem;
class SurfaceItem;

/// What one result puts into the study (names and provenance are completed by the command).
struct CenterlinePublication {
  ItemId maskItem = 0;  ///< the label map or uint8 volume the path was computed from
  std::string name;     ///< the mask's name ("Lumen of <name>", "Centerline of <name>")
  std::shared_ptr<LumenItem> lumen;
  std::string lumenParameters;  ///< JSON: label, fill_cavities, close_mm
  std::shared_ptr<SurfaceItem> surface;
  std::string surfaceParameters;  ///< JSON of the surface options (surfaceOptionsJson)
  std::shared_ptr<PathItem> path;
  std::string pathParameters;  ///< start, target, method
};

class PublishCenterlineCommand : public CompoundCommand {
 public:
  /// `replaced`: items removed in the same step (those of the result published before).
  PublishCenterlineCommand(Study& study, CenterlinePublication publication,
                           const std::vector<ItemId>& replaced);
  /// The three items' ids (0 before the first redo).
  PublishedCenterline published() const;

 protected:
  void afterFirstRedo(std::size_t index) override;

 private:
  CenterlinePublication p_;
  std::size_t lumenStep_ = 0, surfaceStep_ = 0;  ///< step indices of the two adds
};

}  // namespace viren
