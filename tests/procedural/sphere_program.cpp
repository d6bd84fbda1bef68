// A RunProgram procedural for the tests: for each request line "detail radius x y" on stdin it
// writes, on stdout, a sphere of that radius at (x, y, 0) with the detail it was given and the
// number of requests this process has answered (so a test can tell that the program was kept
// running), then the \377 that ends an answer. "fail" as data makes it exit with status 3
// without answering; "junk" makes it answer with a malformed request; "hang" makes it never
// answer.
#include <unistd.h>

#include <cstdio>
#include <cstring>

int main() {
  char line[4096];
  int calls = 0;
  while (std::fgets(line, sizeof line, stdin)) {
    ++calls;
    double detail = 0, r = 0, x = 0, y = 0;
    if (std::strstr(line, "fail")) return 3;
    if (std::strstr(line, "hang"))
      for (;;) ::pause();
    if (std::strstr(line, "junk")) {
      std::printf("Sphere \"not a number\" 1 2 3\n%c", 0377);
      std::fflush(stdout);
      continue;
    }
    if (std::sscanf(line, "%lf %lf %lf %lf", &detail, &r, &x, &y) != 4) return 2;
    std::printf(
        "AttributeBegin\n"
        "Attribute \"user\" \"float detail\" [%.9g] \"integer calls\" [%d]\n"
        "Translate %g %g 0\n"
        "Sphere %g %g %g 360\n"
        "AttributeEnd\n%c",
        detail, calls, x, y, r, -r, r, 0377);
    std::fflush(stdout);
  }
  return 0;
}
