// The frame loop: at WorldEnd the graphics state hands over the world; the renderer builds the
// primitives, resolves shaders, splits on the host, groups grids by shading group (one linked
// kernel per displacement + surface + atmosphere, lights switched inside), fills the shading
// ABI buffers and dispatches dice -> shade -> hide in large batches, then resolves the hider
// and writes the displays.
#pragma once

#include <functional>
#include <future>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "runtime/hider/Hider.h"
#include "runtime/render/ShaderLibrary.h"
#include "runtime/state/GraphicsState.h"
#include "runtime/vk/Context.h"

namespace tessera::render {

struct RenderOptions {
  bool progress = false;      // percent complete on stderr as batches finish
  bool writeDisplays = true;  // false: keep the image in memory only (tests)
  // A frame whose only display stores 8-bit RGBA is quantized by the filter pass: lastImage()
  // then holds those bytes (rgba8) instead of floats. false keeps the float image.
  bool quantizeOnDevice = true;
  std::vector<std::string> shaderDirs;          // searched before the standard library (-I)
  std::vector<std::string> standardShaderDirs;  // empty: defaultStandardShaderDirs()
  uint32_t maxBatchGrids = 4096;
  // Point blocks per batch (<= binding range). Later batches and the hider's sample bands reuse
  // this memory, so it is most of what a frame touches for the first time: 48 MiB cut 1080p's
  // kernel time (page zeroing) from 0.23-0.33 to 0.15 s against 96; below 32 MiB the smaller
  // sample bands cost more than the pages saved.
  size_t maxBatchPointBytes = size_t(48) << 20;
  // Shader printf() output, a batch at a time, in order per grid and point (null: stdout);
  // printfWords: capacity of the messages buffer (records beyond it are lost, with a warning).
  std::function<void(const std::string&)> printfOutput;
  uint32_t printfWords = 1u << 18;
};

struct FrameStats {
  uint64_t primitives = 0, grids = 0, shadedPoints = 0, micropolygons = 0, samples = 0;
  uint64_t culled = 0, eyeSplitDiscarded = 0, batches = 0, groups = 0;
  std::map<std::string, double> gpuMs;   // per pass (dice, shade, hide, resolve ...)
  std::map<std::string, double> hostMs;  // per host phase (prepare, split, link, ...)
  size_t peakBytes = 0;
  std::string device;
};

class Renderer : public state::WorldRenderer {
 public:
  Renderer(vk::Context& ctx, RenderOptions options, state::DiagnosticSink diagnostics);
  // A context still being created (the CLI starts the Vulkan driver at start-up): a frame's
  // host work (primitives, shaders, splitting) runs while it loads, and waits for it at the
  // first GPU step. A failed creation rethrows there.
  Renderer(std::shared_future<vk::Context*> context, RenderOptions options,
           state::DiagnosticSink diagnostics);
  ~Renderer() override;
  void renderWorld(const state::World& world) override;

  // The last frame's pixels and statistics.
  const hider::Image& lastImage() const { return lastImage_; }
  const FrameStats& lastStats() const { return lastStats_; }
  size_t frames() const { return frames_; }
  size_t errorCount() const { return errors_; }
  // Human-readable statistics of the last frame (for --stats).
  std::string statsText() const;

 private:
  struct Frame;
  void report(rib::Severity s, const rib::SourceLoc& loc, const std::string& msg);
  // Hands a submitted batch's printf() records to the printf output and empties the buffer;
  // returns the words lost to a full buffer.
  size_t flushPrintf(const vk::Buffer& messages, size_t capacityWords,
                     const std::vector<std::string>& strings);

  vk::Context& ctx() const { return *context_.get(); }  // waits for it the first time

  std::shared_future<vk::Context*> context_;
  RenderOptions options_;
  state::DiagnosticSink diagnostics_;
  ShaderLibrary library_;
  hider::Image lastImage_;
  FrameStats lastStats_;
  std::set<std::string> unsupportedWarned_;
  std::set<std::string> textureWarned_;  // textureinfo() warnings: once per renderer
  size_t frames_ = 0;
  size_t errors_ = 0;
};

}  // namespace tessera::render
