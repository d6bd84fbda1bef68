// The hider: host side. Records dispatches of kernels/hide/*.comp and kernels/filter/*.comp;
// the host never touches micropolygons or samples, only grid counts, buffer sizes and the
// per-row list offsets it needs to cut the frame into bands.
#include "runtime/hider/Hider.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <mutex>

#include "compiler/spirv/GlslToSpirv.h"
#include "runtime/hider/FilterRegions.h"
#include "runtime/hider/Kernels.h"
#include "runtime/util/Parallel.h"
#include "tessera/shading_abi.h"

namespace tessera::hider {
namespace {

constexpr uint32_t kPoolVerts = TSL_MAX_GRID_POINTS;  // vertex slots per pooled grid
// Bytes per vertex in each of the pool buffers (kernels/hide/common.glsl).
constexpr size_t kVertexBytes[4] = {16, 16, 4, 16};  // verts0-2, mpColour (common.glsl)
// Variants of the filter's colour source (filter.comp COLOUR_SOURCE).
enum ColourSource : uint32_t { kOwnColour = 0, kColourByName = 1, kColourMixed = 2 };

struct ProjectPush {
  float rows[16];
  uint32_t firstGrid, numGrids, poolBase, allVertexData;
};
struct SetupPush {
  int32_t rx0, ry0, rw, rh;
  float nearClip, farClip;
  uint32_t numSlots, allLayered;
};
struct RasterPush {
  int32_t rx0, ry0;
  uint32_t rw, row0, row1, numSlots, seed, jitter;
  float nearClip, farClip;
  uint32_t band, binned;
};
struct ResolvePush {
  int32_t rx0, ry0;
  uint32_t rw, row0, rows, seed, jitter, pad;
};
struct ScanPush {
  uint32_t n, pad[3];
};
struct RowPush {
  uint32_t rw, rh, pad[2];
};
struct ScatterPush {
  uint32_t rw, row0, row1, entryBase;
  uint32_t numIds, pad[3];
};
struct SamplePush {
  int32_t rx0, ry0;
  uint32_t rw, row0, rows, entryBase, xs, ys, seed;
  float nearClip, farClip, zThreshold;
  uint32_t jitter, pad;
};
struct FilterPush {
  int32_t rx0, ry0;
  uint32_t rw, sampleRow0, outRow0, outRows, outW, mx, my, xs, ys, seed;
  float xwidth, ywidth;
  uint32_t jitter;
  float qOne, qMin, qMax, qDither;  // HiderOptions::quantizeBytes (filter.comp QUANTIZE)
  uint32_t qSeed;
  uint32_t splitBlock;  // filterSplit
};

constexpr size_t kStatsBytes = 32;
// Output pixels per filter invocation: kFilterBlockX x kFilterBlockY (Hider.h).
static_assert(kFilterBlockX * kFilterBlockY <= 8, "filter.comp writes out at most 8 outputs");
// Runs of strata of the filter's footprint (FilterRegions.h): along y, 5 (with the common
// filters, rows of strata reach output row 0, rows 0 and 1, ..., or row 3: 3.2 weights a sample
// instead of 8); along x, one. Each region is a copy of the sample loop, and lavapipe builds
// the kernel again every run (SPIR-V to NIR to LLVM IR): the code's size costs more than the
// weights it saves past a few regions. The 1080p bench sphere, alternating runs: 2 x 2 blocks,
// one loop: filter pass 96 ms; 3 x 3 regions (1.78 weights a sample) 97; 1 x 3 86. 2 x 4
// blocks with 1 x 5 regions 72 against 80 for 2 x 2 and 1 x 3, but the run no faster (its
// build 20 ms of CPU against 13) until the outputs were quantized in a loop left rolled and
// the quantization written for the four channels at once (build 12 ms, pass 65 against 68).
// 2 x 6, 3 x 4, 4 x 4 and 2 x 8 blocks filtered about as fast and built 30-60% longer.
constexpr size_t kFilterRunsX = 1, kFilterRunsY = 5;
// Pixels per side of an occupancy tile (kernels/hide/common.glsl HIDE_TILE).
constexpr uint32_t kTile = 4;

uint32_t ceilDiv(uint64_t a, uint64_t b) {
  return uint32_t((a + b - 1) / b);
}

class HiderImpl final : public Hider {
 public:
  HiderImpl(vk::Context& ctx, const HiderOptions& options) : ctx_(ctx), opt_(options) {
    if (opt_.xres <= 0 || opt_.yres <= 0)
      throw vk::Error("hider: image resolution must be positive (Format " +
                      std::to_string(opt_.xres) + " " + std::to_string(opt_.yres) + ")");
    if (opt_.xres > 32000 || opt_.yres > 32000)
      throw vk::Error("hider: image resolution larger than 32000 pixels is not supported");
    if (opt_.xsamples < 1 || opt_.ysamples < 1 || opt_.xsamples * opt_.ysamples > 1024)
      throw vk::Error("hider: PixelSamples must be between 1 and 1024 samples per pixel");
    filterId_ = filterIdFromName(opt_.filter);
    if (filterId_ < 0)
      throw vk::Error("hider: unknown pixel filter \"" + opt_.filter +
                      "\" (box, triangle, catmull-rom, gaussian, sinc, disk, mitchell)");
    if (!(opt_.xwidth > 0) || !(opt_.ywidth > 0) || opt_.xwidth > 64 || opt_.ywidth > 64)
      throw vk::Error("hider: pixel filter widths must be in (0, 64]");
    if (opt_.quantizeBytes && !(opt_.quantizeBytes->min >= 0 && opt_.quantizeBytes->max <= 255))
      throw vk::Error("hider: quantized output must lie in [0, 255] (8-bit bytes)");
    cropX0_ = std::clamp(opt_.cropX0, 0, opt_.xres);
    cropY0_ = std::clamp(opt_.cropY0, 0, opt_.yres);
    cropX1_ = opt_.cropX1 < 0 ? opt_.xres : std::clamp(opt_.cropX1, cropX0_, opt_.xres);
    cropY1_ = opt_.cropY1 < 0 ? opt_.yres : std::clamp(opt_.cropY1, cropY0_, opt_.yres);
    // Samples of pixel q lie in [q, q+1); pixel p's filter reaches p + 0.5 +- width/2.
    mx_ = std::max(0, int(std::ceil(opt_.xwidth * 0.5 - 0.5 - 1e-6)));
    my_ = std::max(0, int(std::ceil(opt_.ywidth * 0.5 - 0.5 - 1e-6)));
    regionX0_ = cropX0_ - mx_;
    regionY0_ = cropY0_ - my_;
    regionW_ = (cropX1_ - cropX0_) + 2 * mx_;
    regionH_ = (cropY1_ - cropY0_) + 2 * my_;
    int layers = std::clamp(opt_.maxLayers, 1, 32);
    std::string layersDef = "#define MAX_LAYERS " + std::to_string(layers) + "\n";
    project_ = kernel(ctx_, "hide/project.comp", "", 7, sizeof(ProjectPush),
                      {vk::BindingKind::Storage, vk::BindingKind::TexelR32f,
                       vk::BindingKind::Storage, vk::BindingKind::Storage, vk::BindingKind::Storage,
                       vk::BindingKind::Storage, vk::BindingKind::Storage});
    const int spp = opt_.xsamples * opt_.ysamples;
    // The per-sample compositor is built when a frame has transparent candidates: its
    // pipeline is the costliest of the hider's (~50-100 ms on lavapipe) and opaque frames
    // never run it.
    sampleDefines_ = layersDef;
    const std::string strata = "#define XS " + std::to_string(opt_.xsamples) + "u\n#define YS " +
                               std::to_string(opt_.ysamples) + "u\n#define SPP " +
                               std::to_string(spp) + "u\n#define MASK_WORDS " +
                               std::to_string((spp + 31) / 32) + "u\n#define WORD_SAMPLES " +
                               std::to_string(std::min(spp, 32)) + "u\n";
    // The opaque raster and the sample keys use 64-bit atomics and subgroup arithmetic; every
    // device Tessera targets has them (lavapipe, Vulkan 1.2 GPUs), but say so instead of
    // failing inside the driver where one does not.
    if (!ctx_.hasInt64Atomics() || !ctx_.hasSubgroupArithmetic())
      throw vk::Error("hider: the device \"" + ctx_.deviceName() + "\" lacks " +
                      (!ctx_.hasInt64Atomics() ? "64-bit buffer atomics (shaderInt64, "
                                                 "shaderBufferInt64Atomics)"
                                               : "subgroup arithmetic in compute shaders") +
                      ", which the hider needs");
    strataDefines_ = strata;
    filterDefines_ =
        "#define FILTER " + std::to_string(filterId_) + "\n#define XS " +
        std::to_string(opt_.xsamples) + "u\n#define YS " + std::to_string(opt_.ysamples) +
        "u\n#define BLOCK_X " + std::to_string(kFilterBlockX) + "u\n#define BLOCK_Y " +
        std::to_string(kFilterBlockY) + "u\n#define DEPTH " + (opt_.depth ? "1" : "0") +
        "\n#define QUANTIZE " + std::to_string(quantizeVariant()) + "\n" +
        filterRegionsDefine(
            filterRuns(opt_.xsamples, int(kFilterBlockX), 0.5 * opt_.xwidth, mx_, kFilterRunsX),
            filterRuns(opt_.ysamples, int(kFilterBlockY), 0.5 * opt_.ywidth, my_, kFilterRunsY));
    maxBinding_ = ctx_.maxStorageBufferRange();
    maxSlots_ = uint32_t(std::min<size_t>(maxBinding_ / (kPoolVerts * kVertexBytes[0]),
                                          maxBinding_ / (kPoolVerts * 8)));
    // resolve()'s kernels are built on other threads, each on its own, while the frame's
    // batches are diced, shaded and projected: hide() needs only project.comp. (Built in a row
    // here, the raster's and the filter's builds were the last 25-35 ms before the first batch,
    // with one core idle.) The variants built are those of frames whose opaque micropolygons
    // are all shaded "constant" (the RISpec default); the smooth raster, its contest passes and
    // the other filters are built the first time a frame needs them.
    resolveKernels_[0] = hostAsync([this] {
      setup_ = kernel(ctx_, "hide/setup.comp", "", 9, sizeof(SetupPush), poolKinds(9));
      bandBin_ = kernel(ctx_, "hide/band_bin.comp", "", 5, sizeof(ScanPush));
      bandArgs_ = kernel(ctx_, "hide/band_args.comp", "", 2, sizeof(ScanPush));
    });
    resolveKernels_[1] = hostAsync([this] { rasterKernel(false); });
    resolveKernels_[2] = hostAsync([this] { filterKernel(kColourByName); });
  }

  void expectGrids(uint64_t grids) override {
    if (slots_ != 0 || grids <= capacity_) return;
    reserve(*ctx_.begin(), uint32_t(std::min<uint64_t>(grids, maxSlots_)), true);
  }

  void hide(vk::CommandList& commands, const ShadedBatch& batch) override {
    if (batch.numGrids == 0) return;
    if (!batch.grids || !batch.points)
      throw vk::Error("hider: batch without grid or point buffers");
    if (!(opt_.camera.nearClip > 0) && !opt_.camera.orthographic)
      throw vk::Error("hider: the near clipping plane must be positive for a perspective camera");
    uint64_t need = uint64_t(slots_) + batch.numGrids;
    if (need > maxSlots_)
      throw vk::Error("hider: frame has more than " + std::to_string(maxSlots_) +
                      " grids, the most one micropolygon pool can hold on this device");
    reserve(commands, uint32_t(need));
    ProjectPush push{};
    std::memcpy(push.rows, opt_.camera.cameraToRaster.data(), sizeof(push.rows));
    push.numGrids = batch.numGrids;
    push.allVertexData = opt_.opaqueRaster ? 0u : 1u;  // every micropolygon is layered
    // project.comp or-s the flags into the batch's gridInfo entries.
    commands.fill(gridInfo_, size_t(slots_) * 16, size_t(batch.numGrids) * 16, 0);
    commands.barrier();
    commands.beginPass("hide.project");
    for (uint32_t done = 0; done < batch.numGrids;) {
      uint32_t n = std::min<uint32_t>(batch.numGrids - done, 65535u);
      push.firstGrid = batch.firstGrid + done;
      push.poolBase = slots_ + done;
      vk::BufferRange bufs[] = {*batch.grids, *batch.points, verts_[0], verts_[1],
                                verts_[2],    gridInfo_,     verts_[3]};
      commands.dispatch(*project_, bufs, &push, sizeof(push), n);
      done += n;
    }
    commands.endPass();
    slots_ += batch.numGrids;
    stats_.grids += batch.numGrids;
  }

  Image resolve() override {
    for (HostFuture<void>& f : resolveKernels_)
      if (f.valid()) f.get();  // (rethrows a build's failure)
    Image image;
    image.width = cropX1_ - cropX0_;
    image.height = cropY1_ - cropY0_;
    image.originX = cropX0_;
    image.originY = cropY0_;
    size_t pixels = size_t(image.width) * image.height;
    stats_.bands = 0;
    stats_.rasterSplits.clear();
    stats_.filterSplits.clear();
    if (pixels == 0) return finish(image);
    if (slots_ == 0) reserve(*ctx_.begin(), 1);  // keeps the passes uniform for empty frames

    const uint32_t rw = uint32_t(regionW_), rh = uint32_t(regionH_);
    const uint64_t regionPixels = uint64_t(rw) * rh;
    if ((regionPixels + 1) * 4 > maxBinding_)
      throw vk::Error("hider: image too large for one pass on this device");
    const uint32_t spp = uint32_t(opt_.xsamples * opt_.ysamples);
    const uint32_t numSlots = std::max<uint32_t>(slots_, 1);
    const uint64_t numIds = uint64_t(numSlots) * kPoolVerts;

    // ---- pass 1: set up micropolygons, count them per pixel, prefix sum ----
    vk::Buffer rects = ctx_.createBuffer(numIds * 8, "hider.rects");
    const vk::Buffer& mpColour = verts_[3];  // project.comp
    vk::Buffer offsets = ctx_.createBuffer((regionPixels + 1) * 4, "hider.offsets");
    vk::Buffer statsBuf = ctx_.createBuffer(kStatsBytes, "hider.stats");
    vk::Buffer rowOffsets = ctx_.createBuffer((size_t(rh) + 1) * 4, "hider.rowOffsets");
    vk::Buffer slotRows = ctx_.createBuffer(size_t(numSlots) * 16, "hider.slotRows");
    // Occupancy tiles of the region (kernels/hide/common.glsl), marked by setup.comp.
    const uint64_t tilesX = ceilDiv(rw, kTile), tilesY = ceilDiv(rh, kTile);
    vk::Buffer tileFlags = ctx_.createBuffer(tilesX * tilesY * 4, "hider.tileFlags");
    std::vector<vk::Buffer> scanSums;
    scanSums.reserve(8);  // recorded dispatches point at these: no reallocation
    {
      auto cmd = ctx_.begin();
      cmd->fill(offsets, 0, offsets.size(), 0);
      cmd->fill(statsBuf, 0, kStatsBytes, 0);
      cmd->fill(tileFlags, 0, tileFlags.size(), 0);
      cmd->fill(slotRows, 0, slotRows.size(), 0);
      if (slots_ == 0) cmd->fill(gridInfo_, 0, gridInfo_.size(), 0);
      cmd->barrier();
      cmd->beginPass("hide.setup");
      SetupPush sp{regionX0_,
                   regionY0_,
                   int32_t(rw),
                   int32_t(rh),
                   opt_.camera.nearClip,
                   opt_.camera.farClip,
                   slots_,
                   opt_.opaqueRaster ? 0u : 1u};
      vk::BufferRange sb[] = {verts_[0], verts_[1], verts_[2], gridInfo_, rects,
                              offsets,   statsBuf,  slotRows,  tileFlags};
      dispatch2D(*cmd, *setup_, sb, &sp, sizeof(sp), numSlots);
      cmd->endPass();
      ctx_.submit(*cmd);
    }
    uint32_t counters[kStatsBytes / 4];  // [0] micropolygons (setup.comp), [2] sample hits
    ctx_.download(statsBuf, counters, kStatsBytes);
    // The slots' kept micropolygons (setup.comp, per slot): visible, and of them the
    // transparent ones and the smooth-shaded opaque ones.
    uint64_t visible = 0, transparent = 0, smoothOpaque = 0;
    {
      std::vector<uint32_t> rows(size_t(numSlots) * 4);
      ctx_.download(slotRows, rows.data(), rows.size() * 4);
      for (size_t s = 0; s < numSlots; ++s) {
        const uint32_t c = rows[s * 4 + 3];
        visible += c & 0xFF;
        transparent += (c >> 8) & 0xFF;
        smoothOpaque += c >> 16;
      }
    }
    const bool anyTransparent = transparent != 0;
    // The tiles whose samples a band's passes can touch: the occupied ones (every sample the
    // raster or the compositor writes lies in a kept micropolygon's rectangle) and those within
    // the filter's reach of them (a block reads its whole footprint once any of it is
    // occupied). Only their samples are cleared: around a lone object, most of the frame's.
    std::vector<uint32_t> occupied(size_t(tilesX * tilesY));
    ctx_.download(tileFlags, occupied.data(), occupied.size() * 4);
    const std::vector<uint8_t> touched =
        dilateTiles(occupied, uint32_t(tilesX), uint32_t(tilesY),
                    ceilDiv(kFilterBlockX - 1 + 2 * uint32_t(mx_), kTile),
                    ceilDiv(kFilterBlockY - 1 + 2 * uint32_t(my_), kTile));
    const std::vector<uint32_t> touchedBlocks =
        touchedBlocksPerTileRow(touched, uint32_t(tilesX), uint32_t(tilesY), uint32_t(image.width));
    // Opaque micropolygons by shading interpolation: the smooth ones need the raster's colour
    // stores and contest passes; colours of "constant" ones are fetched by name.
    const uint64_t constantOpaque = visible - transparent - smoothOpaque;
    // Only transparent micropolygons are counted per pixel: without them the offsets stay
    // zero (the scan of zeros) and the scan is skipped.
    std::vector<uint32_t> rowStart(size_t(rh) + 1, 0u);
    if (anyTransparent) {
      auto cmd = ctx_.begin();
      cmd->beginPass("hide.scan");
      recordScan(*cmd, offsets, regionPixels + 1, scanSums);
      cmd->endPass();
      RowPush rp{rw, rh, {0, 0}};
      vk::BufferRange rb[] = {offsets, rowOffsets};
      cmd->dispatch(lazy(rowOffsets_, "hide/row_offsets.comp", 2, sizeof(RowPush)), rb, &rp,
                    sizeof(rp), ceilDiv(uint64_t(rh) + 1, 64));
      ctx_.submit(*cmd);
      ctx_.download(rowOffsets, rowStart.data(), rowStart.size() * 4);
    }
    stats_.micropolygons += counters[0];
    stats_.visibleMicropolygons += visible;

    // Only transparent micropolygons have candidate lists.
    const uint64_t allEntries = rowStart[rh];
    const bool lists = anyTransparent && allEntries > 0;
    const bool smoothRaster = smoothOpaque != 0;
    const ColourSource colourSource = constantOpaque == 0       ? kOwnColour
                                      : !smoothRaster && !lists ? kColourByName
                                                                : kColourMixed;
    // Per sample of a band: the 64-bit opaque depth key (raster.comp; its high word is the
    // sample's output depth after sample.comp) and a vec4 colour, except in frames whose
    // colours all come by name: 8 bytes a sample.
    const uint64_t colourBytes = colourSource == kColourByName ? 0 : 16;
    const uint64_t sampleBytes = 8 + colourBytes, bindingBytes = std::max<uint64_t>(8, colourBytes);

    // ---- bands of output rows: sample rows = output rows + the filter margin ----
    const uint64_t rowSampleBytes = uint64_t(rw) * spp * sampleBytes;
    // Sample buffers live in memory already touched when it is there (the frame's point
    // batches were released before resolve()): smaller bands cost a little more raster set-up,
    // fresh pages cost the kernel's zeroing, 0.5-3 ms per MiB on the CI machines. Only the part
    // of a free range that earlier buffers occupied counts (a block's unused tail is fresh: at
    // 640x480 half of the sample keys landed there, 20 ms of the clear). Not below 8 MiB, where
    // the per-band set-up dominates.
    const uint64_t reusable = uint64_t(ctx_.memoryStats().largestReusedFreeBytes) * 3 / 4;
    const uint64_t sampleBudget = std::min<uint64_t>(
        {std::max<size_t>(opt_.sampleMemoryBytes, 1 << 20),
         std::max<uint64_t>(reusable, std::min<size_t>(opt_.sampleMemoryBytes, 8 << 20)),
         maxBinding_ / bindingBytes * sampleBytes});
    const uint64_t maxEntries = maxBinding_ / 4;
    struct Band {
      uint32_t out0, out1;  // output rows (crop coordinates)
    };
    std::vector<Band> bands;
    uint32_t outRows = uint32_t(image.height);
    for (uint32_t y = 0; y < outRows;) {
      uint32_t y1 = y + 1;
      auto fits = [&](uint32_t end) {
        uint64_t sampleRows = uint64_t(end - y) + 2 * my_;
        uint64_t entries = uint64_t(rowStart[end + 2 * my_]) - rowStart[y];
        return sampleRows * rowSampleBytes <= sampleBudget && entries <= maxEntries &&
               sampleRows * rw * spp * bindingBytes <= maxBinding_;
      };
      if (!fits(y1)) {
        uint64_t entries = uint64_t(rowStart[y1 + 2 * my_]) - rowStart[y];
        if (entries > maxEntries || (1 + 2 * uint64_t(my_)) * rw * spp * bindingBytes > maxBinding_)
          throw vk::Error(
              "hider: too many micropolygons or samples in one row of pixels for "
              "this device (reduce PixelSamples or ShadingRate density)");
      }
      while (y1 < outRows && fits(y1 + 1)) ++y1;
      bands.push_back({y, y1});
      y = y1;
    }
    stats_.bands = int(bands.size());

    uint64_t maxBandEntries = 1, maxBandSamples = 1;
    for (const Band& b : bands) {
      maxBandEntries = std::max<uint64_t>(maxBandEntries,
                                          uint64_t(rowStart[b.out1 + 2 * my_]) - rowStart[b.out0]);
      maxBandSamples =
          std::max<uint64_t>(maxBandSamples, (uint64_t(b.out1 - b.out0) + 2 * my_) * rw * spp);
    }
    // The candidate lists of the whole region are scattered at once when they fit the sample
    // budget: the scatter pass walks every micropolygon, so doing it per band cost bands x
    // micropolygons (106 ms of 1080p's hiding with 11 bands; 537 ms with 8 MiB bands).
    const bool scatterOnce =
        opt_.scatterOnce && allEntries <= maxEntries && allEntries * 4 <= sampleBudget;
    // (Only the lists' scatter uses the fill counts: a placeholder otherwise, so the sample
    // buffers have the space in memory touched before.)
    vk::Buffer fillBuf = ctx_.createBuffer(lists ? regionPixels * 4 : 16, "hider.fill");
    vk::Buffer entries = ctx_.createBuffer(
        std::max<uint64_t>(1, scatterOnce ? allEntries : maxBandEntries) * 4, "hider.entries");
    vk::Buffer sampleColor = ctx_.createBuffer(std::max<uint64_t>(maxBandSamples * colourBytes, 16),
                                               "hider.sampleColor");
    vk::Buffer sampleKeys = ctx_.createBuffer(maxBandSamples * 8, "hider.sampleKeys");
    const uint64_t maxBandPixels = maxBandSamples / spp;
    const uint32_t maskWords = (spp + 31) / 32;
    // Contested samples exist only with the smooth raster (a bound placeholder otherwise).
    const uint64_t contestWords = smoothRaster ? maxBandPixels * maskWords : 0;
    vk::Buffer contested =
        ctx_.createBuffer(std::max<uint64_t>(contestWords, 1) * 4, "hider.contested");
    vk::Buffer contestList = ctx_.createBuffer((contestWords + 4) * 4, "hider.contestList");
    // The filter writes the output pixels into the image's own arrays where the device can
    // import them (no download, and no second frame-sized array to touch). Colour starts as
    // zeros, which empty blocks leave alone: fresh imported pages are zero and stay untouched
    // there, a device buffer is filled.
    bool colourZeroed = false;
    const bool bytesOut = opt_.quantizeBytes.has_value();
    if (bytesOut) image.rgba8Quantize = *opt_.quantizeBytes;
    vk::Buffer outColor =
        bytesOut ? outputBuffer(image.rgba8, pixels * 4, "hider.outBytes", &colourZeroed)
                 : outputBuffer(image.rgba, pixels * 4, "hider.outColor", &colourZeroed);
    const size_t colourOutBytes = pixels * (bytesOut ? 4 : 16);
    vk::Buffer outDepth = opt_.depth ? outputBuffer(image.z, pixels, "hider.outDepth", nullptr)
                                     : ctx_.createBuffer(16, "hider.outDepth");  // unwritten

    auto cmd = ctx_.begin();
    if (!colourZeroed) {
      cmd->fill(outColor, 0, colourOutBytes, 0);
      cmd->barrier();
    }
    auto scatter = [&](uint32_t row0, uint32_t row1, uint32_t entryBase) {
      cmd->fill(fillBuf, size_t(row0) * rw * 4, size_t(row1 - row0) * rw * 4, 0);
      cmd->barrier();
      cmd->beginPass("hide.scatter");
      ScatterPush scp{rw, row0, row1, entryBase, uint32_t(numIds), {0, 0, 0}};
      vk::BufferRange scb[] = {rects, offsets, fillBuf, entries};
      dispatch2D(*cmd, lazy(scatter_, "hide/scatter.comp", 4, sizeof(ScatterPush)), scb, &scp,
                 sizeof(scp), ceilDiv(numIds, 256));
      cmd->endPass();
      cmd->barrier();
    };
    const vk::Pipeline& raster = rasterKernel(smoothRaster);
    const vk::Pipeline& filter = filterKernel(colourSource);
    const HiderOptions::ByteQuantize q = opt_.quantizeBytes.value_or(HiderOptions::ByteQuantize{});
    if (lists && scatterOnce) scatter(0, rh, 0);
    // Per band, the grids whose opaque micropolygons reach it, so the raster pass of a band
    // runs only on those (lists of numBands x numSlots entries, where they fit).
    const uint32_t numBands = uint32_t(bands.size());
    const uint64_t bandSlotBytes = uint64_t(numBands) * numSlots * 4;
    const bool binned = numBands > 1 && bandSlotBytes <= std::min<uint64_t>(maxBinding_, 64 << 20);
    vk::Buffer bandRows, bandInfo, bandSlots, bandCosts;
    if (binned) {
      std::vector<uint32_t> rows;
      for (const Band& b : bands) {
        rows.push_back(b.out0);
        rows.push_back(b.out1 + 2 * my_);
      }
      bandRows = ctx_.createBuffer(rows.size() * 4, "hider.bandRows");
      ctx_.upload(bandRows, rows.data(), rows.size() * 4);
      // Per band (band_bin.comp, band_args.comp): count, split point, estimated raster cost
      // before and after it; raster.comp's dispatch arguments, the largest entry's cost.
      bandInfo = ctx_.createBuffer(size_t(numBands) * 32, "hider.bandInfo");
      bandSlots = ctx_.createBuffer(bandSlotBytes, "hider.bandSlots");
      bandCosts = ctx_.createBuffer(bandSlotBytes, "hider.bandCosts");
      cmd->fill(bandInfo, 0, bandInfo.size(), 0);
      cmd->barrier();
      cmd->beginPass("hide.bin");
      ScanPush bp{numSlots, {numBands, 0, 0}};
      vk::BufferRange bb[] = {slotRows, bandRows, bandInfo, bandSlots, bandCosts};
      dispatch2D(*cmd, *bandBin_, bb, &bp, sizeof(bp), ceilDiv(numSlots, 64));
      cmd->barrier();
      ScanPush ap{numBands, {numSlots, 0, 0}};
      vk::BufferRange ab[] = {bandInfo, bandCosts};
      cmd->dispatch(*bandArgs_, ab, &ap, sizeof(ap), ceilDiv(numBands, 64));
      cmd->endPass();
      cmd->barrier();
    }
    uint32_t bandIndex = 0;
    for (const Band& b : bands) {
      uint32_t row0 = b.out0, row1 = b.out1 + 2 * my_;  // region rows sampled
      uint32_t entryBase = scatterOnce ? 0u : rowStart[row0];
      if (lists && !scatterOnce) scatter(row0, row1, entryBase);
      const uint64_t bandPixels = uint64_t(row1 - row0) * rw;
      stats_.samples += bandPixels * spp;
      cmd->beginPass("hide.clear");
      for (const auto& [p0, p1] : clearRuns(touched, uint32_t(tilesX), row0, row1, rw)) {
        cmd->fill(sampleKeys, size_t(p0) * spp * 8, size_t(p1 - p0) * spp * 8, 0xFFFFFFFFu);
        // Colours are read where a key says they were written, except by the own-colour
        // filter.
        if (colourSource == kOwnColour)
          cmd->fill(sampleColor, size_t(p0) * spp * 16, size_t(p1 - p0) * spp * 16, 0);
      }
      if (smoothRaster) {
        cmd->fill(contested, 0, bandPixels * maskWords * 4, 0);
        cmd->fill(contestList, 0, 16, 0);
      }
      cmd->endPass();
      cmd->barrier();
      cmd->beginPass("hide.raster");
      RasterPush rsp{regionX0_,
                     regionY0_,
                     rw,
                     row0,
                     row1,
                     slots_,
                     opt_.seed,
                     opt_.jitter ? 1u : 0u,
                     opt_.camera.nearClip,
                     opt_.camera.farClip,
                     bandIndex,
                     binned ? 1u : 0u};
      const vk::Buffer& bandSlotsOrAny = binned ? bandSlots : rects;
      const vk::Buffer& bandInfoOrAny = binned ? bandInfo : rects;
      vk::BufferRange rsb[] = {verts_[0], verts_[1],      verts_[2],    gridInfo_,
                               rects,     sampleKeys,     statsBuf,     sampleColor,
                               contested, bandSlotsOrAny, bandInfoOrAny};
      if (binned)
        cmd->dispatchIndirect(raster, rsb, &rsp, sizeof(rsp), bandInfo,
                              size_t(bandIndex) * 32 + 16);
      else
        dispatch2D(*cmd, raster, rsb, &rsp, sizeof(rsp), slots_);
      ++bandIndex;
      cmd->endPass();
      cmd->barrier();
      // Samples where smooth opaque micropolygons overlap get their colours from the final keys.
      if (smoothRaster) {
        cmd->beginPass("hide.resolve");
        ScanPush lp{uint32_t(bandPixels * maskWords), {0, 0, 0}};
        vk::BufferRange lb[] = {contested, contestList};
        dispatch2D(*cmd, *contestList_, lb, &lp, sizeof(lp), ceilDiv(bandPixels * maskWords, 64));
        cmd->barrier();
        ScanPush ap{std::min(spp, 32u), {0, 0, 0}};
        vk::BufferRange ab[] = {contestList};
        cmd->dispatch(*resolveArgs_, ab, &ap, sizeof(ap), 1);
        cmd->barrier();
        ResolvePush rvp{
            regionX0_, regionY0_, rw, row0, row1 - row0, opt_.seed, opt_.jitter ? 1u : 0u, 0};
        vk::BufferRange rvb[] = {verts_[0],   verts_[1],  verts_[2],   gridInfo_,
                                 contestList, sampleKeys, sampleColor, contested};
        cmd->dispatchIndirect(*resolve_, rvb, &rvp, sizeof(rvp), contestList, 4);
        cmd->endPass();
        cmd->barrier();
      }
      if (lists) {
        cmd->beginPass("hide.sample");
        SamplePush smp{regionX0_,
                       regionY0_,
                       rw,
                       row0,
                       row1 - row0,
                       entryBase,
                       uint32_t(opt_.xsamples),
                       uint32_t(opt_.ysamples),
                       opt_.seed,
                       opt_.camera.nearClip,
                       opt_.camera.farClip,
                       opt_.zThreshold,
                       opt_.jitter ? 1u : 0u,
                       0u};
        vk::BufferRange smb[] = {verts_[0], verts_[1],   verts_[2],  gridInfo_, offsets,
                                 entries,   sampleColor, sampleKeys, statsBuf,  mpColour};
        dispatch2D(*cmd, sampleKernel(), smb, &smp, sizeof(smp), ceilDiv(bandPixels * spp, 64));
        cmd->endPass();
        cmd->barrier();
      }
      cmd->beginPass("filter");
      const HiderStats::DispatchSplit fs =
          filterSplit(touchedBlocks, b.out0, b.out1 - b.out0, uint32_t(image.width));
      FilterPush fp{regionX0_,
                    regionY0_,
                    rw,
                    row0,
                    b.out0,
                    b.out1 - b.out0,
                    uint32_t(image.width),
                    uint32_t(mx_),
                    uint32_t(my_),
                    uint32_t(opt_.xsamples),
                    uint32_t(opt_.ysamples),
                    opt_.seed,
                    opt_.xwidth,
                    opt_.ywidth,
                    opt_.jitter ? 1u : 0u,
                    q.one,
                    q.min,
                    q.max,
                    q.dither,
                    q.ditherSeed,
                    fs.split};
      vk::BufferRange fb[] = {sampleColor, sampleKeys, outColor, outDepth, tileFlags, mpColour};
      // Twice the larger side's workgroups (filter.comp derives the same half).
      const uint64_t half = std::max(ceilDiv(fs.split, 64u), ceilDiv(fs.items - fs.split, 64u));
      dispatch2D(*cmd, filter, fb, &fp, sizeof(fp), 2 * half);
      stats_.filterSplits.push_back(fs);
      cmd->endPass();
      cmd->barrier();
      if (opt_.progress) {  // one submission per band, so progress follows the GPU
        ctx_.submit(*cmd);
        cmd = ctx_.begin();
        opt_.progress(float(b.out1) / float(outRows));
      }
    }
    ctx_.submit(*cmd);
    if (bytesOut ? !imported(outColor, image.rgba8) : !imported(outColor, image.rgba))
      ctx_.download(outColor, bytesOut ? static_cast<void*>(image.rgba8.data()) : image.rgba.data(),
                    colourOutBytes);
    if (opt_.depth && !imported(outDepth, image.z))
      ctx_.download(outDepth, image.z.data(), pixels * 4);
    ctx_.download(statsBuf, counters, kStatsBytes);
    stats_.sampleHits += counters[2];
    if (binned) {
      std::vector<uint32_t> info(size_t(numBands) * 8);
      ctx_.download(bandInfo, info.data(), info.size() * 4);
      for (uint32_t b = 0; b < numBands; ++b) {
        const uint32_t* w = &info[size_t(b) * 8];
        stats_.rasterSplits.push_back({w[0], w[1], w[2], w[3], w[7]});  // (band_args.comp)
      }
    }
    return finish(image);
  }

  HiderStats stats() const override { return stats_; }
  const vk::Buffer& poolBuffer(int i) const override { return verts_[size_t(i)]; }

 private:
  // A device buffer for `n` elements of output that `host` (resized to n here) receives: `host`
  // itself where the device imports host memory (large arrays: huge-page aligned), else a
  // buffer to download from.
  // *zeroed (where given): the buffer reads as zeros, `host` being a fresh allocation imported.
  template <class T>
  vk::Buffer outputBuffer(vk::HostArray<T>& host, size_t n, const char* name, bool* zeroed) {
    const size_t align = ctx_.hostImportAlignment();
    vk::Buffer b;
    // A HostArray's fresh allocation reads as zero (HostVector.h: mapped pages or memset).
    const bool fresh = host.capacity() == 0;
    if (zeroed) *zeroed = false;
    if (align != 0 && n * sizeof(T) >= (size_t(1) << 20)) {
      const size_t bytes = (n * sizeof(T) + align - 1) / align * align;
      host.reserve(bytes / sizeof(T));  // the imported range lies inside the array
      host.resize(n);
      b = ctx_.importHostMemory(host.data(), bytes, name);
      if (zeroed) *zeroed = b && fresh;
    }
    host.resize(n);
    return b ? std::move(b) : ctx_.createBuffer(n * sizeof(T), name);
  }
  template <class T>
  bool imported(const vk::Buffer& b, const vk::HostArray<T>& host) {
    return ctx_.map(b) == static_cast<const void*>(host.data());
  }

  Image finish(Image& image) {
    // The pool is spent: the next frame starts empty (buffers are kept for reuse).
    slots_ = 0;
    retired_.clear();
    return std::move(image);
  }

  void reserve(vk::CommandList& commands, uint32_t slots, bool exact = false) {
    if (slots <= capacity_) return;
    uint32_t cap =
        exact ? std::max<uint32_t>(slots, 1) : std::max<uint32_t>({slots, capacity_ * 2, 64});
    cap = std::min(cap, maxSlots_);
    vk::Buffer verts[4];
    for (int b = 0; b < 4; ++b)
      verts[b] = ctx_.createBuffer(size_t(cap) * kPoolVerts * kVertexBytes[b],
                                   b == 3 ? "hider.mpColour" : "hider.verts");
    vk::Buffer info = ctx_.createBuffer(size_t(cap) * 16, "hider.gridInfo");
    if (slots_ > 0) {
      commands.barrier();
      for (int b = 0; b < 4; ++b)
        commands.copy(verts_[b], 0, verts[b], 0, size_t(slots_) * kPoolVerts * kVertexBytes[b]);
      commands.copy(gridInfo_, 0, info, 0, size_t(slots_) * 16);
      commands.barrier();
    }
    // The old buffers may still be read by recorded, unsubmitted work: keep them to resolve().
    for (int b = 0; b < 4; ++b) {
      if (verts_[b]) retired_.push_back(std::move(verts_[b]));
      verts_[b] = std::move(verts[b]);
    }
    if (gridInfo_) retired_.push_back(std::move(gridInfo_));
    gridInfo_ = std::move(info);
    capacity_ = cap;
  }

  void dispatch2D(vk::CommandList& cmd, const vk::Pipeline& p, std::span<const vk::BufferRange> b,
                  const void* push, size_t bytes, uint64_t groups) {
    if (groups == 0) return;
    uint32_t maxX = std::min<uint32_t>(ctx_.maxWorkGroupCount(0), 65535u);
    uint32_t gx = uint32_t(std::min<uint64_t>(groups, maxX));
    uint32_t gy = ceilDiv(groups, gx);
    cmd.dispatch(p, b, push, bytes, gx, gy);
  }

  // Occupancy tiles (tilesX x tilesY, row-major) dilated by `rx` and `ry` tiles.
  static std::vector<uint8_t> dilateTiles(const std::vector<uint32_t>& flags, uint32_t tilesX,
                                          uint32_t tilesY, uint32_t rx, uint32_t ry) {
    std::vector<uint8_t> across(flags.size(), 0), out(flags.size(), 0);
    for (uint32_t y = 0; y < tilesY; ++y)
      for (uint32_t x = 0; x < tilesX; ++x)
        if (flags[size_t(y) * tilesX + x] != 0)
          for (uint32_t d = x > rx ? x - rx : 0; d <= std::min(tilesX - 1, x + rx); ++d)
            across[size_t(y) * tilesX + d] = 1;
    for (uint32_t y = 0; y < tilesY; ++y)
      for (uint32_t x = 0; x < tilesX; ++x)
        if (across[size_t(y) * tilesX + x] != 0)
          for (uint32_t d = y > ry ? y - ry : 0; d <= std::min(tilesY - 1, y + ry); ++d)
            out[size_t(d) * tilesX + x] = 1;
    return out;
  }
  // Where filter.comp splits a band's blocks (kFilterBlockX x kFilterBlockY output pixels,
  // row-major) between the two halves of its dispatch: at the row of blocks where their estimated
  // cost halves. llvmpipe gives each of its threads a fixed contiguous share of a dispatch's
  // workgroups (see band_args.comp, the raster's split); a band's top half can hold all of an
  // object and its bottom half none. A block whose footprint reaches a touched tile filters its
  // footprint's strata (kFilterTouchedBlockCost); any other returns after its tile test (cost 1).
  // `touchedBlocks[ty]`: the blocks of a row of blocks in tile row ty that reach a touched tile
  // (touchedBlocksPerTileRow).
  HiderStats::DispatchSplit filterSplit(const std::vector<uint32_t>& touchedBlocks, uint32_t out0,
                                        uint32_t outRows, uint32_t outW) const {
    const uint32_t blocksX = ceilDiv(outW, kFilterBlockX),
                   blockRows = ceilDiv(outRows, kFilterBlockY);
    auto rowCost = [&](uint32_t r) {
      // Region row of the block row's first pixel (the region starts my_ rows above the crop).
      const uint64_t t = touchedBlocks[(out0 + r * kFilterBlockY + uint32_t(my_)) / kTile];
      return uint64_t(kFilterTouchedBlockCost) * t + (blocksX - t);
    };
    HiderStats::DispatchSplit f;
    f.items = blocksX * blockRows;
    uint64_t total = 0;
    for (uint32_t r = 0; r < blockRows; ++r) {
      total += rowCost(r);
      f.largest = std::max(f.largest, rowCost(r));
    }
    uint32_t split = 0;
    uint64_t before = 0;
    while (split < blockRows && 2 * before < total) before += rowCost(split++);
    if (split > 0 && total - 2 * (before - rowCost(split - 1)) < 2 * before - total)
      before -= rowCost(--split);
    f.split = split * blocksX;
    f.before = before;
    f.after = total - before;
    return f;
  }
  // Per tile row: how many blocks of one row of output blocks lie in touched tiles (the column
  // of a block's first pixel decides, as filter.comp's tile test starts there), for
  // filterSplit; computed once per frame from the tiles, not per band from the blocks.
  std::vector<uint32_t> touchedBlocksPerTileRow(const std::vector<uint8_t>& touched,
                                                uint32_t tilesX, uint32_t tilesY,
                                                uint32_t outW) const {
    std::vector<uint32_t> blocksInColumn(tilesX, 0), out(tilesY, 0);
    for (uint32_t bx = 0; bx < ceilDiv(outW, kFilterBlockX); ++bx)
      ++blocksInColumn[(bx * kFilterBlockX + uint32_t(mx_)) / kTile];
    for (uint32_t ty = 0; ty < tilesY; ++ty)
      for (uint32_t tx = 0; tx < tilesX; ++tx)
        if (touched[size_t(ty) * tilesX + tx]) out[ty] += blocksInColumn[tx];
    return out;
  }

  // The pixels of region rows [row0, row1) in touched tiles, as ranges of pixel indices within
  // the band (row-major, like the sample buffers), merged across gaps small enough that one
  // fill costs less than two; the whole band where that would take too many fills.
  static std::vector<std::pair<uint32_t, uint32_t>> clearRuns(const std::vector<uint8_t>& touched,
                                                              uint32_t tilesX, uint32_t row0,
                                                              uint32_t row1, uint32_t rw) {
    constexpr uint32_t kMergeGap = 64, kMostRuns = 4096;       // pixels; fills
    std::vector<std::pair<uint32_t, uint32_t>> runs, columns;  // columns: of one tile row
    for (uint32_t y = row0; y < row1; ++y) {
      if (y == row0 || y % kTile == 0) {  // the touched columns of this row's tile row
        columns.clear();
        const uint8_t* row = &touched[size_t(y / kTile) * tilesX];
        for (uint32_t tx = 0; tx < tilesX;) {
          if (!row[tx]) {
            ++tx;
            continue;
          }
          uint32_t end = tx;
          while (end < tilesX && row[end]) ++end;
          columns.push_back({tx * kTile, std::min(end * kTile, rw)});
          tx = end;
        }
      }
      for (const auto& [x0, x1] : columns) {
        const uint32_t p0 = (y - row0) * rw + x0, p1 = (y - row0) * rw + x1;
        if (!runs.empty() && p0 <= runs.back().second + kMergeGap)
          runs.back().second = p1;
        else
          runs.push_back({p0, p1});
      }
      if (runs.size() > kMostRuns) return {{0u, (row1 - row0) * rw}};
    }
    return runs;
  }

  // Exclusive scan of `n` uints in place; level sums in `keep` (alive until submit).
  void recordScan(vk::CommandList& cmd, const vk::Buffer& data, uint64_t n,
                  std::vector<vk::Buffer>& keep) {
    uint64_t blocks = (n + 1023) / 1024;
    keep.push_back(ctx_.createBuffer(std::max<uint64_t>(blocks, 1) * 4, "hider.scanSums"));
    const vk::Buffer& sums = keep.back();
    ScanPush push{uint32_t(n), {0, 0, 0}};
    vk::BufferRange b[] = {data, sums};
    dispatch2D(cmd, lazy(scan_, "hide/scan.comp", 2, sizeof(ScanPush)), b, &push, sizeof(push),
               blocks);
    cmd.barrier();
    if (blocks > 1) {
      size_t level = keep.size() - 1;
      recordScan(cmd, keep[level], blocks, keep);
      vk::BufferRange b2[] = {data, keep[level]};
      dispatch2D(cmd, lazy(scanAdd_, "hide/scan_add.comp", 2, sizeof(ScanPush)), b2, &push,
                 sizeof(push), blocks);
      cmd.barrier();
    }
  }

  vk::Context& ctx_;
  HiderOptions opt_;
  int filterId_ = 0;
  int cropX0_ = 0, cropY0_ = 0, cropX1_ = 0, cropY1_ = 0;
  int mx_ = 0, my_ = 0;
  int regionX0_ = 0, regionY0_ = 0, regionW_ = 0, regionH_ = 0;
  size_t maxBinding_ = 0;
  uint32_t maxSlots_ = 0;
  // Kernels that only some frames need (those of transparent micropolygons: prefix sum, row
  // offsets, scatter, the layered compositor; the smooth raster and its contest passes; the
  // filter's other colour sources) are built the first time a frame needs them.
  const vk::Pipeline& lazy(std::shared_ptr<vk::Pipeline>& slot, const char* path, uint32_t buffers,
                           uint32_t pushBytes, const std::string& defines = "",
                           std::vector<vk::BindingKind> kinds = {}) {
    if (!slot) slot = kernel(ctx_, path, defines, buffers, pushBytes, std::move(kinds));
    return *slot;
  }
  const vk::Pipeline& sampleKernel() {
    std::vector<vk::BindingKind> kinds = poolKinds(10);
    kinds[9] = vk::BindingKind::TexelRgba32f;  // mpColour
    return lazy(sample_, "hide/sample.comp", 10, sizeof(SamplePush), sampleDefines_, kinds);
  }
  // The opaque raster without (smooth false) or with the colour stores and contested bits of
  // smooth-shaded micropolygons; the smooth one comes with its contest passes.
  const vk::Pipeline& rasterKernel(bool smooth) {
    std::vector<vk::BindingKind> kinds = poolKinds(11);
    kinds[4] = vk::BindingKind::TexelRg32ui;     // rects
    kinds[9] = vk::BindingKind::TexelR32ui;      // band slots
    kinds[10] = vk::BindingKind::TexelRgba32ui;  // band info
    const std::string defines =
        strataDefines_ + "#define SMOOTH_RASTER " + (smooth ? "1" : "0") + "\n";
    if (smooth) {
      lazy(contestList_, "hide/contest_list.comp", 2, sizeof(ScanPush), "",
           {vk::BindingKind::TexelR32ui, vk::BindingKind::Storage});
      lazy(resolve_, "hide/resolve.comp", 8, sizeof(ResolvePush), strataDefines_, poolKinds(8));
      lazy(resolveArgs_, "hide/resolve_args.comp", 1, sizeof(ScanPush));
    }
    return lazy(smooth ? rasterSmooth_ : raster_, "hide/raster.comp", 11, sizeof(RasterPush),
                defines, std::move(kinds));
  }
  // filter.comp QUANTIZE: 0 floats; 1 bytes, where empty pixels are 0 whatever their noise
  // (ByteQuantize::zeroIgnoresNoise, min 0) and the filter leaves the zeros the output starts
  // as; 2 bytes, empty pixels written too.
  int quantizeVariant() const {
    if (!opt_.quantizeBytes) return 0;
    const HiderOptions::ByteQuantize& q = *opt_.quantizeBytes;
    return HiderOptions::ByteQuantize::zeroIgnoresNoise(q.dither, q.min) && q.min == 0 ? 1 : 2;
  }
  const vk::Pipeline& filterKernel(ColourSource source) {
    return lazy(
        filters_[source], "filter/filter.comp", 6, sizeof(FilterPush),
        filterDefines_ + "#define COLOUR_SOURCE " + std::to_string(source) + "\n",
        {vk::BindingKind::TexelRgba32f, vk::BindingKind::TexelRg32ui, vk::BindingKind::Storage,
         vk::BindingKind::Storage, vk::BindingKind::TexelR32ui, vk::BindingKind::TexelRgba32f});
  }
  // Bindings 0-3 of the sampling kernels: the pool read as texel buffers (hide/pool.glsl),
  // the rest storage buffers.
  static std::vector<vk::BindingKind> poolKinds(uint32_t bindings) {
    std::vector<vk::BindingKind> k(bindings, vk::BindingKind::Storage);
    k[0] = k[1] = vk::BindingKind::TexelRgba32f;
    k[2] = vk::BindingKind::TexelR32f;
    k[3] = vk::BindingKind::TexelRgba32ui;
    return k;
  }
  std::string sampleDefines_, strataDefines_, filterDefines_;
  std::shared_ptr<vk::Pipeline> project_, setup_, scan_, scanAdd_, rowOffsets_, scatter_, sample_,
      raster_, rasterSmooth_, resolve_, resolveArgs_, contestList_, bandBin_, bandArgs_;
  std::shared_ptr<vk::Pipeline> filters_[3];  // by ColourSource
  vk::Buffer verts_[4], gridInfo_;            // the pool (common.glsl): verts0-2 and mpColour
  std::vector<vk::Buffer> retired_;
  uint32_t slots_ = 0, capacity_ = 0;
  HiderStats stats_;
  // Last: destroyed first, so builds still running finish before the members they set go.
  HostFuture<void> resolveKernels_[3];
};

}  // namespace

std::unique_ptr<Hider> Hider::create(vk::Context& ctx, const HiderOptions& options) {
  return std::make_unique<HiderImpl>(ctx, options);
}

}  // namespace tessera::hider
