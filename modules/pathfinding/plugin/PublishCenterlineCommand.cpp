#include "PublishCenterlineCommand.h"

#include "viren/core/DerivedItems.h"
#include "viren/core/Error.h"
#include "viren/core/PathItem.h"

namespace viren {

PublishCenterlineCommand::PublishCenterlineCommand(Study& study, CenterlinePublication publication,
                                                   const std::vector<ItemId>& replaced)
    // One undo step for the whole publication: undoing it removes the lumen, the surface and the
    // path together and brings back what they replaced, so the study never holds a path without its
    // lumen.
    : CompoundCommand(replaced.empty() ? "Centerline of " + publication.name
                                       : "Replace the centerline of " + publication.name),
      p_(std::move(publication)) {
  if (!p_.lumen || !p_.surface || !p_.path) throw Error("a centerline needs its lumen and surface");
  // Removals first, newest item first (the path refers to the lumen and surface it replaces).
  std::size_t step = 0;
  for (ItemId id : replaced) {
    append(makeRemoveItemCommand(study, id));
    ++step;
  }
  p_.lumen->setName("Lumen of " + p_.name);
  p_.lumen->setProvenance({{p_.maskItem}, "prepare lumen", p_.lumenParameters});
  p_.surface->setName("Surface of " + p_.name);
  p_.path->setName("Centerline of " + p_.name);
  // The step indices of the lumen and the surface, so that afterFirstRedo knows when their ids
  // exist.
  lumenStep_ = step++;
  append(makeAddItemCommand(study, p_.lumen, "Add lumen"));
  surfaceStep_ = step++;
  append(makeAddItemCommand(study, p_.surface, "Add surface"));
  append(makeAddItemCommand(study, p_.path, "Add centerline"));
}

void PublishCenterlineCommand::afterFirstRedo(std::size_t index) {
  // Each item is completed before it is added, so no observer sees it without its references.
  if (index == lumenStep_) {
    p_.surface->setProvenance({{p_.lumen->id()}, "surface", p_.surfaceParameters});
  } else if (index == surfaceStep_) {
    p_.path->setProvenance({{p_.lumen->id()}, "centerline", p_.pathParameters});
    PathData d = p_.path->data();
    d.lumenId = p_.lumen->id();
    d.surfaceId = p_.surface->id();
    p_.path->setData(std::move(d));
  }
}

PublishedCenterline PublishCenterlineCommand::published() const {
  return {p_.lumen->id(), p_.surface->id(), p_.path->id()};
}

}  // namespace viren
