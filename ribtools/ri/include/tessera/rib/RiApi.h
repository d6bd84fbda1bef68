// The C++ side of the RI C API (libtessera_ri.so): how the renderer receives the requests a
// C program makes through ri.h.
//
// RiBegin(RI_NULL) (or RiBegin("")) sends every request of that context, as Requests, to:
//   1. a handler made by the factory installed with setRenderHandlerFactory(), created at
//      RiBegin and destroyed at RiEnd (the renderer finishes its work in the destructor or at
//      WorldEnd), else
//   2. the handler installed with setRenderHandler() (owned by the caller), else
//   3. an ASCII RIB writer on stdout.
// RiBegin("name.rib") always writes RIB to that file (".gz": gzip); RiOption("rib",
// "format", {"binary"}) before RiBegin selects the binary encoding, and "compression"
// {"gzip"} forces gzip.
//
// Requests from the API carry loc.file "<api>" and loc.line = the request's sequence number.
// Procedurals with user subdivide functions are expanded at once (subdivfunc(data,
// RI_INFINITY), then freefunc), as RIB output requires; the built-in RiProcDelayedReadArchive,
// RiProcRunProgram and RiProcDynamicLoad become Procedural requests.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "tessera/rib/Request.h"

namespace tessera::rib {

__attribute__((visibility("default"))) void setRenderHandler(RequestHandler* handler);
using RenderHandlerFactory = std::function<std::unique_ptr<RequestHandler>()>;
__attribute__((visibility("default"))) void setRenderHandlerFactory(RenderHandlerFactory f);

class DeclarationTable;

// While one exists, Ri* calls go to `handler`: the renderer wraps the call of a DynamicLoad
// procedural's Subdivide (or any plug-in code that uses ri.h) in one, so the plug-in's
// RiSphere(...) lands in the graphics state that is reading the scene. `decls` (optional)
// seeds the context's declarations, e.g. with the reader's. `onError` (optional) receives the
// context's RI errors (code, severity RIE_INFO..RIE_SEVERE, message) instead of the
// RiErrorHandler, so the renderer can report them where the plug-in was called. Nests;
// restores the previous context when destroyed.
using RiErrorSink = std::function<void(int code, int severity, const std::string& message)>;
class __attribute__((visibility("default"))) ScopedRiContext {
 public:
  explicit ScopedRiContext(RequestHandler& handler, const DeclarationTable* decls = nullptr,
                           RiErrorSink onError = {});
  ~ScopedRiContext();
  ScopedRiContext(const ScopedRiContext&) = delete;
  ScopedRiContext& operator=(const ScopedRiContext&) = delete;

 private:
  void* previous_;
  void* context_;
};

}  // namespace tessera::rib
