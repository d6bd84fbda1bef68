#include "Prelude.h"

#include <algorithm>
#include <cctype>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <vector>

#include "tessera/embedded.h"

namespace tessera::sl {

namespace {

// Compiler-side helpers (the language semantics; noise & co. live in kernels/sl/).
const char* kPrelude = R"GLSL(
float tsl_pow(float x, float y) { return (x < 0.0 && y != floor(y)) ? 0.0 : (x == 0.0 && y <= 0.0 ? (y == 0.0 ? 1.0 : 0.0) : sign(x) * pow(abs(x), y) * (x < 0.0 && mod(y, 2.0) == 0.0 ? -1.0 : 1.0)); }
vec3 tsl_pow3(vec3 x, float y) { return vec3(tsl_pow(x.x, y), tsl_pow(x.y, y), tsl_pow(x.z, y)); }
float tsl_atan2(float y, float x) { return (x == 0.0 && y == 0.0) ? 0.0 : atan(y, x); }
vec3 tsl_smoothstep3(vec3 a, vec3 b, vec3 x) { return vec3(tsl_smoothstep_f(a.x, b.x, x.x), tsl_smoothstep_f(a.y, b.y, x.y), tsl_smoothstep_f(a.z, b.z, x.z)); }
vec3 tsl_mod3(vec3 a, float b) { return vec3(tsl_mod_f(a.x, b), tsl_mod_f(a.y, b), tsl_mod_f(a.z, b)); }
void tsl_fresnel5(vec3 I, vec3 N, float eta, inout float Kr, inout float Kt) { vec3 R, T; tsl_fresnel(I, N, eta, Kr, Kt, R, T); }
vec3 tsl_normalize(vec3 v) { float l = length(v); return l > 0.0 ? v / l : vec3(0.0); }
vec3 tsl_faceforward(vec3 n, vec3 i) { return dot(i, g_Ng) > 0.0 ? -n : n; }
vec3 tsl_faceforward3(vec3 n, vec3 i, vec3 nref) { return dot(i, nref) > 0.0 ? -n : n; }
vec3 tsl_refract(vec3 i, vec3 n, float eta) { float idn = dot(i, n); float k = 1.0 - eta * eta * (1.0 - idn * idn); return k < 0.0 ? vec3(0.0) : eta * i - (eta * idn + sqrt(k)) * n; }
float tsl_depth(vec3 p) { vec4 r = tsl_matrices[TSL_MATRIX_CURRENT_TO_NDC] * vec4(p, 1.0); return r.w != 0.0 ? r.z / r.w : r.z; }
uint tsl_pw(uint at) { return texelFetch(tsl_paramsIn, int(at)).x; }
float tsl_pf(uint at) { return uintBitsToFloat(tsl_pw(at)); }
vec3 tsl_pv(uint at) { return vec3(tsl_pf(at), tsl_pf(at + 1u), tsl_pf(at + 2u)); }
mat4 tsl_pm(uint at) { mat4 m; for (int c = 0; c < 4; ++c) for (int r = 0; r < 4; ++r) m[c][r] = tsl_pf(at + uint(c * 4 + r)); return m; }
float tsl_rf(uint row) { return tsl_points[tsl_grid.dataBase + row * TSL_MAX_GRID_POINTS + tsl_kc]; }
vec3 tsl_rv(uint row) { return vec3(tsl_rf(row), tsl_rf(row + 1u), tsl_rf(row + 2u)); }
mat4 tsl_rm(uint row) { mat4 m; for (int c = 0; c < 4; ++c) for (int r = 0; r < 4; ++r) m[c][r] = tsl_rf(row + uint(c * 4 + r)); return m; }
void tsl_wf(uint row, float x) { tsl_points[tsl_grid.dataBase + row * TSL_MAX_GRID_POINTS + tsl_k] = x; }
void tsl_wv(uint row, vec3 x) { tsl_wf(row, x.x); tsl_wf(row + 1u, x.y); tsl_wf(row + 2u, x.z); }
// Neighbour exchange over the grid through shared memory. Every lane of the workgroup calls
// these (the generated code never calls them under divergent control flow).
shared float tsl_xch[3u * TSL_MAX_GRID_POINTS];
uint tsl_nbU() { uint i = tsl_k % tsl_grid.nu; return i + 1u < tsl_grid.nu ? min(tsl_k + 1u, 255u) : (tsl_k > 0u ? tsl_k - 1u : 0u); }
uint tsl_nbV() { uint j = tsl_k / tsl_grid.nu; return j + 1u < tsl_grid.nv ? min(tsl_k + tsl_grid.nu, 255u) : (tsl_k >= tsl_grid.nu ? tsl_k - tsl_grid.nu : tsl_k); }
float tsl_sgU() { uint i = tsl_k % tsl_grid.nu; return i + 1u < tsl_grid.nu ? 1.0 : (tsl_grid.nu > 1u ? -1.0 : 0.0); }
float tsl_sgV() { uint j = tsl_k / tsl_grid.nu; return j + 1u < tsl_grid.nv ? 1.0 : (tsl_grid.nv > 1u ? -1.0 : 0.0); }
float tsl_invDu() { return g_du != 0.0 ? 1.0 / g_du : 0.0; }
float tsl_invDv() { return g_dv != 0.0 ? 1.0 / g_dv : 0.0; }
// Differences (not divided by du/dv) of x along u and v: forward, backward on the last column/row.
vec2 tsl_diff1(float x) {
  barrier(); tsl_xch[tsl_k] = x; barrier();
  float a = tsl_xch[tsl_nbU()], b = tsl_xch[tsl_nbV()];
  return vec2(tsl_sgU() * (a - x), tsl_sgV() * (b - x));
}
void tsl_diff3(vec3 x, out vec3 dU, out vec3 dV) {
  barrier();
  tsl_xch[tsl_k] = x.x; tsl_xch[TSL_MAX_GRID_POINTS + tsl_k] = x.y; tsl_xch[2u * TSL_MAX_GRID_POINTS + tsl_k] = x.z;
  barrier();
  uint a = tsl_nbU(), b = tsl_nbV();
  dU = tsl_sgU() * (vec3(tsl_xch[a], tsl_xch[TSL_MAX_GRID_POINTS + a], tsl_xch[2u * TSL_MAX_GRID_POINTS + a]) - x);
  dV = tsl_sgV() * (vec3(tsl_xch[b], tsl_xch[TSL_MAX_GRID_POINTS + b], tsl_xch[2u * TSL_MAX_GRID_POINTS + b]) - x);
}
// True when b holds on any lane of the workgroup (masked loops run while any lane loops).
shared uint tsl_anyFlag;
bool tsl_any(bool b) {
  barrier();
  if (tsl_k == 0u) tsl_anyFlag = 0u;
  barrier();
  if (b) atomicOr(tsl_anyFlag, 1u);
  barrier();
  return tsl_anyFlag != 0u;
}
// A uniform variable that some points assigned under varying control flow: every point
// takes the value of a point that assigned it (the course notes' "Apodaca device").
shared uint tsl_apBits[3];
vec3 tsl_anyPoint3(vec3 x, bool assigned) {
  bool any = tsl_any(assigned);
  if (!any) return x;
  if (assigned) {
    atomicExchange(tsl_apBits[0], floatBitsToUint(x.x));
    atomicExchange(tsl_apBits[1], floatBitsToUint(x.y));
    atomicExchange(tsl_apBits[2], floatBitsToUint(x.z));
  }
  barrier();
  vec3 r = vec3(uintBitsToFloat(tsl_apBits[0]), uintBitsToFloat(tsl_apBits[1]), uintBitsToFloat(tsl_apBits[2]));
  barrier();
  return r;
}
float tsl_anyPoint_f(float x, bool assigned) { return tsl_anyPoint3(vec3(x, 0.0, 0.0), assigned).x; }
vec3 tsl_anyPoint_v(vec3 x, bool assigned) { return tsl_anyPoint3(x, assigned); }
shared uint tsl_apId;
uint tsl_anyPoint_u(uint x, bool assigned) {
  bool any = tsl_any(assigned);
  if (!any) return x;
  if (assigned) atomicExchange(tsl_apId, x);
  barrier();
  uint r = tsl_apId;
  barrier();
  return r;
}
float tsl_Du1(float x) { return tsl_diff1(x).x * tsl_invDu(); }
float tsl_Dv1(float x) { return tsl_diff1(x).y * tsl_invDv(); }
vec3 tsl_Du3(vec3 x) { vec3 a, b; tsl_diff3(x, a, b); return a * tsl_invDu(); }
vec3 tsl_Dv3(vec3 x) { vec3 a, b; tsl_diff3(x, a, b); return b * tsl_invDv(); }
float tsl_Deriv1(float n, float d) {
  vec2 dn = tsl_diff1(n), dd = tsl_diff1(d);
  return (dd.x != 0.0 ? dn.x / dd.x : 0.0) + (dd.y != 0.0 ? dn.y / dd.y : 0.0);
}
vec3 tsl_Deriv3(vec3 n, float d) {
  vec3 a, b; tsl_diff3(n, a, b); vec2 dd = tsl_diff1(d);
  return (dd.x != 0.0 ? a / dd.x : vec3(0.0)) + (dd.y != 0.0 ? b / dd.y : vec3(0.0));
}
float tsl_area(vec3 p) { vec3 a, b; tsl_diff3(p, a, b); return length(cross(a, b)); }
vec3 tsl_calculatenormal(vec3 p) {
  vec3 a, b; tsl_diff3(p, a, b);
  vec3 n = cross(a * tsl_invDu(), b * tsl_invDv());
  return (tsl_grid.flags & TSL_GRID_FLIP_NORMALS) != 0u ? -n : n;
}
// Filter width of x: |dx/du du| + |dx/dv dv| (the sum of the absolute differences).
float tsl_fwidth1(float x) { vec2 d = tsl_diff1(x); return abs(d.x) + abs(d.y); }
float tsl_filterstepW(int f, float e, float s, float w) { float d = w * tsl_fwidth1(s); return tsl_filterstep_f(f, e, s - 0.5 * d, s + 0.5 * d); }
float tsl_filterstep3W(int f, float e, float s0, float s1, float w) { float c = 0.5 * (s0 + s1), h = 0.5 * abs(s1 - s0); return tsl_filterstep_f(f, e, c - w * h, c + w * h); }
)GLSL";

struct Chunk {
  std::string name;
  std::string text;
  std::vector<std::string> refs;
  int order = 0;
};

bool identStart(char c) {
  return std::isalpha((unsigned char)c) || c == '_';
}
bool identChar(char c) {
  return std::isalnum((unsigned char)c) || c == '_';
}

// Splits GLSL text into top-level definitions: functions (name before '('), and global
// declarations ending with ';' (name before '=' / '[' / ';'). Preprocessor lines stay with the
// definition that follows them.
void split(const std::string& text, std::multimap<std::string, Chunk*>& byName,
           std::vector<std::unique_ptr<Chunk>>& all) {
  size_t i = 0, n = text.size();
  while (i < n) {
    while (i < n && std::isspace((unsigned char)text[i])) ++i;
    if (text.compare(i, 2, "//") == 0) {
      while (i < n && text[i] != '\n') ++i;
      continue;
    }
    if (text.compare(i, 2, "/*") == 0) {
      size_t e = text.find("*/", i + 2);
      i = e == std::string::npos ? n : e + 2;
      continue;
    }
    if (i < n && text[i] == '#') {
      // `#define NAME value` becomes a definition of its own; include guards are dropped.
      size_t e = text.find('\n', i);
      if (e == std::string::npos) e = n;
      std::string line = text.substr(i, e - i);
      i = e;
      std::vector<std::string> ids = identifiers(line);
      if (ids.size() >= 2 && ids[0] == "define") {
        auto ch = std::make_unique<Chunk>();
        ch->name = ids[1];
        ch->text = line;
        for (size_t k = 2; k < ids.size(); ++k) ch->refs.push_back(ids[k]);
        ch->order = int(all.size());
        byName.emplace(ch->name, ch.get());
        all.push_back(std::move(ch));
      }
      continue;
    }
    size_t start = i;
    int depth = 0;
    size_t end = std::string::npos;
    bool sawParenBeforeBrace = false;
    std::string name;
    size_t lastIdentEnd = 0;
    std::string lastIdent, prevIdent;
    while (i < n) {
      char c = text[i];
      if (c == '/' && i + 1 < n && text[i + 1] == '/') {
        while (i < n && text[i] != '\n') ++i;
        continue;
      }
      if (c == '/' && i + 1 < n && text[i + 1] == '*') {
        size_t e = text.find("*/", i + 2);
        i = e == std::string::npos ? n : e + 2;
        continue;
      }
      if (c == '#' && depth == 0) {
        while (i < n && text[i] != '\n') ++i;
        continue;
      }
      if (identStart(c) && (i == 0 || !identChar(text[i - 1]))) {
        size_t j = i;
        while (j < n && identChar(text[j])) ++j;
        if (depth == 0 && name.empty()) {
          prevIdent = lastIdent;
          lastIdent = text.substr(i, j - i);
          lastIdentEnd = j;
        }
        i = j;
        continue;
      }
      if (depth == 0 && name.empty() &&
          (c == '(' || c == '=' || c == '[' || c == ';' || c == '{')) {
        if (c == '{' && (lastIdent == "struct" || prevIdent == "struct"))
          name = lastIdent;
        else if (c == '{')
          name = lastIdent;  // struct Name { or layout block
        else
          name = lastIdent;
        if (c == '(') sawParenBeforeBrace = true;
      }
      if (c == '{' || c == '(' || c == '[') ++depth;
      if (c == '}' || c == ')' || c == ']') {
        --depth;
        if (depth == 0 && c == '}' && sawParenBeforeBrace) {
          end = i + 1;
          ++i;
          break;
        }
      }
      if (c == ';' && depth == 0) {
        end = i + 1;
        ++i;
        break;
      }
      ++i;
    }
    (void)lastIdentEnd;
    if (end == std::string::npos) end = n;
    std::string body = text.substr(start, end - start);
    bool blank = true;
    for (char c : body)
      if (!std::isspace((unsigned char)c)) blank = false;
    if (blank) continue;
    auto ch = std::make_unique<Chunk>();
    ch->name = name;
    ch->text = body;
    for (auto& id : identifiers(body))
      if (id != name) ch->refs.push_back(id);
    ch->order = int(all.size());
    byName.emplace(name, ch.get());
    all.push_back(std::move(ch));
  }
}

struct Library {
  std::multimap<std::string, Chunk*> byName;
  std::vector<std::unique_ptr<Chunk>> all;
  Library() {
    split(kPrelude, byName, all);
    // The SL run-time library (kernels/sl/*.glsl, except abi.glsl which every kernel has).
    std::vector<std::string> files;
    tessera::embedded::list_tessera_kernels(
        [](const char* path, void* user) {
          std::string p = path;
          if (p.rfind("sl/", 0) == 0 && p.size() > 5 && p.substr(p.size() - 5) == ".glsl" &&
              p != "sl/abi.glsl")
            static_cast<std::vector<std::string>*>(user)->push_back(p);
        },
        &files);
    for (auto& f : files) {
      std::string_view text;
      if (tessera::embedded::find_tessera_kernels(f, &text)) split(std::string(text), byName, all);
    }
  }
};

const Library& library() {
  static Library lib;
  return lib;
}

}  // namespace

std::vector<std::string> identifiers(const std::string& s) {
  std::vector<std::string> r;
  for (size_t i = 0; i < s.size();) {
    if (identStart(s[i]) && (i == 0 || !identChar(s[i - 1]))) {
      size_t j = i;
      while (j < s.size() && identChar(s[j])) ++j;
      r.push_back(s.substr(i, j - i));
      i = j;
    } else {
      ++i;
    }
  }
  return r;
}

std::string preludeFor(const std::string& code) {
  const Library& lib = library();
  std::set<const Chunk*> done;
  std::string out;
  // Depth-first, dependencies before their users.
  std::function<void(const std::string&)> visit = [&](const std::string& id) {
    auto range = lib.byName.equal_range(id);
    for (auto it = range.first; it != range.second; ++it) {
      const Chunk* c = it->second;
      if (!done.insert(c).second) continue;
      for (auto& r : c->refs) visit(r);
      out += c->text + "\n";
    }
  };
  for (auto& id : identifiers(code)) visit(id);
  return out;
}

}  // namespace tessera::sl
