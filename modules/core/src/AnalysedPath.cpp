#include "viren/core/AnalysedPath.h"

#include "viren/core/NavigationPosition.h"
#include "viren/core/PathItem.h"
#include "viren/core/Study.h"

namespace viren {

ItemId analysedPath(const Study& study, const NavigationPosition& navigation) {
  if (navigation.valid()) {
    const ItemId flown = navigation.pathId();
    if (study.itemAs<PathItem>(flown) && study.belongsToActiveVolume(flown)) return flown;
  }
  ItemId newest = 0;
  for (const auto& p : study.itemsOf<PathItem>())
    if (study.belongsToActiveVolume(p->id())) newest = p->id();
  return newest;
}

}  // namespace viren
