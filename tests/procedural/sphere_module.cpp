// A DynamicLoad procedural for the tests (PRMan's entry points). Arguments: "radius x y
// [archive]". Subdivide makes, through the RI C API, a sphere of that radius at (x, y, 0)
// carrying the detail it was given (Attribute "user" "float detail"); with an archive name it
// also emits a nested RiProcedural(DelayedReadArchive) of it, at the same place ("bad-token":
// an RiAttribute with an undeclared token instead).
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "ri.h"

namespace {
struct Args {
  float radius = 1, x = 0, y = 0;
  std::string archive;
};
}  // namespace

extern "C" {

__attribute__((visibility("default"))) RtPointer ConvertParameters(RtString params) {
  auto* a = new Args;
  char archive[1024] = "";
  int n = std::sscanf(params, "%f %f %f %1023s", &a->radius, &a->x, &a->y, archive);
  if (n == 4) a->archive = archive;
  return a;
}

__attribute__((visibility("default"))) RtVoid Subdivide(RtPointer data, RtFloat detail) {
  const Args* a = static_cast<const Args*>(data);
  RiAttributeBegin();
  RtFloat d = detail;
  RiAttribute(const_cast<char*>("user"), const_cast<char*>("uniform float detail"), &d, RI_NULL);
  if (a->archive == "bad-token")  // an RI error inside Subdivide
    RiAttribute(const_cast<char*>("user"), const_cast<char*>("undeclared_token"), &d, RI_NULL);
  RiTranslate(a->x, a->y, 0);
  RiSphere(a->radius, -a->radius, a->radius, 360, RI_NULL);
  if (!a->archive.empty() && a->archive != "bad-token") {
    // PRMan's convention: a malloc'ed array of string pointers, freed by RiProcFree.
    char** s = static_cast<char**>(std::malloc(sizeof(char*)));
    s[0] = const_cast<char*>(a->archive.c_str());
    RtBound b = {-1, 1, -1, 1, -1, 1};
    RiProcedural(s, b, RiProcDelayedReadArchive, RiProcFree);
  }
  RiAttributeEnd();
}

__attribute__((visibility("default"))) RtVoid Free(RtPointer data) {
  delete static_cast<Args*>(data);
}
}
