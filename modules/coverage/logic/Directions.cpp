/// \file Directions.cpp
/// The flight directions' names (`viren-cli coverage --directions`).

#include "viren/core/Error.h"
#include "viren/coverage/Coverage.h"

namespace viren::coverage {

Directions parseDirections(const std::string& text) {
  if (text == "forward") return Directions::Forward;
  if (text == "backward") return Directions::Backward;
  if (text == "both") return Directions::Both;
  throw Error("--directions must be forward, backward or both (not '" + text + "')");
}

std::string directionsName(Directions d) {
  switch (d) {
    case Directions::Forward:
      return "forward";
    case Directions::Backward:
      return "backward";
    case Directions::Both:
      break;
  }
  return "both";
}

}  // namespace viren::coverage
