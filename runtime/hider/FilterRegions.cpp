#include "runtime/hider/FilterRegions.h"

#include <bit>
#include <limits>

namespace tessera::hider {

namespace {

// Weights the kernel computes for a run's samples: one per output it reaches, per stratum.
int64_t weights(const FilterRun& r) {
  return int64_t(r.t1 - r.t0) * std::popcount(r.mask);
}

// Runs a and b (b after a) as one: an output that reaches the strata of only one of them, or
// only some strata of either, is tested in all of them, and every output is where strata that
// no output reaches lie between them.
FilterRun merged(const FilterRun& a, const FilterRun& b) {
  const uint32_t mask = a.mask | b.mask;
  return {a.t0, b.t1, mask, a.t1 == b.t0 ? a.test | b.test | (a.mask ^ b.mask) : mask};
}

}  // namespace

std::vector<FilterRun> filterRuns(int strata, int outputs, double halfWidth, int margin,
                                  size_t maxRuns) {
  std::vector<FilterRun> runs;
  const int total = (outputs + 2 * margin) * strata;
  for (int t = 0; t < total; ++t) {
    // Stratum t spans (a, b) relative to the block's first pixel; output i's centre is i + 0.5
    // and its support [i + 0.5 - h, i + 0.5 + h]. Samples lie strictly inside the stratum, by
    // far more than the kernel's rounding (at least 2^-17 of the stratum): the end points
    // decide.
    const double a = double(t) / strata - margin, b = double(t + 1) / strata - margin;
    uint32_t mask = 0, test = 0;
    for (int i = 0; i < outputs; ++i) {
      const double lo = i + 0.5 - halfWidth, hi = i + 0.5 + halfWidth;
      if (b <= lo || a >= hi) continue;  // wholly outside
      mask |= 1u << i;
      if (!(a >= lo && b <= hi)) test |= 1u << i;  // across an edge of the support
    }
    if (mask == 0) continue;
    if (!runs.empty() && runs.back().t1 == t && runs.back().mask == mask &&
        runs.back().test == test)
      runs.back().t1 = t + 1;
    else
      runs.push_back({t, t + 1, mask, test});
  }
  // More runs than asked for (a support edge inside strata, as with 3 x 3 samples, splits
  // runs): merge the neighbours that add the fewest weights until few enough are left.
  while (runs.size() > std::max<size_t>(maxRuns, 1)) {
    size_t best = 0;
    int64_t bestCost = std::numeric_limits<int64_t>::max();
    for (size_t i = 0; i + 1 < runs.size(); ++i) {
      int64_t cost =
          weights(merged(runs[i], runs[i + 1])) - weights(runs[i]) - weights(runs[i + 1]);
      if (cost < bestCost) {
        bestCost = cost;
        best = i;
      }
    }
    runs[best] = merged(runs[best], runs[best + 1]);
    runs.erase(runs.begin() + long(best) + 1);
  }
  return runs;
}

std::string filterRegionsDefine(const std::vector<FilterRun>& x, const std::vector<FilterRun>& y) {
  std::string def = "#define FILTER_REGIONS";
  for (const FilterRun& ry : y)
    for (const FilterRun& rx : x)
      def += " R(" + std::to_string(rx.t0) + ", " + std::to_string(rx.t1) + ", " +
             std::to_string(rx.mask) + "u, " + std::to_string(rx.test) + "u, " +
             std::to_string(ry.t0) + ", " + std::to_string(ry.t1) + ", " + std::to_string(ry.mask) +
             "u, " + std::to_string(ry.test) + "u)";
  return def + "\n";
}

}  // namespace tessera::hider
