// Host queries: the values attribute(), option(), rendererinfo() and textureinfo() see, from
// RIB text through the graphics state, and the query block layout the kernel reads
// (shading_abi.h). Expected values are the numbers written in each test's RIB or file.
#include "runtime/render/HostQueries.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <unistd.h>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "runtime/state/GraphicsState.h"
#include "tessera/rib/Reader.h"
#include "tessera/shading_abi.h"

namespace tessera::render {
namespace {

using sl::BaseType;

struct Capture : state::WorldRenderer {
  std::vector<state::World> worlds;
  void renderWorld(const state::World& w) override { worlds.push_back(w); }
};

struct Parsed {
  Capture cap;
  std::vector<rib::Diagnostic> diags;
  state::GraphicsState gs{&cap, [this](const rib::Diagnostic& d) { diags.push_back(d); }};
  explicit Parsed(const std::string& text) {
    rib::Reader reader(gs);
    reader.setDiagnosticHandler([this](const rib::Diagnostic& d) { diags.push_back(d); });
    reader.readString(text, "test.rib");
  }
  const state::Attributes& attributes(size_t i) const {
    return *cap.worlds.at(0).geometry.at(i).attributes;
  }
};

float fromBits(uint32_t u) {
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}

TEST(HostQueries, UserAttributesByCategoryAndName) {
  Parsed r(R"(WorldBegin
Attribute "user" "float foo" 3 "color tint" [1 0.5 0.25] "string label" "hello"
Attribute "user" "float[2] pair" [4 5] "integer count" 7
Attribute "identifier" "name" "ball"
Sides 1 ShadingRate 4 Matte 1
GeometricApproximation "motionfactor" 2
Sphere 1 -1 1 360
WorldEnd)");
  ASSERT_TRUE(r.diags.empty()) << r.diags[0].message;
  QueryValues v = attributeValues(r.attributes(0));
  ASSERT_TRUE(v.count("user:foo"));
  EXPECT_EQ(v["user:foo"].type, BaseType::Float);
  EXPECT_EQ(v["user:foo"].arraySize, 0);
  EXPECT_EQ(v["user:foo"].floats, std::vector<float>{3});
  EXPECT_EQ(v["user:tint"].type, BaseType::Color);
  EXPECT_EQ(v["user:tint"].floats, (std::vector<float>{1, 0.5f, 0.25f}));
  EXPECT_EQ(v["user:label"].strings, std::vector<std::string>{"hello"});
  EXPECT_EQ(v["user:pair"].arraySize, 2);
  EXPECT_EQ(v["user:pair"].floats, (std::vector<float>{4, 5}));
  EXPECT_EQ(v["user:count"].type, BaseType::Float);
  EXPECT_EQ(v["user:count"].floats, std::vector<float>{7});
  EXPECT_EQ(v["identifier:name"].strings, std::vector<std::string>{"ball"});
  EXPECT_EQ(v["Sides"].floats, std::vector<float>{1});
  EXPECT_EQ(v["ShadingRate"].floats, std::vector<float>{4});
  EXPECT_EQ(v["Matte"].floats, std::vector<float>{1});
  EXPECT_EQ(v["GeometricApproximation:motionfactor"].floats, std::vector<float>{2});
  EXPECT_EQ(v["displacementbound:sphere"].floats, std::vector<float>{0});
  EXPECT_EQ(v["displacementbound:coordinatesystem"].strings, std::vector<std::string>{"object"});
}

TEST(HostQueries, AttributesAreScopedPerPrimitive) {
  Parsed r(R"(WorldBegin
AttributeBegin Attribute "identifier" "name" "left" Sphere 1 -1 1 360 AttributeEnd
AttributeBegin Attribute "identifier" "name" "right" Sphere 1 -1 1 360 AttributeEnd
Sphere 1 -1 1 360
WorldEnd)");
  EXPECT_EQ(attributeValues(r.attributes(0))["identifier:name"].strings[0], "left");
  EXPECT_EQ(attributeValues(r.attributes(1))["identifier:name"].strings[0], "right");
  EXPECT_EQ(attributeValues(r.attributes(2)).count("identifier:name"), 0u);
  EXPECT_EQ(attributeValues(r.attributes(2))["Sides"].floats, std::vector<float>{2});
}

TEST(HostQueries, StandardAndUserOptions) {
  Parsed r(R"(Format 320 240 1.5
CropWindow 0.25 0.75 0 0.5
Clipping 0.5 200
Shutter 0.25 0.75
DepthOfField 2.8 50 10
Option "user" "float quality" 2 "string pass" "beauty"
WorldBegin Sphere 1 -1 1 360 WorldEnd)");
  QueryValues v = optionValues(r.cap.worlds.at(0).options);
  EXPECT_EQ(v["Format"].floats, (std::vector<float>{320, 240, 1.5f}));
  EXPECT_EQ(v["Format"].arraySize, 3);
  EXPECT_FLOAT_EQ(v["FrameAspectRatio"].floats[0], 320 * 1.5f / 240);
  EXPECT_EQ(v["CropWindow"].floats, (std::vector<float>{0.25f, 0.75f, 0, 0.5f}));
  EXPECT_EQ(v["Clipping"].floats, (std::vector<float>{0.5f, 200}));
  EXPECT_EQ(v["Shutter"].floats, (std::vector<float>{0.25f, 0.75f}));
  EXPECT_EQ(v["DepthOfField"].floats, (std::vector<float>{2.8f, 50, 10}));
  EXPECT_EQ(v["user:quality"].floats, std::vector<float>{2});
  EXPECT_EQ(v["user:pass"].strings, std::vector<std::string>{"beauty"});
}

TEST(HostQueries, RendererInfo) {
  const QueryValues& v = rendererInfoValues();
  EXPECT_EQ(v.at("renderer").strings[0], "Tessera");
  EXPECT_EQ(v.at("version").arraySize, 4);
  // versionstring "A.B.C" and version {A, B, C, 0} say the same.
  const auto& f = v.at("version").floats;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%d.%d.%d", int(f[0]), int(f[1]), int(f[2]));
  EXPECT_EQ(v.at("versionstring").strings[0], buf);
  EXPECT_EQ(f[3], 0);
}

// A block by hand: slots laid out as the compiler does (flag, then the value).
sl::HostQuery query(sl::QueryFunction f, const std::string& name, BaseType t, int n,
                    uint32_t* next) {
  sl::HostQuery q;
  q.function = f;
  q.name = name;
  q.type = t;
  q.arraySize = n;
  q.words = (t == BaseType::Matrix                             ? 16
             : (t == BaseType::Float || t == BaseType::String) ? 1
                                                               : 3) *
            uint32_t(n > 0 ? n : 1);
  q.offset = *next;
  *next += 1 + q.words;
  return q;
}

TEST(HostQueries, BlockHoldsFoundFlagsAndValues) {
  uint32_t next = 0;
  sl::GroupQueries g;
  using F = sl::QueryFunction;
  g.queries = {query(F::Attribute, "user:foo", BaseType::Float, 0, &next),      // 0: 3
               query(F::Attribute, "user:tint", BaseType::Color, 0, &next),     // 2: rgb
               query(F::Attribute, "user:label", BaseType::String, 0, &next),   // 6: id
               query(F::Attribute, "user:missing", BaseType::Float, 0, &next),  // 8: none
               query(F::Attribute, "user:tint", BaseType::Float, 0, &next),     // 10: mismatch
               query(F::Attribute, "user:pair", BaseType::Float, 3, &next),     // 12: wrong n
               query(F::Option, "Format", BaseType::Float, 3, &next),           // 16
               query(F::RendererInfo, "renderer", BaseType::String, 0, &next),  // 20
               query(F::Attribute, "user:tint", BaseType::Point, 0, &next)};    // 22: triple
  g.blockWords = next;
  QueryValues attrs, opts;
  attrs["user:foo"] = {BaseType::Float, 0, {3}, {}};
  attrs["user:tint"] = {BaseType::Color, 0, {1, 0.5f, 0.25f}, {}};
  attrs["user:label"] = {BaseType::String, 0, {}, {"hello"}};
  attrs["user:pair"] = {BaseType::Float, 2, {4, 5}, {}};
  opts["Format"] = {BaseType::Float, 3, {640, 480, 1}, {}};
  std::vector<std::string> interned;
  QueryContext c;
  c.attributes = &attrs;
  c.options = &opts;
  c.intern = [&](const std::string& s) {
    interned.push_back(s);
    return uint32_t(100 + interned.size() - 1);
  };
  std::vector<uint32_t> b = queryBlock(g, c);
  ASSERT_EQ(b.size(), next);
  EXPECT_EQ(b[0], 1u);
  EXPECT_EQ(fromBits(b[1]), 3.0f);
  EXPECT_EQ(b[2], 1u);
  EXPECT_EQ(fromBits(b[3]), 1.0f);
  EXPECT_EQ(fromBits(b[4]), 0.5f);
  EXPECT_EQ(fromBits(b[5]), 0.25f);
  EXPECT_EQ(b[6], 1u);
  ASSERT_GE(interned.size(), 1u);
  EXPECT_EQ(interned[b[7] - 100], "hello");
  EXPECT_EQ(b[8], 0u);
  EXPECT_EQ(b[10], 0u);
  EXPECT_EQ(b[12], 0u);
  EXPECT_EQ(b[16], 1u);
  EXPECT_EQ(fromBits(b[17]), 640.0f);
  EXPECT_EQ(fromBits(b[18]), 480.0f);
  EXPECT_EQ(fromBits(b[19]), 1.0f);
  EXPECT_EQ(b[20], 1u);
  EXPECT_EQ(interned[b[21] - 100], "Tessera");
  EXPECT_EQ(b[22], 1u);
  EXPECT_EQ(fromBits(b[25]), 0.25f);
}

TEST(HostQueries, NameFromAStringParameter) {
  uint32_t next = 0;
  sl::GroupQueries g;
  sl::HostQuery q = query(sl::QueryFunction::Attribute, "", BaseType::Float, 0, &next);
  q.nameShader = sl::ShaderKind::Surface;
  q.nameParam = 2;
  g.queries = {q};
  g.blockWords = next;
  QueryValues attrs;
  attrs["user:a"] = {BaseType::Float, 0, {1}, {}};
  attrs["user:b"] = {BaseType::Float, 0, {2}, {}};
  QueryContext c;
  c.attributes = &attrs;
  std::string which = "user:b";
  c.stringParam = [&](sl::ShaderKind k, int p) -> std::optional<std::string> {
    if (k != sl::ShaderKind::Surface || p != 2) return std::nullopt;
    return which;
  };
  EXPECT_EQ(fromBits(queryBlock(g, c)[1]), 2.0f);
  which = "user:a";
  EXPECT_EQ(fromBits(queryBlock(g, c)[1]), 1.0f);
  c.stringParam = nullptr;  // unknown value: not found
  EXPECT_EQ(queryBlock(g, c)[0], 0u);
}

std::string tempDir() {
  char tmpl[] = "/tmp/tessera_hostqueries_XXXXXX";
  const char* d = mkdtemp(tmpl);
  return d ? d : "/tmp";
}

bool writeTexture(const std::string& path, int w, int h, int channels, const char* textureFormat,
                  const float* worldToCamera) {
  auto out = OIIO::ImageOutput::create(path);
  if (!out) return false;
  OIIO::ImageSpec spec(w, h, channels, OIIO::TypeDesc::FLOAT);
  if (textureFormat) spec.attribute("textureformat", textureFormat);
  if (worldToCamera) {
    spec.attribute("worldtocamera", OIIO::TypeMatrix, worldToCamera);
    spec.attribute("worldtoscreen", OIIO::TypeMatrix, worldToCamera);
  }
  std::vector<float> pixels(size_t(w) * h * channels, 0.5f);
  return out->open(path, spec) && out->write_image(OIIO::TypeDesc::FLOAT, pixels.data()) &&
         out->close();
}

TEST(HostQueries, TextureInfoReadsTheFileHeader) {
  std::string dir = tempDir();
  ASSERT_TRUE(writeTexture(dir + "/grid.tif", 48, 20, 3, nullptr, nullptr));
  // A shadow map's camera: world -> camera translates by (0, 0, 5) (row-vector form).
  const float w2c[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 5, 1};
  ASSERT_TRUE(writeTexture(dir + "/shad.tif", 16, 8, 1, "Shadow", w2c));
  // current -> world translates by (1, 2, 3): current -> shadow camera by (1, 2, 8).
  std::vector<float> c2w = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 1, 2, 3, 1};
  TextureInfoCache cache(
      [&](const std::string& n) {
        std::string p = dir + "/" + n;
        return std::filesystem::exists(p) ? p : std::string();
      },
      c2w);
  const QueryValues* t = cache.find("grid.tif");
  ASSERT_TRUE(t);
  EXPECT_EQ(t->at("resolution").floats, (std::vector<float>{48, 20}));
  EXPECT_EQ(t->at("channels").floats, std::vector<float>{3});
  EXPECT_EQ(t->at("type").strings[0], "texture");
  EXPECT_EQ(t->count("viewingmatrix"), 0u);
  const QueryValues* s = cache.find("shad.tif");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->at("type").strings[0], "shadow");
  EXPECT_EQ(s->at("channels").floats, std::vector<float>{1});
  ASSERT_TRUE(s->count("viewingmatrix"));
  const auto& m = s->at("viewingmatrix").floats;
  EXPECT_FLOAT_EQ(m[12], 1);
  EXPECT_FLOAT_EQ(m[13], 2);
  EXPECT_FLOAT_EQ(m[14], 8);
  EXPECT_FLOAT_EQ(m[15], 1);
  EXPECT_TRUE(cache.takeWarnings().empty());
  EXPECT_EQ(cache.find("nothere.tx"), nullptr);
  EXPECT_EQ(cache.find("nothere.tx"), nullptr);
  std::vector<std::string> w = cache.takeWarnings();
  ASSERT_EQ(w.size(), 1u);  // once per texture
  EXPECT_NE(w[0].find("nothere.tx"), std::string::npos);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace tessera::render
