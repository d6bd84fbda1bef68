// findOnSearchPath: the lookup order of SearchPath.h over a scratch directory tree.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "runtime/state/SearchPath.h"

namespace tessera::state {
namespace {

namespace fs = std::filesystem;

struct Tree {
  fs::path root;
  Tree() {
    root = fs::temp_directory_path() / ("tessera_searchpath_" + std::to_string(::getpid()));
    fs::remove_all(root);
    for (const char* d : {"a", "b", "std", "rib/rel", "rib/sub.tex"})
      fs::create_directories(root / d);
    for (const char* f :
         {"a/one.tx", "b/one.tx", "b/two.tx", "std/three.tx", "rib/four.tx", "rib/rel/five.tx"})
      std::ofstream(root / f) << "x";
  }
  ~Tree() { fs::remove_all(root); }
  std::string p(const char* rel) const { return (root / rel).string(); }
};

TEST(SearchPath, FindOnSearchPathOrder) {
  Tree t;
  const std::string path = t.p("a") + ":@:" + t.p("b");
  const std::vector<std::string> defaults = {t.p("std")};
  // First directory wins; later ones and the defaults at '@' are reached in order.
  EXPECT_EQ(findOnSearchPath("one.tx", path, defaults, ""), t.p("a") + "/one.tx");
  EXPECT_EQ(findOnSearchPath("two.tx", path, defaults, ""), t.p("b") + "/two.tx");
  EXPECT_EQ(findOnSearchPath("three.tx", path, defaults, ""), t.p("std") + "/three.tx");
  // Without '@' the defaults are not searched.
  EXPECT_EQ(findOnSearchPath("three.tx", t.p("a"), defaults, ""), "");
  // Then the RIB file's directory; a relative search directory is also tried under it.
  EXPECT_EQ(findOnSearchPath("four.tx", path, defaults, t.p("rib")), t.p("rib") + "/four.tx");
  EXPECT_EQ(findOnSearchPath("five.tx", "rel", {}, t.p("rib")), t.p("rib") + "/rel/five.tx");
  EXPECT_EQ(findOnSearchPath("five.tx", "rel", {}, ""), "");
  // Absolute names are used as given, or not at all.
  EXPECT_EQ(findOnSearchPath(t.p("b/two.tx"), t.p("a"), {}, ""), t.p("b/two.tx"));
  EXPECT_EQ(findOnSearchPath(t.p("a/two.tx"), t.p("b"), {}, ""), "");
  // Missing, empty, and directories are not found.
  EXPECT_EQ(findOnSearchPath("missing.tx", path, defaults, t.p("rib")), "");
  EXPECT_EQ(findOnSearchPath("", path, defaults, t.p("rib")), "");
  EXPECT_EQ(findOnSearchPath("sub.tex", "@", {}, t.p("rib")), "");
}

}  // namespace
}  // namespace tessera::state
