// ribtool: info, check, edit, cat — the production RIB tools (see tessera/rib/Tools.h).
#include <sys/resource.h>
#include <sys/stat.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "tessera/rib/SearchPath.h"
#include "tessera/rib/Tools.h"

using namespace tessera::rib;

namespace {
const char* kUsage = R"(usage: ribtool <verb> [options] [file.rib ...]   ("-" or no file: stdin)

  info  file.rib ...     displays, image options, cameras, lights with their shaders and
                         parameters, named objects (Attribute "identifier" "name") and their
                         hierarchy, object instances, shaders and textures used
  check file.rib ...     resolves every shader, texture, archive and procedural on the search
                         paths and validates primitive-variable counts; exit status 1 if
                         anything is missing or wrong
      --shaderpath P --texturepath P --archivepath P --proceduralpath P   (':'-separated;
                         defaults: $TESSERA_SHADERPATH ..., the built shader library)
  edit [edits] [in.rib]  stream filter (constant memory) to stdout or -o out.rib:
      --res W H                  Format resolution
      --display-name N  --display-type T  --display-mode M   the primary Display
      --pixelsamples X Y         PixelSamples
      --shadingrate R            every ShadingRate (and one after WorldBegin)
      --option 'RIB text'        requests inserted before WorldBegin (e.g. an Option)
      --remove NAME              delete the attribute block named NAME
      --replace NAME FILE        replace the block named NAME by ReadArchive "FILE"
      --matte NAME               make the block named NAME a matte object
      --shader OLD NEW           swap shader OLD for NEW (any shader type)
      --param SHADER TOKEN VALUE set a parameter of SHADER (VALUE in RIB syntax, TOKEN may
                                 carry an inline declaration: "uniform float Kx")
      --camera NAME              render through the camera saved by Camera "NAME"
                                 (its transform, Projection, ScreenWindow and Clipping)
      --camera-index N           ... by the N-th Camera request in force (0 = first)
  read [in.rib ...]      parse only (no output): requests, values, bytes, seconds, MB/s
  cat [in.rib ...]       re-emit the stream; to stdout or -o out
      --ascii | --binary   --gzip   --expand (inline ReadArchive)
)";

int usage() {
  std::fputs(kUsage, stderr);
  return 2;
}

struct Args {
  std::vector<std::string> v;
  size_t k = 0;
  bool more() const { return k < v.size(); }
  const std::string& next() { return v[k++]; }
  bool need(size_t n) const { return k + n <= v.size(); }
};

int runInfo(Args& a) {
  std::vector<std::string> files;
  while (a.more()) files.push_back(a.next());
  if (files.empty()) files.push_back("-");
  return ribInfo(files, std::cout, std::cerr);
}

int runCheck(Args& a) {
  CheckOptions o = defaultCheckOptions();
  std::vector<std::string> files;
  while (a.more()) {
    std::string s = a.next();
    if (s == "--shaderpath" && a.more())
      o.shaderPath = splitSearchPath(a.next());
    else if (s == "--texturepath" && a.more())
      o.texturePath = splitSearchPath(a.next());
    else if (s == "--archivepath" && a.more())
      o.archivePath = splitSearchPath(a.next());
    else if (s == "--proceduralpath" && a.more())
      o.proceduralPath = splitSearchPath(a.next());
    else if (s.size() > 1 && s[0] == '-' && s != "-")
      return usage();
    else
      files.push_back(s);
  }
  if (files.empty()) files.push_back("-");
  return ribCheck(files, o, std::cout);
}

int runEdit(Args& a) {
  EditOptions o;
  std::string input = "-", output = "-";
  WriterOptions w;
  auto fail = [](const std::string& m) {
    std::cerr << "ribtool edit: " << m << "\n";
    return 2;
  };
  while (a.more()) {
    std::string s = a.next();
    if (s == "--res" && a.need(2)) {
      o.xres = std::atoi(a.next().c_str());
      o.yres = std::atoi(a.next().c_str());
      if (o.xres <= 0 || o.yres <= 0) return fail("bad --res");
    } else if (s == "--display-name" && a.need(1))
      o.displayName = a.next();
    else if (s == "--display-type" && a.need(1))
      o.displayType = a.next();
    else if (s == "--display-mode" && a.need(1))
      o.displayMode = a.next();
    else if (s == "--pixelsamples" && a.need(2)) {
      o.pixelSamplesX = float(std::atof(a.next().c_str()));
      o.pixelSamplesY = float(std::atof(a.next().c_str()));
      if (o.pixelSamplesX <= 0 || o.pixelSamplesY <= 0) return fail("bad --pixelsamples");
    } else if (s == "--shadingrate" && a.need(1)) {
      o.shadingRate = float(std::atof(a.next().c_str()));
      if (o.shadingRate <= 0) return fail("bad --shadingrate");
    } else if (s == "--option" && a.need(1)) {
      std::vector<Request> reqs;
      std::string err;
      if (!parseRibText(a.next(), &reqs, &err)) return fail("--option: " + err);
      o.insertBeforeWorld.insert(o.insertBeforeWorld.end(), reqs.begin(), reqs.end());
    } else if (s == "--remove" && a.need(1))
      o.remove.insert(a.next());
    else if (s == "--replace" && a.need(2)) {
      std::string n = a.next();
      o.replace[n] = a.next();
    } else if (s == "--matte" && a.need(1))
      o.matte.insert(a.next());
    else if (s == "--shader" && a.need(2)) {
      std::string from = a.next();
      o.shaderSwap[from] = a.next();
    } else if (s == "--param" && a.need(3)) {
      std::string shader = a.next(), token = a.next(), value = a.next();
      std::vector<Request> reqs;
      std::string err, text = "Surface \"x\" \"" + token + "\" " + value;
      if (!parseRibText(text, &reqs, &err) || reqs.size() != 1 || reqs[0].params.size() != 1)
        return fail("--param " + shader + " " + token + ": " + err);
      o.shaderParams[shader].push_back(reqs[0].params[0]);
    } else if (s == "--camera" && a.need(1))
      o.camera = a.next();
    else if (s == "--camera-index" && a.need(1)) {
      const std::string v = a.next();
      char* end = nullptr;
      long idx = std::strtol(v.c_str(), &end, 10);
      if (v.empty() || *end || idx < 0) return fail("bad --camera-index " + v);
      o.cameraIndex = int(idx);
    } else if (s == "-o" && a.need(1))
      output = a.next();
    else if (s == "--binary")
      w.encoding = Encoding::Binary;
    else if (s == "--gzip")
      w.gzip = true;
    else if (s == "-" || s[0] != '-')
      input = s;
    else
      return usage();
  }
  Writer out(output, writerOptionsForPath(output, w));
  if (!out.ok()) return fail("cannot write " + output + ": " + out.error());
  EditFilter filter(out, o);
  Reader reader(filter);
  reader.setExpandArchives(false);
  reader.setCheckPrimitiveVariables(false);
  reader.setDiagnosticHandler(
      [](const Diagnostic& d) { std::cerr << formatDiagnostic(d) << "\n"; });
  bool ok = reader.readFile(input);
  filter.finish();
  for (const auto& p : filter.problems()) {
    std::cerr << "ribtool edit: " << p << "\n";
    ok = false;
  }
  if (!out.close()) return fail("writing " + output + ": " + out.error());
  return ok ? 0 : 1;
}

// Parse-only throughput: a handler that touches every request and discards it.
int runRead(Args& a) {
  struct Count : RequestHandler {
    long requests = 0;
    size_t values = 0;
    void request(const Request& r) override {
      ++requests;
      for (const Param& p : r.params) values += p.valueCount();
      for (const Arg& x : r.args) values += x.fa.size() + x.ia.size() + 1;
    }
  } h;
  std::vector<std::string> files;
  while (a.more()) files.push_back(a.next());
  if (files.empty()) files.push_back("-");
  Reader reader(h);
  reader.setExpandArchives(false);
  reader.setDiagnosticHandler(
      [](const Diagnostic& d) { std::cerr << formatDiagnostic(d) << "\n"; });
  auto cpu = [] {
    rusage u;
    getrusage(RUSAGE_SELF, &u);
    return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
           1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
  };
  const double c0 = cpu();
  auto t0 = std::chrono::steady_clock::now();
  bool ok = true;
  size_t bytes = 0;
  for (const auto& f : files) {
    ok = reader.readFile(f) && ok;
    struct stat st;
    if (f != "-" && ::stat(f.c_str(), &st) == 0) bytes += size_t(st.st_size);
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double c = cpu() - c0;
  // CPU time too: on a shared machine the wall time includes waiting for the core.
  std::printf(
      "%ld requests, %zu values, %zu bytes: wall %.3f s (%.1f MB/s), cpu %.3f s (%.1f MB/s)\n",
      h.requests, h.values, bytes, s, s > 0 ? double(bytes) / 1e6 / s : 0.0, c,
      c > 0 ? double(bytes) / 1e6 / c : 0.0);
  return ok ? 0 : 1;
}

int runCat(Args& a) {
  CatOptions o;
  std::string output = "-";
  std::vector<std::string> files;
  while (a.more()) {
    std::string s = a.next();
    if (s == "--binary")
      o.writer.encoding = Encoding::Binary;
    else if (s == "--ascii")
      o.writer.encoding = Encoding::Ascii;
    else if (s == "--gzip")
      o.writer.gzip = true;
    else if (s == "--expand")
      o.expandArchives = true;
    else if (s == "-o" && a.more())
      output = a.next();
    else if (s.size() > 1 && s[0] == '-')
      return usage();
    else
      files.push_back(s);
  }
  if (files.empty()) files.push_back("-");
  o.writer = writerOptionsForPath(output, o.writer);
  return ribCat(files, output, o, std::cerr);
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage();
  Args a;
  for (int k = 2; k < argc; ++k) a.v.push_back(argv[k]);
  std::string verb = argv[1];
  if (verb == "info") return runInfo(a);
  if (verb == "check") return runCheck(a);
  if (verb == "edit") return runEdit(a);
  if (verb == "cat") return runCat(a);
  if (verb == "read") return runRead(a);
  if (verb == "-h" || verb == "--help" || verb == "help") {
    std::fputs(kUsage, stdout);
    return 0;
  }
  return usage();
}
