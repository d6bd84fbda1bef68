// The regions of the pixel filter's footprint (kernels/filter/filter.comp FILTER_REGIONS).
//
// An invocation of the filter weights the samples of a block's footprint for each of the
// block's output pixels whose support holds them. Samples lie strictly inside their strata, so
// for most strata whether an output's support holds the sample is known before the sample is
// placed: whether a stratum column (row) lies wholly inside, wholly outside or across the
// support's edge along x (y) depends only on its place in the footprint, the filter's width
// and PixelSamples. The footprint is cut, per axis, into runs of strata that reach the same
// outputs; the kernel is built with one loop per pair of runs (a region) that weights exactly
// the outputs the region reaches, testing the support only where a stratum straddles its edge.
// (Testing every output for every sample and masking, as SIMD code does, spent most of the
// weights on samples outside the output's support: with the default gaussian 2 x 2, 4 x 4
// samples and 2 x 2 blocks, 576 weights a block for the 256 that count.)
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace tessera::hider {

// Strata [t0, t1) along one axis of a block's footprint, counted from the first stratum of the
// footprint's first pixel (the block's first pixel minus the filter's margin). mask: bit i set
// where output i (of the block, along this axis) may hold a sample of these strata; test: bit i
// set where it holds only some of them (the kernel tests those samples against the support).
struct FilterRun {
  int t0 = 0, t1 = 0;
  uint32_t mask = 0, test = 0;
  bool operator==(const FilterRun&) const = default;
};

// The runs of one axis with `strata` strata per pixel, `outputs` block outputs along it, the
// filter's half width (in pixels) and the footprint's margin (pixels beyond the block on each
// side). Strata that no output reaches are in no run. Where the support's edges cut strata,
// adjacent runs are merged (testing the outputs they do not share) down to maxRuns: the
// kernel's size, and its build time, grow with the regions.
std::vector<FilterRun> filterRuns(int strata, int outputs, double halfWidth, int margin,
                                  size_t maxRuns);

// The FILTER_REGIONS definition for filter.comp: one R(...) per pair of runs, y major.
std::string filterRegionsDefine(const std::vector<FilterRun>& x, const std::vector<FilterRun>& y);

}  // namespace tessera::hider
