/// \file Flight.cpp
/// The offscreen fly-through (frames every stepMm on the rotation-minimising frames, looking
/// along the path, back along it, or both), the guided review of its patches, and the JSON.

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <algorithm>

#include "Parallel.h"
#include "viren/core/Error.h"
#include "viren/coverage/Coverage.h"
#include "viren/nav/PathFrames.h"

namespace viren::coverage {

namespace {

std::vector<CameraPose> flightCameras(const nav::PathFrames& path, const FlightOptions& o) {
  std::vector<double> arcs;
  const double length = path.length();
  for (double s = 0; s <= length + 1e-9; s += o.stepMm) arcs.push_back(std::min(s, length));
  if (arcs.back() < length - 1e-9) arcs.push_back(length);
  std::vector<CameraPose> cameras;
  for (const int sign : {1, -1}) {
    if ((sign > 0 && o.directions == Directions::Backward) ||
        (sign < 0 && o.directions == Directions::Forward))
      continue;
    for (const double s : arcs) {
      const nav::PathFrame f = path.at(s);
      CameraPose pose;
      pose.positionMm = nav::fromGlm(f.position);
      pose.forward = nav::fromGlm(f.tangent * static_cast<double>(sign));
      pose.up = nav::fromGlm(f.normal);
      pose.fieldOfViewDeg = o.fieldOfViewDeg;
      cameras.push_back(pose);
    }
  }
  return cameras;
}

BestViewOptions bestViewOptions(const FlightOptions& options) {
  BestViewOptions bv;
  bv.fieldOfViewDeg = options.fieldOfViewDeg;
  bv.size = options.size;
  bv.criteria = options.criteria;
  bv.candidateStepMm = options.candidateStepMm;
  bv.maxCandidates = options.maxCandidates;
  bv.threads = options.threads;
  return bv;
}

QJsonArray json3(const Vec3& v) { return QJsonArray{v[0], v[1], v[2]}; }

QJsonObject coverageObject(const CoverageResult& r, const FlightOptions& o) {
  QJsonObject j;
  j["wall_area_mm2"] = r.wallAreaMm2;
  j["seen_area_mm2"] = r.seenAreaMm2;
  j["seen_percent"] = r.seenPercent;
  j["frames"] = r.frames;
  j["path_length_mm"] = r.pathLengthMm;
  j["unseen_area_mm2"] = r.wallAreaMm2 - r.seenAreaMm2;
  QJsonObject opts;
  opts["fov_deg"] = o.fieldOfViewDeg;
  opts["directions"] = QString::fromStdString(directionsName(o.directions));
  opts["step_mm"] = o.stepMm;
  opts["size"] = o.size;
  opts["max_angle_deg"] = o.criteria.maxAngleDeg;
  opts["max_distance_mm"] = o.criteria.maxDistanceMm;
  opts["candidate_step_mm"] = o.candidateStepMm;
  opts["max_candidates"] = o.maxCandidates;
  j["options"] = opts;
  QJsonArray patches;
  for (const Patch& p : r.patches) {
    QJsonObject pj;
    pj["area_mm2"] = p.areaMm2;
    pj["triangles"] = static_cast<double>(p.triangles.size());
    pj["centroid_mm"] = json3(p.centroidMm);
    if (p.hasView) {
      QJsonObject v;
      v["position_mm"] = json3(p.view.positionMm);
      v["direction"] = json3(p.view.forward);
      v["up"] = json3(p.view.up);
      v["arc_mm"] = p.viewArcMm;
      v["seen_area_mm2"] = p.viewSeenAreaMm2;
      pj["view"] = v;
    } else {
      pj["view"] = QJsonValue::Null;
    }
    patches.append(pj);
  }
  j["patches"] = patches;
  return j;
}

std::string toText(const QJsonObject& j) {
  return QJsonDocument(j).toJson(QJsonDocument::Indented).toStdString();
}

}  // namespace

CoverageResult simulateFlight(const VisibilityRenderer& renderer, const std::vector<Vec3>& pathMm,
                              const FlightOptions& options, const Progress::Range& progress) {
  if (!(options.stepMm > 0)) throw Error("the flight's step must be more than 0 mm");
  if (options.size < 8 || options.size > 4096) throw Error("the frame size must be 8 to 4096 px");
  const nav::PathFrames path(pathMm);
  const WallMesh& wall = renderer.wall();
  const std::vector<CameraPose> cameras = flightCameras(path, options);

  // The frames split over the threads (each its own seen map, merged at the end).
  if (options.threads < 0 || options.threads > 64) throw Error("threads must be 0 to 64");
  const unsigned threads = cameras.size() < 8 ? 1U : threadCount(options.threads);
  std::vector<std::vector<std::uint8_t>> seen(threads, std::vector<std::uint8_t>(wall.size(), 0));
  const Progress::Range flight = progress.sub(0, 0.7);
  flight.setMessage("flying the path offscreen (" + std::to_string(cameras.size()) + " frames)");
  parallelFor(cameras.size(), threads, flight, [&](std::size_t k, unsigned tid) {
    markSeen(wall,
             renderer.visibleTriangles(cameras[k], options.size, options.size, options.criteria),
             seen[tid]);
  });
  for (unsigned t = 1; t < threads; ++t)
    for (std::size_t i = 0; i < wall.size(); ++i) seen[0][i] |= seen[t][i];

  CoverageResult r;
  r.seen = std::move(seen[0]);
  r.frames = static_cast<int>(cameras.size());
  r.wallAreaMm2 = wall.totalAreaMm2;
  r.seenAreaMm2 = seenAreaMm2(wall, r.seen);
  r.seenPercent = r.wallAreaMm2 > 0 ? 100 * r.seenAreaMm2 / r.wallAreaMm2 : 0;
  r.pathLengthMm = path.length();
  progress.setMessage("finding the unseen patches");
  r.patches = unseenPatches(wall, r.seen);
  progress.sub(0.7, 0.75).setFraction(1);
  progress.setMessage("finding the views of " + std::to_string(r.patches.size()) + " patches");
  findBestViews(renderer, path, r.patches, bestViewOptions(options), progress.sub(0.75, 1),
                options.maxPatchViews);
  return r;
}

ReviewResult reviewPatches(const WallMesh& wall, const std::vector<std::uint8_t>& seen,
                           const std::vector<Patch>& patches, double flownLengthMm,
                           const ReviewOptions& options) {
  if (seen.size() != wall.size()) throw Error("the seen map does not match the wall");
  if (!(options.readingSpeedMmPerS > 0)) throw Error("the reading speed must be above 0 mm/s");
  if (!(options.dwellSPerPatch >= 0)) throw Error("the dwell time must be 0 s or more");
  if (!(options.minPatchAreaMm2 >= 0)) throw Error("the smallest patch area must be 0 or more");
  ReviewResult r;
  r.options = options;
  r.seen = seen;
  for (const Patch& p : patches) {
    // A patch that no view on the path shows is not visited: it cannot be seen from the path.
    if (!p.hasView || !(p.viewSeenAreaMm2 > 0) || p.areaMm2 < options.minPatchAreaMm2) continue;
    ++r.patchesVisited;
    markSeen(wall, p.viewVisible, r.seen);
  }
  r.seenAreaMm2 = seenAreaMm2(wall, r.seen);
  r.seenPercent = wall.totalAreaMm2 > 0 ? 100 * r.seenAreaMm2 / wall.totalAreaMm2 : 0;
  r.rounds.push_back({r.patchesVisited, r.seenPercent});
  r.flightTimeS = std::max(0.0, flownLengthMm) / options.readingSpeedMmPerS;
  r.dwellTimeS = r.patchesVisited * options.dwellSPerPatch;
  r.readingTimeS = r.flightTimeS + r.dwellTimeS;
  return r;
}

ReviewResult reviewInRounds(const VisibilityRenderer& renderer, const std::vector<Vec3>& pathMm,
                            const CoverageResult& flight, const FlightOptions& options,
                            const ReviewOptions& review, const Progress::Range& progress) {
  if (review.rounds < 1) throw Error("the review needs at least one round");
  const WallMesh& wall = renderer.wall();
  ReviewResult r = reviewPatches(wall, flight.seen, flight.patches,
                                 flownLengthMm(flight, options.directions), review);
  const nav::PathFrames path(pathMm);
  for (int round = 2; round <= review.rounds; ++round) {
    progress.throwIfCanceled();
    progress.setMessage("review round " + std::to_string(round));
    std::vector<Patch> left = unseenPatches(wall, r.seen);
    left.erase(std::remove_if(left.begin(), left.end(),
                              [&](const Patch& p) {
                                return p.areaMm2 < std::max(review.minPatchAreaMm2,
                                                            review.laterMinPatchAreaMm2);
                              }),
               left.end());
    const double begin = static_cast<double>(round - 2) / (review.rounds - 1);
    const double end = static_cast<double>(round - 1) / (review.rounds - 1);
    findBestViews(renderer, path, left, bestViewOptions(options), progress.sub(begin, end),
                  options.maxPatchViews);
    ReviewRound step;
    double added = 0;
    for (const Patch& p : left) {
      if (!p.hasView || !(p.viewSeenAreaMm2 > 0)) continue;
      ++step.patchesVisited;
      added += markSeen(wall, p.viewVisible, r.seen);
    }
    r.patchesVisited += step.patchesVisited;
    r.seenAreaMm2 = seenAreaMm2(wall, r.seen);
    r.seenPercent = wall.totalAreaMm2 > 0 ? 100 * r.seenAreaMm2 / wall.totalAreaMm2 : 0;
    step.seenPercent = r.seenPercent;
    r.rounds.push_back(step);
    if (step.patchesVisited == 0) {
      r.rounds.pop_back();
      break;  // nothing more to see from the path
    }
    if (!(added > 0)) break;
  }
  r.dwellTimeS = r.patchesVisited * review.dwellSPerPatch;
  r.readingTimeS = r.flightTimeS + r.dwellTimeS;
  progress.setFraction(1);
  return r;
}

double flownLengthMm(const CoverageResult& result, Directions directions) {
  return result.pathLengthMm * (directions == Directions::Both ? 2 : 1);
}

std::string coverageToJson(const CoverageResult& result, const FlightOptions& options) {
  return toText(coverageObject(result, options));
}

std::string coverageToJson(const CoverageResult& result, const FlightOptions& options,
                           const ReviewResult& review) {
  QJsonObject j = coverageObject(result, options);
  QJsonObject rv;
  rv["seen_area_mm2"] = review.seenAreaMm2;
  rv["seen_percent"] = review.seenPercent;
  rv["patches_visited"] = review.patchesVisited;
  rv["flight_time_s"] = review.flightTimeS;
  rv["dwell_time_s"] = review.dwellTimeS;
  rv["reading_time_s"] = review.readingTimeS;
  rv["reading_speed_mm_per_s"] = review.options.readingSpeedMmPerS;
  rv["dwell_s_per_patch"] = review.options.dwellSPerPatch;
  rv["min_patch_area_mm2"] = review.options.minPatchAreaMm2;
  rv["later_min_patch_area_mm2"] = review.options.laterMinPatchAreaMm2;
  QJsonArray rounds;
  for (const ReviewRound& round : review.rounds)
    rounds.append(QJsonObject{{"patches_visited", round.patchesVisited},
                              {"seen_percent", round.seenPercent}});
  rv["rounds"] = rounds;
  j["review"] = rv;
  return toText(j);
}

}  // namespace viren::coverage
