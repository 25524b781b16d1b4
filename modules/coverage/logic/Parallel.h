#pragma once
/// \file Parallel.h
/// The one way the coverage logic shares independent work among threads (the flight's frames,
/// the patches' best views, the unfolded images' rows). Private to viren_coverage_logic.

#include <cstddef>
#include <functional>

#include "viren/core/Progress.h"

namespace viren::coverage {

/// `requested` threads when it is positive, else two (or one on a single-core machine).
unsigned threadCount(int requested);

/// Runs body(index, thread) for every index in [0, count) on `threads` threads (the calling one
/// among them; thread is 0 .. threads - 1), indices handed out one at a time. Reports the
/// fraction done on `progress` from thread 0, stops early when it is canceled and then throws
/// Canceled; the first exception of a body stops the others and is rethrown here.
void parallelFor(std::size_t count, unsigned threads, const Progress::Range& progress,
                 const std::function<void(std::size_t index, unsigned thread)>& body);

}  // namespace viren::coverage
