#pragma once
/// \file Sampling.h
/// The measurement module's name for the grid layer's trilinear sampler (LinearSampler.h), which
/// the coverage module's unfolded views share.

#include "viren/grid/LinearSampler.h"

namespace viren::measure {

using grid::LinearSampler;

}  // namespace viren::measure
