// FilterRegions: the runs that specialise the filter kernel must never leave out a sample that
// an output's support holds, nor skip the support test where the support holds only some of a
// run's samples. Checked against the support test itself at sample positions across each
// stratum, for the RISpec filters' widths and several PixelSamples.
#include "runtime/hider/FilterRegions.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tessera::hider {
namespace {

// The hider's footprint margin for a filter width (Hider.cpp).
int marginOf(double width) {
  return std::max(0, int(std::ceil(width * 0.5 - 0.5 - 1e-6)));
}

TEST(FilterRegions, DefaultGaussianRowsReachOneOutputRowBothOrTheOther) {
  // gaussian 2 x 2, PixelSamples 4 4, blocks of 2 x 2: the footprint's strata 2-13 (of 16) reach
  // output 0 (2-5), both (6-9) or output 1 (10-13), wholly: no support edge cuts a stratum.
  const std::vector<FilterRun> y = filterRuns(4, 2, 1.0, 1, 3);
  const std::vector<FilterRun> expected = {{2, 6, 1u, 0u}, {6, 10, 3u, 0u}, {10, 14, 2u, 0u}};
  EXPECT_EQ(y, expected);
  // One run along x: both outputs, each tested (each holds two thirds of the strata).
  const std::vector<FilterRun> x = filterRuns(4, 2, 1.0, 1, 1);
  ASSERT_EQ(x.size(), 1u);
  EXPECT_EQ(x[0], (FilterRun{2, 14, 3u, 3u}));
  EXPECT_EQ(filterRegionsDefine(x, y),
            "#define FILTER_REGIONS R(2, 14, 3u, 3u, 2, 6, 1u, 0u) R(2, 14, 3u, 3u, 6, 10, 3u, 0u) "
            "R(2, 14, 3u, 3u, 10, 14, 2u, 0u)\n");
}

TEST(FilterRegions, FourOutputRowsMakeFiveRuns) {
  // The hider's 2 x 4 blocks: rows of strata reach output row 0, rows 0-1, 1-2, 2-3 or 3.
  const std::vector<FilterRun> expected = {
      {2, 6, 1u, 0u}, {6, 10, 3u, 0u}, {10, 14, 6u, 0u}, {14, 18, 12u, 0u}, {18, 22, 8u, 0u}};
  EXPECT_EQ(filterRuns(4, 4, 1.0, 1, 5), expected);
}

TEST(FilterRegions, RunsHoldEverySampleTheSupportHolds) {
  const double widths[] = {0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 6.0};
  for (double width : widths)
    for (int strata = 1; strata <= 6; ++strata)
      for (int outputs = 1; outputs <= 4; ++outputs)
        for (size_t maxRuns = 1; maxRuns <= 5; ++maxRuns) {
          SCOPED_TRACE(::testing::Message() << "width " << width << " strata " << strata
                                            << " outputs " << outputs << " runs " << maxRuns);
          const int margin = marginOf(width);
          const double h = 0.5 * width;
          const std::vector<FilterRun> runs = filterRuns(strata, outputs, h, margin, maxRuns);
          EXPECT_LE(runs.size(), maxRuns);
          for (size_t r = 1; r < runs.size(); ++r) EXPECT_LE(runs[r - 1].t1, runs[r].t0);
          const int total = (outputs + 2 * margin) * strata;
          for (int t = 0; t < total; ++t) {
            const FilterRun* run = nullptr;
            for (const FilterRun& r : runs)
              if (t >= r.t0 && t < r.t1) run = &r;
            // Samples lie in the stratum's interior, at least 2^-17 of it from its ends.
            for (int k = 0; k <= 64; ++k) {
              const double j = std::ldexp(1.0, -17) + k / 64.0 * (1 - std::ldexp(1.0, -16));
              const double x = (t + j) / strata - margin;  // from the block's first pixel
              for (int i = 0; i < outputs; ++i) {
                const bool inside = std::fabs(x - (i + 0.5)) <= h;
                const bool listed = run && (run->mask >> i & 1u);
                const bool tested = run && (run->test >> i & 1u);
                if (inside) {
                  EXPECT_TRUE(listed) << "stratum " << t << " output " << i;
                }
                if (!inside && listed) {
                  EXPECT_TRUE(tested) << "stratum " << t << " output " << i;
                }
              }
            }
          }
        }
}

TEST(FilterRegions, SupportEdgesInsideStrataAreMergedWithTheirTests) {
  // gaussian 2 x 2 with 3 x 3 samples: the support's edges (-0.5, 0.5, 1.5, 2.5) cut strata, so
  // 7 runs before merging; 3 are kept, and the merged ones test what they do not all hold.
  const std::vector<FilterRun> runs = filterRuns(3, 2, 1.0, 1, 3);
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_EQ(runs.front().mask, 1u);
  EXPECT_EQ(runs.back().mask, 2u);
  EXPECT_EQ(runs[1].mask, 3u);
  EXPECT_NE(runs[1].test, 0u);
  EXPECT_EQ(runs.front().t0, 1);
  EXPECT_EQ(runs.back().t1, 11);
}

}  // namespace
}  // namespace tessera::hider
