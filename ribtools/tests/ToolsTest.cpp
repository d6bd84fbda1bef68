// ribtool verbs in-process: info, check, edit (EditFilter) and cat, on tests/data/scene.rib.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "RibTestUtil.h"
#include "tessera/rib/Tools.h"

using namespace tessera::rib;
using namespace tessera::rib::test;

namespace {
// The scene refers to shaders/, textures/ and archives/ relative to the current directory.
struct InDataDir {
  char old[4096];
  InDataDir() {
    EXPECT_NE(getcwd(old, sizeof old), nullptr);
    EXPECT_EQ(chdir(RIB_TEST_DATA), 0);
  }
  ~InDataDir() { EXPECT_EQ(chdir(old), 0); }
};

std::vector<Request> editScene(const EditOptions& o, std::vector<std::string>* problems = nullptr,
                               const std::string& file = "scene.rib") {
  InDataDir in;
  Collector c;
  EditFilter f(c, o);
  Reader r(f);
  r.setExpandArchives(false);
  EXPECT_TRUE(r.readFile(file));
  f.finish();
  if (problems) *problems = f.problems();
  return c.requests;
}

size_t count(const std::vector<Request>& rs, const std::string& name) {
  size_t n = 0;
  for (auto& r : rs) n += r.name == name;
  return n;
}

const Request* first(const std::vector<Request>& rs, const std::string& name) {
  for (auto& r : rs)
    if (r.name == name) return &r;
  return nullptr;
}

bool balanced(const std::vector<Request>& rs) {
  int d = 0;
  for (auto& r : rs) {
    if (r.name == "AttributeBegin") ++d;
    if (r.name == "AttributeEnd" && --d < 0) return false;
  }
  return d == 0;
}
}  // namespace

TEST(Tools, InfoListsLightsObjectsShadersTextures) {
  InDataDir in;
  std::ostringstream out, err;
  ribInfo({"scene.rib"}, out, err);
  const std::string s = out.str();
  EXPECT_NE(s.find("Displays (2)"), std::string::npos) << s;
  EXPECT_NE(s.find("Display \"scene.tif\" \"tiff\" \"rgba\"  (scene.rib:8)"), std::string::npos);
  EXPECT_NE(s.find("light \"key\": \"spotlight\" \"from\" [0 5 -5] \"to\" [0 0 0] \"coneangle\" "
                   "[0.5]  (scene.rib:23)"),
            std::string::npos)
      << s;
  EXPECT_NE(s.find("light 1: \"ambientlight\" \"intensity\" [0.2]"), std::string::npos);
  // Hierarchy: vase is inside table, so it is indented one level.
  EXPECT_NE(s.find("  table  (scene.rib:26)\n    vase  (scene.rib:30)\n  ball"), std::string::npos)
      << s;
  EXPECT_NE(s.find("prop  (archives/props.rib:2)"), std::string::npos);
  EXPECT_NE(s.find("named camera \"side\""), std::string::npos);
  EXPECT_NE(s.find("object 1 defined at scene.rib:44, instanced 2 times"), std::string::npos);
  EXPECT_NE(s.find("Surface \"paintedplastic\" x1"), std::string::npos);
  EXPECT_NE(s.find("\"vase.tx\" x1"), std::string::npos);
  EXPECT_NE(s.find("Sphere x2"), std::string::npos);
  EXPECT_NE(s.find("ReadArchive \"props.rib\" -> archives/props.rib  (scene.rib:41)"),
            std::string::npos)
      << s;
  EXPECT_NE(s.find("ReadArchive \"nothere.rib\" (not found)  (scene.rib:42)"), std::string::npos);
  EXPECT_NE(err.str().find("scene.rib:42: error: ReadArchive: cannot find archive \"nothere.rib\""),
            std::string::npos);
}

TEST(Tools, CheckReportsEachMissingFileWithItsLine) {
  InDataDir in;
  CheckOptions o;  // no default shader library: only the file's own search path counts
  std::ostringstream out;
  EXPECT_EQ(ribCheck({"scene.rib"}, o, out), 1);
  const std::string s = out.str();
  EXPECT_NE(s.find("scene.rib:38: error: texture \"missing_env.tx\" not found (searched "
                   "textures)"),
            std::string::npos)
      << s;
  EXPECT_NE(s.find("scene.rib:42: error: ReadArchive: cannot find archive \"nothere.rib\""),
            std::string::npos);
  EXPECT_NE(s.find("scene.rib:43: error: shader \"nosuchshader\" not found"), std::string::npos);
  EXPECT_NE(s.find("archives/props.rib:3: error: shader \"matte\" not found"), std::string::npos);
  EXPECT_NE(s.find("archives/props.rib:4: error: Disk: parameter \"Cs\""), std::string::npos);
  EXPECT_EQ(s.find("\"plastic\" not found"), std::string::npos);         // in shaders/
  EXPECT_EQ(s.find("\"paintedplastic\" not found"), std::string::npos);  // .sl form
  EXPECT_EQ(s.find("\"vase.tx\" not found"), std::string::npos);
  EXPECT_NE(s.find("4 missing, 1 error(s)"), std::string::npos) << s;
  // A clean file passes.
  const std::string clean = testing::TempDir() + "/clean.rib";
  std::ofstream(clean) << "WorldBegin\nSurface \"plastic\"\nSphere 1 -1 1 360\nWorldEnd\n";
  CheckOptions o2;
  o2.shaderPath = {RIB_TEST_DATA "/shaders"};
  std::ostringstream out2;
  EXPECT_EQ(ribCheck({clean}, o2, out2), 0) << out2.str();
}

TEST(Tools, EditGlobalSettings) {
  EditOptions o;
  o.xres = 320;
  o.yres = 240;
  o.displayName = "out.exr";
  o.displayType = "openexr";
  o.pixelSamplesX = o.pixelSamplesY = 5;
  o.shadingRate = 0.25f;
  std::string err;
  ASSERT_TRUE(parseRibText("Option \"limits\" \"bucketsize\" [32 32]", &o.insertBeforeWorld, &err));
  auto rs = editScene(o);
  const Request* f = first(rs, "Format");
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->i(0), 320);
  EXPECT_EQ(f->i(1), 240);
  EXPECT_EQ(f->f(2), 1.0f);
  const Request* d = first(rs, "Display");
  EXPECT_EQ(d->s(0), "out.exr");
  EXPECT_EQ(d->s(1), "openexr");
  EXPECT_EQ(d->s(2), "rgba");
  EXPECT_EQ(rs[6].s(0), "+scene_z.tif");  // secondary displays untouched
  EXPECT_EQ(first(rs, "PixelSamples")->f(0), 5.0f);
  for (auto& r : rs)
    if (r.name == "ShadingRate") {
      EXPECT_EQ(r.f(0), 0.25f);
    }
  EXPECT_EQ(count(rs, "ShadingRate"), 2u);
  // The option lands before WorldBegin.
  size_t opt = 0, world = 0;
  for (size_t k = 0; k < rs.size(); ++k) {
    if (rs[k].name == "Option" && rs[k].s(0) == "limits") opt = k;
    if (rs[k].name == "WorldBegin") world = k;
  }
  EXPECT_GT(opt, 0u);
  EXPECT_LT(opt, world);
}

TEST(Tools, EditNamedObjects) {
  EditOptions o;
  o.remove = {"vase"};
  o.matte = {"ball"};
  o.shaderSwap = {{"plastic", "matte"}};
  std::vector<Request> p;
  std::string err;
  ASSERT_TRUE(parseRibText("Surface \"x\" \"Kr\" 0.25 \"uniform float Kq\" [2]", &p, &err));
  o.shaderParams["shinymetal"] = p[0].params;
  auto rs = editScene(o);
  EXPECT_TRUE(balanced(rs));
  EXPECT_EQ(count(rs, "Cylinder"), 0u);  // the vase's geometry is gone
  EXPECT_EQ(count(rs, "Patch"), 1u);     // its parent table stays
  for (auto& r : rs)
    if (r.name == "Surface") {
      EXPECT_NE(r.s(0), "paintedplastic");
    }
  const Request* m = first(rs, "Matte");
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->i(0), 1);
  for (size_t k = 0; k < rs.size(); ++k)
    if (rs[k].name == "Matte") {
      EXPECT_EQ(rs[k - 1].param("name")->strings[0], "ball");
    }
  EXPECT_EQ(count(rs, "Surface"), 3u);  // table (swapped), ball, nosuchshader
  for (auto& r : rs) {
    if (r.name != "Surface") continue;
    EXPECT_NE(r.s(0), "plastic");
    if (r.s(0) == "shinymetal") {
      ASSERT_EQ(r.params.size(), 3u);
      EXPECT_EQ(r.param("Kr")->floats[0], 0.25f);
      EXPECT_TRUE(r.param("Kq")->decl.inlineDeclared);
    }
  }
  // Removing the outer block removes the nested one too.
  EditOptions o2;
  o2.remove = {"table"};
  auto rs2 = editScene(o2);
  EXPECT_TRUE(balanced(rs2));
  EXPECT_EQ(count(rs2, "Patch"), 0u);
  EXPECT_EQ(count(rs2, "Cylinder"), 0u);
  EXPECT_EQ(count(rs2, "Sphere"), 2u);
  // Replace turns the block into a ReadArchive.
  EditOptions o3;
  o3.replace = {{"ball", "ball_v2.rib"}};
  auto rs3 = editScene(o3);
  EXPECT_TRUE(balanced(rs3));
  EXPECT_EQ(count(rs3, "Sphere"), 1u);  // only the instanced object's sphere
  bool found = false;
  for (auto& r : rs3) found |= r.name == "ReadArchive" && r.s(0) == "ball_v2.rib";
  EXPECT_TRUE(found);
}

TEST(Tools, EditIdentifierAfterManyAttributesStaysBalanced) {
  // More requests before the identifier than the filter holds: the block's start has been
  // written already, so removal drops the rest and writes the AttributeEnd.
  std::string text = "WorldBegin\nAttributeBegin\n";
  for (int k = 0; k < 1000; ++k) text += "Color 1 0 0\n";
  text +=
      "Attribute \"identifier\" \"name\" [\"x\"]\nSphere 1 -1 1 360\nAttributeEnd\n"
      "Disk 0 1 360\nWorldEnd\n";
  EditOptions o;
  o.remove = {"x"};
  Collector c;
  EditFilter f(c, o);
  Reader r(f);
  ASSERT_TRUE(r.readString(text));
  f.finish();
  EXPECT_TRUE(balanced(c.requests));
  EXPECT_EQ(count(c.requests, "Sphere"), 0u);
  EXPECT_EQ(count(c.requests, "Disk"), 1u);
  EXPECT_LE(count(c.requests, "Color"), 1000u);
}

TEST(Tools, EditSelectsCamera) {
  EditOptions o;
  o.camera = "side";
  auto rs = editScene(o);
  // The selected camera's projection and transform are set right before WorldBegin.
  size_t world = 0;
  for (size_t k = 0; k < rs.size(); ++k)
    if (rs[k].name == "WorldBegin") world = k;
  ASSERT_GE(world, 2u);
  ASSERT_EQ(rs[world - 1].name, "Transform");
  ASSERT_EQ(rs[world - 2].name, "Projection");
  EXPECT_EQ(rs[world - 2].param("fov")->floats[0], 20.0f);
  // "Rotate 90 0 1 0; Translate 0 -5 0": a point is translated first, then rotated about y
  // by +90 degrees: (1,0,0) -> (1,-5,0) -> (0,-5,-1).
  const auto& m = rs[world - 1].fa(0);
  float p[4] = {1, 0, 0, 1}, q[4] = {0, 0, 0, 0};
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) q[j] += p[i] * m[size_t(i * 4 + j)];
  EXPECT_NEAR(q[0], 0, 1e-6);
  EXPECT_NEAR(q[1], -5, 1e-6);
  EXPECT_NEAR(q[2], -1, 1e-6);
  EXPECT_NEAR(q[3], 1, 1e-6);
  std::vector<std::string> problems;
  EditOptions bad;
  bad.camera = "nope";
  editScene(bad, &problems);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("camera \"nope\" is not defined"), std::string::npos);
}

// Cameras by index, with the ScreenWindow and Clipping saved by Camera; a frame's cameras end
// with it while those defined before any frame persist.
TEST(Tools, EditSelectsCameraByIndexWithItsScreenWindowAndClipping) {
  const std::string rib =
      "Projection \"perspective\" \"fov\" [30] ScreenWindow -2 2 -1 1 Clipping 0.5 50 "
      "Translate 0 0 7 Camera \"a\"\n"
      "FrameBegin 1\n"
      "Identity Projection \"orthographic\" ScreenWindow -4 4 -3 3 Clipping 1 10 Translate 1 2 3 "
      "Camera \"b\"\n"
      "Identity Projection \"perspective\" \"fov\" [60] Translate 0 0 1\n"
      "WorldBegin WorldEnd FrameEnd\n"
      "FrameBegin 2 WorldBegin WorldEnd FrameEnd\n";
  auto run = [&](EditOptions o, std::vector<std::string>* problems) {
    Collector c;
    EditFilter f(c, o);
    Reader r(f);
    r.setExpandArchives(false);
    EXPECT_TRUE(r.readString(rib, "cams.rib"));
    f.finish();
    *problems = f.problems();
    return c.requests;
  };
  auto beforeWorld = [](const std::vector<Request>& rs, int which, const std::string& name) {
    // The last `name` request before the which-th WorldBegin.
    const Request* found = nullptr;
    int worlds = 0;
    for (const Request& r : rs) {
      if (r.name == "WorldBegin" && worlds++ == which) break;
      if (r.name == name) found = &r;
    }
    return found;
  };
  std::vector<std::string> problems;
  EditOptions byIndex;
  byIndex.cameraIndex = 1;  // "b", defined in frame 1
  auto rs = run(byIndex, &problems);
  ASSERT_EQ(problems.size(), 1u);  // frame 2 has only "a"
  EXPECT_NE(problems[0].find("camera index 1 is not defined before WorldBegin (1 Camera"),
            std::string::npos)
      << problems[0];
  const Request* proj = beforeWorld(rs, 0, "Projection");
  ASSERT_TRUE(proj);
  EXPECT_EQ(proj->s(0), "orthographic");
  const Request* sw = beforeWorld(rs, 0, "ScreenWindow");
  ASSERT_TRUE(sw);
  EXPECT_EQ(sw->f(0), -4.0f);
  EXPECT_EQ(sw->f(3), 3.0f);
  EXPECT_EQ(beforeWorld(rs, 0, "Clipping")->f(1), 10.0f);
  const Request* t = beforeWorld(rs, 0, "Transform");
  ASSERT_TRUE(t);
  EXPECT_EQ(t->fa(0)[12], 1.0f);  // Translate 1 2 3 (row-vector translation row)
  EXPECT_EQ(t->fa(0)[13], 2.0f);
  EXPECT_EQ(t->fa(0)[14], 3.0f);

  EditOptions first;
  first.cameraIndex = 0;  // "a": defined before the frames, so in force in both
  rs = run(first, &problems);
  EXPECT_TRUE(problems.empty());
  for (int w = 0; w < 2; ++w) {
    ASSERT_TRUE(beforeWorld(rs, w, "Transform")) << w;
    EXPECT_EQ(beforeWorld(rs, w, "Transform")->fa(0)[14], 7.0f);
    EXPECT_EQ(beforeWorld(rs, w, "Projection")->param("fov")->floats[0], 30.0f);
    EXPECT_EQ(beforeWorld(rs, w, "ScreenWindow")->f(0), -2.0f);
    EXPECT_EQ(beforeWorld(rs, w, "Clipping")->f(0), 0.5f);
  }
}

TEST(Tools, CatRoundTripsThroughFiles) {
  InDataDir in;
  Collector orig;
  {
    Reader r(orig);
    r.setExpandArchives(false);
    ASSERT_TRUE(r.readFile("scene.rib"));
  }
  const std::string dir = testing::TempDir();
  for (auto [enc, gz, name] :
       {std::tuple{Encoding::Ascii, false, "a.rib"}, std::tuple{Encoding::Binary, false, "b.rib"},
        std::tuple{Encoding::Binary, true, "b.rib.gz"},
        std::tuple{Encoding::Ascii, true, "a.rib.gz"}}) {
    CatOptions o;
    o.writer.encoding = enc;
    o.writer.gzip = gz;
    std::ostringstream err;
    const std::string path = dir + "/" + name;
    ASSERT_EQ(ribCat({"scene.rib"}, path, o, err), 0) << err.str();
    Collector c;
    Reader r(c);
    r.setExpandArchives(false);
    ASSERT_TRUE(r.readFile(path));
    std::string why;
    EXPECT_TRUE(sameStream(orig.requests, c.requests, &why)) << name << ": " << why;
    EXPECT_EQ(c.records.size(), 2u);
  }
}
