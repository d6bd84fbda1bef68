// Option "searchpath" "display": a display module found on the search path writes the image
// (its own type, or in place of a built-in one); a module that cannot be loaded falls back to
// the built-in writer with a warning; a type nobody knows is an error.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "runtime/output/Display.h"

namespace tessera::output {
namespace {

namespace fs = std::filesystem;

class DisplaySearchPath : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("tessera-displaypath-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override {
    setDisplaySearchPath({});
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  // 2x1 pixels: (1, 0.5, 0, 1) and transparent black.
  static hider::Image image() {
    hider::Image im;
    im.width = 2;
    im.height = 1;
    im.rgba = {1, 0.5f, 0, 1, 0, 0, 0, 0};
    im.z = {1, 2};
    return im;
  }
  fs::path dir_;
};

TEST_F(DisplaySearchPath, ModuleOnTheSearchPathWritesItsOwnType) {
  setDisplaySearchPath({(dir_ / "nothing-here").string(), TESSERA_TEST_DISPLAY_DIR});
  EXPECT_EQ(findDisplayModule("testtext"),
            std::string(TESSERA_TEST_DISPLAY_DIR) + "/tessera_display_testtext.so");
  DisplaySpec spec;
  spec.name = (dir_ / "out.txt").string();
  spec.type = "testtext";
  spec.mode = "rgba";
  DisplayResult r = writeDisplay(image(), spec);
  EXPECT_TRUE(r.warnings.empty());
  EXPECT_EQ(r.path, spec.name);  // no extension added for a module's own type
  std::ifstream in(spec.name);
  std::string header, p0, p1;
  std::getline(in, header);
  std::getline(in, p0);
  std::getline(in, p1);
  EXPECT_EQ(header, "tessera-test-display testtext 2 1 8 R G B A");
  // 8-bit quantization with dither amplitude 0.5: 255 * 0.5 = 127.5 rounds to 127 or 128.
  std::istringstream s0(p0);
  int r0, g0, b0, a0;
  s0 >> r0 >> g0 >> b0 >> a0;
  EXPECT_EQ(r0, 255);
  EXPECT_TRUE(g0 == 127 || g0 == 128) << g0;
  EXPECT_EQ(b0, 0);
  EXPECT_EQ(a0, 255);
  EXPECT_EQ(p1, "0 0 0 0");
}

TEST_F(DisplaySearchPath, ModuleThatCannotLoadFallsBackToTheBuiltInWriter) {
  fs::create_directories(dir_ / "bogus");
  std::ofstream(dir_ / "bogus" / "tessera_display_tiff.so") << "not a shared library";
  setDisplaySearchPath({(dir_ / "bogus").string()});
  DisplaySpec spec;
  spec.name = (dir_ / "out.tif").string();
  spec.type = "tiff";
  DisplayResult r = writeDisplay(image(), spec);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("cannot load display module " + (dir_ / "bogus").string() +
                               "/tessera_display_tiff.so"),
            std::string::npos)
      << r.warnings[0];
  EXPECT_NE(r.warnings[0].find("using the built-in tiff writer"), std::string::npos);
  std::ifstream in(spec.name, std::ios::binary);
  char magic[4] = {};
  in.read(magic, 4);
  EXPECT_TRUE((magic[0] == 'I' && magic[1] == 'I' && magic[2] == 42) ||
              (magic[0] == 'M' && magic[1] == 'M' && magic[3] == 42));
}

TEST_F(DisplaySearchPath, UnknownTypeWithoutAModuleIsAnError) {
  setDisplaySearchPath({TESSERA_TEST_DISPLAY_DIR});
  DisplaySpec spec;
  spec.name = (dir_ / "out.x").string();
  spec.type = "nosuchtype";
  try {
    writeDisplay(image(), spec);
    FAIL() << "no error";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown display type \"nosuchtype\""), std::string::npos);
  }
  EXPECT_FALSE(fs::exists(spec.name));
}

}  // namespace
}  // namespace tessera::output
