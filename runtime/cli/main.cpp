// tessera [options] file.rib ...: renders RIB files ("-" reads standard input).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <future>
#include <memory>
#include <string>
#include <vector>

#include "runtime/output/Display.h"
#include "runtime/render/Renderer.h"
#include "runtime/state/GraphicsState.h"
#include "runtime/state/SearchPath.h"
#include "runtime/util/Parallel.h"
#include "runtime/vk/Context.h"
#include "tessera/rib/Reader.h"

namespace {

const char* kUsage =
    "usage: tessera [options] file.rib ...   (\"-\" reads standard input)\n"
    "  --stats             print device, per-pass GPU and host times, grids, micropolygons,\n"
    "                      shaded points and peak memory after each frame\n"
    "  --progress          print percent complete as batches finish\n"
    "  --device NAME       Vulkan device by name substring or index (also $TESSERA_DEVICE)\n"
    "  -I DIR, --shaderpath DIR\n"
    "                      search DIR for shaders before the standard library\n"
    "  -h, --help          this text\n";

// Creates the Vulkan context in the background from start-up, and the renderer when the first
// world ends: the renderer's host work (primitives, shaders, splitting) runs while the driver
// still loads (about 100 ms on lavapipe, most of it one thread mapping LLVM), and its first
// GPU step waits for the context.
class LazyRenderer : public tessera::state::WorldRenderer {
 public:
  LazyRenderer(const tessera::vk::ContextOptions& o, tessera::render::RenderOptions ro,
               tessera::state::DiagnosticSink sink, bool stats)
      : owned_(tessera::vk::Context::createAsync(o).share()),
        // The renderer's view of it: resolved by the first thread that waits for it.
        context_(std::async(std::launch::deferred, [owned = owned_] { return owned.get().get(); })
                     .share()),
        options_(std::move(ro)),
        sink_(std::move(sink)),
        stats_(stats) {}
  void renderWorld(const tessera::state::World& w) override {
    // Display modules on Option "searchpath" "display" come before the built-in writers.
    tessera::output::setDisplaySearchPath(
        tessera::state::searchDirectories(w.options.searchPath("display"), {}));
    if (!renderer_) {
      // The image writers load on a background thread while the world is diced and shaded;
      // writing a display waits for them. Not before the context exists: dlopen is serialised
      // by the dynamic loader's lock, and loading beside the Vulkan driver delayed the device
      // (on the critical path) by the whole load.
      std::vector<std::string> types;
      for (const auto& d : w.options.displays) types.push_back(d.type);
      preload_ = tessera::hostAsync([context = context_, types] {
        try {
          context.get();
        } catch (...) {
          return;  // the renderer reports the failure
        }
        for (const std::string& t : types) tessera::output::preloadDisplayModule(t);
      });
      renderer_ = std::make_unique<tessera::render::Renderer>(context_, options_, sink_);
    }
    renderer_->renderWorld(w);
    if (stats_) std::printf("%s", renderer_->statsText().c_str());
  }
  size_t errors() const { return renderer_ ? renderer_->errorCount() : 0; }
  // Writes the pipeline cache so the next run starts warm.
  void finish() {
    if (tessera::vk::Context* c = created()) c->savePipelineCache();
  }
  ~LazyRenderer() override {
    renderer_.reset();
    if (preload_.valid()) preload_.wait();
    if (tessera::vk::Context* c = created()) c->savePipelineCache();
  }

 private:
  // The context once created; null when creation failed (the renderer reported it).
  tessera::vk::Context* created() const {
    try {
      return owned_.get().get();
    } catch (...) {
      return nullptr;
    }
  }
  std::shared_future<std::unique_ptr<tessera::vk::Context>> owned_;
  std::shared_future<tessera::vk::Context*> context_;
  tessera::HostFuture<void> preload_;
  std::unique_ptr<tessera::render::Renderer> renderer_;
  tessera::render::RenderOptions options_;
  tessera::state::DiagnosticSink sink_;
  bool stats_;
};

}  // namespace

int main(int argc, char** argv) {
  auto start = std::chrono::steady_clock::now();
  tessera::vk::ContextOptions co;
  tessera::render::RenderOptions ro;
  bool stats = false;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&](const char* what) -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "tessera: %s needs a value\n%s", what, kUsage);
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--stats")
      stats = true;
    else if (a == "--progress")
      ro.progress = true;
    else if (a == "--device")
      co.device = value("--device");
    else if (a.rfind("--device=", 0) == 0)
      co.device = a.substr(9);
    else if (a == "-I" || a == "--shaderpath")
      ro.shaderDirs.push_back(value(a.c_str()));
    else if (a.rfind("-I", 0) == 0 && a.size() > 2)
      ro.shaderDirs.push_back(a.substr(2));
    else if (a == "-h" || a == "--help") {
      std::printf("%s", kUsage);
      return 0;
    } else if (a != "-" && a[0] == '-') {
      std::fprintf(stderr, "tessera: unknown option %s\n%s", a.c_str(), kUsage);
      return 2;
    } else
      files.push_back(a);
  }
  if (files.empty()) {
    std::fprintf(stderr, "%s", kUsage);
    return 2;
  }
  size_t diagErrors = 0;
  auto sink = [&](const tessera::rib::Diagnostic& d) {
    if (d.severity == tessera::rib::Severity::Error || d.severity == tessera::rib::Severity::Severe)
      ++diagErrors;
    std::fprintf(stderr, "%s\n", tessera::rib::formatDiagnostic(d).c_str());
  };
  int status = 0;
  try {
    // The renderer's diagnostics follow the ErrorHandler of the file being read.
    tessera::state::GraphicsState* active = nullptr;
    auto renderSink = [&](const tessera::rib::Diagnostic& d) {
      if (active)
        active->diagnose(d);
      else
        sink(d);
    };
    // The threads the frame loop hands work to start before the Vulkan driver loads: one
    // created while it loads waits for the dynamic loader's lock until it is done (40-60 ms on
    // lavapipe; runtime/util/Parallel.h). The driver's environment is set before any of them.
    tessera::vk::Context::trimDriverLoading();
    tessera::startHostThreads(4);
    // Starts the Vulkan context.
    LazyRenderer renderer(co, ro, renderSink, stats);
    for (const std::string& f : files) {
      tessera::state::GraphicsState gs(&renderer, sink);
      gs.setSourceFile(f);
      // ErrorHandler "abort": stop with exit status 1 at the first error.
      gs.setAbortHandler([] {
        std::fflush(stdout);
        std::fflush(stderr);
        std::_Exit(1);
      });
      active = &gs;
      tessera::rib::Reader reader(gs);
      reader.setDiagnosticHandler(sink);
      if (!reader.readFile(f)) status = 1;
      active = nullptr;
    }
    if (diagErrors || renderer.errors()) status = 1;
    renderer.finish();
    if (stats) {
      double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
              .count();
      std::printf("wall ms: %.1f\n", ms);
    }
    // Tearing the Vulkan device and driver down costs a large part of a small render's time on
    // lavapipe; the images are written and the cache saved, so leave without it.
    std::fflush(stdout);
    std::fflush(stderr);
    std::_Exit(status);
  } catch (const tessera::vk::Error& e) {
    std::fprintf(stderr, "tessera: GPU error: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tessera: error: %s\n", e.what());
    return 3;
  }
  return status;
}
