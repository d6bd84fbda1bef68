// The production RIB tools behind `ribtool` ("RenderMan in the Production Process", 1999
// course notes): info, check, edit (a constant-memory stream filter, the notes' ribEdit) and
// cat. Each is a library function so tests and other programs can run it in-process.
#pragma once

#include <iosfwd>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "tessera/rib/Reader.h"
#include "tessera/rib/Writer.h"

namespace tessera::rib {

// ---- info: displays, image options, cameras, lights, named objects, shaders, textures.
// Returns the exit status (0, or 1 on unreadable/erroneous input).
int ribInfo(const std::vector<std::string>& files, std::ostream& out, std::ostream& err);

// ---- check: resolves every shader, texture, archive and procedural on the search paths
// (the file's Option "searchpath" ..., with '&' = previous and '@' = the defaults below),
// validates primitive-variable counts, reports each problem as file:line: error: ...
struct CheckOptions {
  std::vector<std::string> shaderPath, texturePath, archivePath, proceduralPath;
};
// The defaults: $TESSERA_SHADERPATH etc. (':'-separated), else for shaders the standard
// library built next to the running executable (<bindir>/../shaders).
CheckOptions defaultCheckOptions();
int ribCheck(const std::vector<std::string>& files, const CheckOptions& opt, std::ostream& out);

// ---- edit: a RequestHandler that filters a request stream into another handler.
struct EditOptions {
  int xres = 0, yres = 0;                             // Format (keeps the pixel aspect)
  std::string displayName, displayType, displayMode;  // the primary Display
  float pixelSamplesX = 0, pixelSamplesY = 0;         // PixelSamples
  float shadingRate = 0;                              // every ShadingRate, and one at WorldBegin
  std::vector<Request> insertBeforeWorld;             // e.g. Option requests (--option)
  std::set<std::string> remove;                       // identifier names to delete
  std::map<std::string, std::string> replace;         // identifier name -> archive file
  std::set<std::string> matte;                        // identifier names made matte
  std::map<std::string, std::string> shaderSwap;      // shader name -> new shader name
  std::map<std::string, std::vector<Param>> shaderParams;  // shader name -> params to set
  std::string camera;                                      // select the `Camera "name"` camera
  int cameraIndex = -1;  // or the N-th Camera request in force (0 = the first defined)
};

// Parses RIB text (for --option / --param values) with the predefined declarations.
bool parseRibText(const std::string& text, std::vector<Request>* out, std::string* error);

class EditFilter : public RequestHandler {
 public:
  EditFilter(RequestHandler& out, EditOptions opt);
  void request(const Request& r) override;
  void archiveRecord(const std::string& type, const std::string& text,
                     const SourceLoc& loc) override;
  // Problems found while editing (a --camera that was never defined, ...).
  const std::vector<std::string>& problems() const { return problems_; }
  void finish();  // call at end of input

 private:
  void emit(const Request& r);
  void process(const Request& r);
  void flushHeld();
  void beforeWorld();
  void identifier(const Request& r, const std::string& name, bool held);

  RequestHandler& out_;
  EditOptions opt_;
  std::vector<std::string> problems_;
  // named-object state
  int depth_ = 0;              // AttributeBegin nesting
  std::vector<Request> held_;  // an AttributeBegin block's start, until its name is known
  bool holding_ = false;
  int dropTo_ = -1;  // dropping until AttributeEnd returns to this depth
  bool dropEmitEnd_ = false;
  // frame state
  bool inWorld_ = false, sawFormat_ = false, sawDisplay_ = false, sawPixelSamples_ = false;
  // camera selection
  struct Mat {
    float m[16];
  };
  std::vector<Mat> ctmStack_;
  Mat ctm_;
  std::unique_ptr<Request> projection_;
  // The camera description a `Camera` request saves (RISpec 3.2 / PRMan): its transform and the
  // Projection, ScreenWindow and Clipping in force. Cameras defined in a frame end with it.
  struct SavedCamera {
    std::string name;
    Mat ctm;
    std::shared_ptr<Request> projection, screenWindow, clipping;
    size_t frameDepth = 0;
  };
  std::vector<SavedCamera> cameras_;
  std::shared_ptr<Request> screenWindow_, clipping_;
  struct FrameSaved {
    Mat ctm;
    std::unique_ptr<Request> projection;
    std::shared_ptr<Request> screenWindow, clipping;
  };
  std::vector<FrameSaved> frames_;
};

// ---- cat: re-emits the input as formatted ASCII, binary or gzip.
struct CatOptions {
  WriterOptions writer;
  bool expandArchives = false;
};
int ribCat(const std::vector<std::string>& files, const std::string& output, const CatOptions& opt,
           std::ostream& err);

// Formats a parameter's values as RIB text ("[1 0 0]"), eliding long arrays.
std::string formatValues(const Param& p, size_t maxValues = 16);

}  // namespace tessera::rib
