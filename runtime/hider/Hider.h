// The hider: turns shaded grids into filtered pixels. It takes grids straight from the
// shading group's point blocks (P in current = camera space, Ci, Oi), projects them to raster
// space, bins their micropolygons into buckets, samples them with jittered stratified samples,
// z-tests and composites transparent layers in depth order, then filters the samples with the
// pixel filter. All of it on the GPU; the host only records dispatches.
//
// API CONTRACT (docs/ARCHITECTURE.md): the frame loop (runtime/render) codes against this
// header; the hider owner may extend it but must not change existing members.
//
// RULES the frame loop relies on (kernels/hide/common.glsl implements them):
// - Micropolygon (i, j) of a grid is the quad of vertices (i,j), (i+1,j), (i,j+1), (i+1,j+1)
//   (vertex k = j*nu + i), hidden as two triangles A = (i,j),(i+1,j),(i+1,j+1) and
//   B = (i,j),(i+1,j+1),(i,j+1). Ci and Oi are interpolated linearly over each triangle
//   (Gouraud), depth is camera z interpolated the same way.
// - Facing: a triangle faces the camera when its raster-space signed area (x right, y down)
//   in the vertex order above is positive, i.e. when dPdu x dPdv (camera space, standard
//   cross-product formula) points towards the eye. The frame loop sets TSL_GRID_FLIP_NORMALS
//   exactly when the primitive's outward normal (after Orientation/ReverseOrientation and the
//   handedness of its coordinate system) is -(dPdu x dPdv). Grids without
//   TSL_GRID_TWO_SIDED lose their back-facing triangles (culled per triangle, so a folded
//   micropolygon keeps its front half).
// - Eye plane: a micropolygon with any vertex at z < nearClip is dropped (the frame loop
//   splits primitives at the eye plane); samples outside [nearClip, farClip] are ignored.
// - Shared edges: samples on an edge shared by two micropolygons (same raster vertices, bit
//   for bit) belong to exactly one of them, so meshes are watertight.
// - Ci is premultiplied by Oi (the shading language convention); layers are composited front
//   to back in depth order whatever the submission order; an opaque hit (Oi >= 0.9999 in all
//   channels) hides what lies behind it; compositing stops when the accumulated opacity
//   reaches 0.9999. Alpha = mean of the three opacity channels.
//
// Memory: hide() copies each grid into a pool (one 256-vertex slot per grid, 52 bytes per
// vertex: raster x, y, camera z, Ci, Oi as floats and the constant colour of the micropolygon
// it is the corner of; Ci.gb and Oi only in grids that are smooth or not known opaque), so
// micropolygon memory grows with the frame (~13 KiB per grid; 32768 grids on lavapipe, whose
// bindings stop at 128 MiB, more on GPUs) and hide() throws a clear vk::Error beyond that; samples
// are processed in bands of pixel rows ("bucket rows") sized to HiderOptions::sampleMemoryBytes, so
// sample memory is bounded whatever the image size and pixel samples.
//
// Passes of resolve() (kernels/hide, kernels/filter): setup (clip, cull, pixel rectangle of
// each micropolygon, per-pixel counts of the transparent ones) -> prefix sum -> per band:
// raster (raster.comp: one invocation per opaque micropolygon walks the samples of its
// bound, 64-bit atomicMin of (depth, id) per sample) -> resolve (resolve.comp: per pixel,
// interpolates Ci of each sample's winner) -> only where transparent micropolygons exist:
// scatter (per-pixel candidate lists of the transparent ones; the "buckets" are single
// pixels) and sample (sample.comp: one invocation per sample, depth-sorted layers in front of
// the opaque winner) -> filter (one invocation per output pixel). Depth output: per pixel, the
// nearest sample depth of the pixel's own samples ("min" depth filter), from the nearest layer
// whose opacity reaches zThreshold; +inf where nothing was hit.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "runtime/vk/Context.h"
#include "runtime/vk/HostVector.h"

namespace tessera::hider {

struct CameraProjection {
  // current (camera) space -> raster space, row-major 4x4 acting on column vectors
  // (x_raster, y_raster, z, w) = M * (x, y, z, 1); raster = xy / w. Perspective or orthographic.
  std::array<float, 16> cameraToRaster;
  bool orthographic = false;
  float nearClip = 1e-4f, farClip = 1e30f;  // Clipping: camera-space z range kept
};

struct HiderOptions {
  int xres = 640, yres = 480;
  // Crop window in pixels [x0, x1) x [y0, y1) of the full image; default whole image.
  int cropX0 = 0, cropY0 = 0, cropX1 = -1, cropY1 = -1;
  int xsamples = 2, ysamples = 2;   // PixelSamples
  std::string filter = "gaussian";  // box, triangle, catmull-rom, gaussian, sinc
  float xwidth = 2, ywidth = 2;     // filter widths in pixels
  int bucketSize = 16;              // pixels
  uint32_t seed = 0;                // jitter pattern seed (deterministic per frame)
  int maxLayers = 8;                // transparent layers kept per sample before merging
  CameraProjection camera;
  // ---- added by the hider owner ----
  // Filters also accepted: "disk", "mitchell" (B = C = 1/3), and "catmullrom"/"catmull_rom",
  // names as RiPixelFilter spells them ("RiGaussianFilter"...) are accepted too.
  // Depth output: a layer counts for depth when its opacity reaches this in every channel
  // (PRMan's "limits" "zthreshold").
  float zThreshold = 0.996f;
  size_t sampleMemoryBytes = size_t(64) << 20;  // per-band sample buffers (bucket rows)
  bool jitter = true;  // Hider "hidden" "jitter": false puts samples at stratum centres
  // Candidate lists are built for the whole frame at once when they fit sampleMemoryBytes,
  // else per band (frames whose lists do not fit); false forces the per-band path (tests).
  bool scatterOnce = true;
  // Opaque micropolygons are rasterised (raster.comp) instead of going through candidate
  // lists; false sends every micropolygon through the layered compositor (tests compare).
  bool opaqueRaster = true;
  // Whether resolve() fills Image::z. Without it (no display of the frame stores depth) the
  // filter skips its per-pixel depth pass and Image::z stays empty.
  bool depth = true;
  // Colour quantized by the filter pass itself (RiQuantize "rgba" to 8 bits, RISpec order:
  // round(one * v + dither * r) clamped to [min, max], r the displays' noise in [-1, 1) of the
  // pixel and channel, see runtime/output/Display.cpp): resolve() then fills Image::rgba8
  // instead of Image::rgba, and the frame's only display writes those bytes as they are: a
  // float image of a 1080p frame is 33 MB of memory touched for the first time (0.15-2 ms per
  // MiB on the CI VMs), the bytes 8 MB. min >= 0 and max <= 255.
  struct ByteQuantize {
    float one = 255, min = 0, max = 255, dither = 0.5f;
    uint32_t ditherSeed = 0;
    // Whether a value of 0 quantizes alike whatever the noise r in [-1, 1), round(dither * r)
    // clamped to [min, ...]: |dither| < 0.5 rounds it to 0, and dither 0.5 reaches -0.5 at
    // most, which rounds to -1 and clamps to a non-negative min as 0 does. Empty pixels then
    // need no noise (Display.cpp) and, where min is 0, no write (filter.comp QUANTIZE 1).
    static bool zeroIgnoresNoise(float dither, float min) {
      return (dither < 0.5f && dither > -0.5f) || (dither == 0.5f && min >= 0);
    }
  };
  std::optional<ByteQuantize> quantizeBytes;
  // Called from resolve() as bands of bucket rows finish (fraction of output rows done, up
  // to 1); when set, each band is submitted on its own (for --progress).
  std::function<void(float)> progress;
};

// The grids to hide: exactly the buffers the shading kernel wrote (shading_abi.h layout).
struct ShadedBatch {
  const vk::Buffer* grids = nullptr;  // TslGrid[]
  uint32_t firstGrid = 0, numGrids = 0;
  const vk::Buffer* points = nullptr;  // point blocks after shading
};

// Pixels of the crop window, row-major from the top-left, 4 floats RGBA (premultiplied by
// alpha as RenderMan outputs it) and one float depth (camera z of the nearest opaque-enough
// sample, +inf where nothing was hit).
// (HostVector: huge-page backed for frame-sized arrays, see runtime/vk/HostVector.h.)
struct Image {
  int width = 0, height = 0;
  int originX = 0, originY = 0;  // crop origin in the full image
  vk::HostArray<float> rgba;     // resolve() has the GPU write these in place where it can
  vk::HostArray<float> z;
  // With HiderOptions::quantizeBytes: 4 bytes a pixel, R G B A quantized (rgba stays empty),
  // and the quantization they have.
  vk::HostArray<uint8_t> rgba8;
  HiderOptions::ByteQuantize rgba8Quantize;
};

// The pixel filter's blocks (kernels/filter/filter.comp): one invocation filters
// kFilterBlockX x kFilterBlockY output pixels, loading and placing each sample of the block's
// footprint once for all of them. In the split of its dispatch (HiderStats::filterSplits) a
// block whose footprint reaches an occupied tile costs kFilterTouchedBlockCost, any other 1:
// the others return after their tile test. (32 was the weight of the 2 x 2 blocks; a 2 x 4
// block loads 240 samples instead of 144 and computes 768 weights instead of 384.)
inline constexpr uint32_t kFilterBlockX = 2, kFilterBlockY = 4, kFilterTouchedBlockCost = 56;

struct HiderStats {
  uint64_t micropolygons = 0;  // micropolygons hidden (all of every grid), counted on the GPU
  uint64_t samples = 0;        // point samples evaluated (region pixels x PixelSamples)
  // ---- added by the hider owner ----
  uint64_t visibleMicropolygons = 0;  // after eye/near/far clipping, culling, crop
  uint64_t sampleHits = 0;            // (sample, micropolygon) pairs found covering
  uint64_t grids = 0;
  int bands = 0;  // bucket-row bands of the last resolve()
  // How a dispatch's work was split between its two halves (llvmpipe gives each of its two
  // threads one half): `items` in order, the first `split` of them in the first half, their
  // estimated cost before and after the split, and the largest single item's cost.
  struct DispatchSplit {
    uint32_t items = 0, split = 0;
    uint64_t before = 0, after = 0, largest = 0;
  };
  // Per band of the last resolve(): the raster's list of grids, where its raster ran on one
  // (kernels/hide/band_args.comp; items are grids), and the filter's output blocks (Hider.cpp
  // filterSplit; items are blocks, split at a row of them, largest is a row's cost).
  std::vector<DispatchSplit> rasterSplits, filterSplits;
};

class Hider {
 public:
  virtual ~Hider() = default;
  static std::unique_ptr<Hider> create(vk::Context& ctx, const HiderOptions& options);

  // Records the hiding of a batch into `commands` (the same command list as the shading
  // dispatch, after a barrier). The batch buffers must stay alive until the list is submitted.
  // Micropolygons may be kept until resolve(); memory is bounded by flushing internally.
  virtual void hide(vk::CommandList& commands, const ShadedBatch& batch) = 0;
  // Optional hint before the first hide(): the frame holds about this many grids. The
  // micropolygon pool is then allocated once at that size instead of growing by doubling
  // (each growth copies the pool into fresh memory and keeps the old one to resolve()).
  virtual void expectGrids(uint64_t grids) = 0;
  // Called after the frame's last batch was submitted: samples, filters, reads pixels back.
  virtual Image resolve() = 0;
  virtual HiderStats stats() const = 0;
  // The micropolygon pool's buffers (0: verts0, 1: verts1, 2: verts2, 3: mpColour; see
  // kernels/hide/common.glsl), for tests of the memory a frame touches.
  virtual const vk::Buffer& poolBuffer(int i) const = 0;
};

}  // namespace tessera::hider
