// glTF 2.0 / GLB: sphere-mesh round trips through EXT_sphere_mesh, the KHR_implicit_shapes
// capsules written beside it, triangle-mesh input (node transforms, indexed or not), and
// malformed input. tinygltf is not visible here (it stays inside the runtime), so hand-made
// files are JSON text with base64 buffers.
#include <cstring>
#include <limits>

#include "io_test_support.h"
#include "spheremesh/gltf_io.h"
#include "spheremesh/sphere_mesh_io.h"

namespace spheremesh {
namespace {

using testing::expectError;
using testing::expectSameMesh;
using testing::randomMesh;

std::string base64(const std::string& bytes) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    uint32_t v = uint32_t(uint8_t(bytes[i])) << 16 | uint32_t(uint8_t(bytes[i + 1])) << 8 |
                 uint8_t(bytes[i + 2]);
    for (int s = 18; s >= 0; s -= 6) out += k[(v >> s) & 63];
  }
  if (i + 1 == bytes.size()) {
    uint32_t v = uint32_t(uint8_t(bytes[i])) << 16;
    out += k[v >> 18];
    out += k[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == bytes.size()) {
    uint32_t v = uint32_t(uint8_t(bytes[i])) << 16 | uint32_t(uint8_t(bytes[i + 1])) << 8;
    out += k[v >> 18];
    out += k[(v >> 12) & 63];
    out += k[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

template <class T>
void put(std::string& out, T v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}

std::string bufferJson(const std::string& bytes) {
  return R"("buffers":[{"byteLength":)" + std::to_string(bytes.size()) +
         R"(,"uri":"data:application/octet-stream;base64,)" + base64(bytes) + R"("}])";
}

std::string withoutSpaces(std::string s) {
  std::erase_if(s, [](char c) { return c == ' ' || c == '\n' || c == '\r' || c == '\t'; });
  return s;
}

SphereMesh parse(std::string_view bytes) {
  return parseSphereMeshGltf(bytes, "bad.gltf");
}

// A hand-written glTF whose node 0 has EXT_sphere_mesh over @p spheres (x y z r each) and
// the extension members @p ext (JSON), with extra @p accessors appended after accessor 0.
std::string sphereMeshJson(const std::vector<float>& spheres, const std::string& ext,
                           const std::string& extraAccessors = "",
                           const std::string& extraBytes = "") {
  std::string bytes;
  for (float f : spheres) put(bytes, f);
  const size_t sphereBytes = bytes.size();
  bytes += extraBytes;
  return R"({"asset":{"version":"2.0"},"extensionsUsed":["EXT_sphere_mesh"],)"
         R"("nodes":[{"extensions":{"EXT_sphere_mesh":{)" +
         ext + R"(}}}],"scenes":[{"nodes":[0]}],)" +
         R"("accessors":[{"bufferView":0,"componentType":5126,"type":"VEC4","count":)" +
         std::to_string(spheres.size() / 4) + "}" + extraAccessors + "]," +
         R"("bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":)" +
         std::to_string(sphereBytes) + "}" +
         (extraBytes.empty() ? std::string()
                             : R"(,{"buffer":0,"byteOffset":)" + std::to_string(sphereBytes) +
                                   R"(,"byteLength":)" + std::to_string(extraBytes.size()) + "}") +
         "]," + bufferJson(bytes) + "}";
}

TEST(GltfFormat, RandomMeshesRoundTripAsGltfBitExactly) {
  std::mt19937 rng(777);
  for (int i = 0; i < 25; ++i) {
    SCOPED_TRACE(i);
    SphereMesh m = randomMesh(rng, 40, i % 2 == 1);
    const std::string json = formatSphereMeshGltf(m, nullptr, false);
    EXPECT_EQ(withoutSpaces(json).front(), '{');
    expectSameMesh(m, parseSphereMeshGltf(json, "rt.gltf"));
  }
}

TEST(GltfFormat, RandomMeshesRoundTripAsGlbBitExactly) {
  std::mt19937 rng(778);
  for (int i = 0; i < 25; ++i) {
    SCOPED_TRACE(i);
    SphereMesh m = randomMesh(rng, 40, i % 2 == 1);
    const std::string glb = formatSphereMeshGltf(m, nullptr, true);
    EXPECT_EQ(glb.substr(0, 4), "glTF");
    expectSameMesh(m, parseSphereMeshGltf(glb, "rt.glb"));
  }
}

TEST(GltfFormat, EmptyMeshRoundTrips) {
  EXPECT_TRUE(parse(formatSphereMeshGltf(SphereMesh{}, nullptr, false)).empty());
  EXPECT_TRUE(parse(formatSphereMeshGltf(SphereMesh{}, nullptr, true)).empty());
}

TEST(GltfFormat, WritesOneKhrCapsulePerSegmentAlongLocalY) {
  SphereMesh m;
  m.spheres = {{glm::vec3(0, 0, 0), 1.0f}, {glm::vec3(0, 0, 2), 0.5f}, {glm::vec3(5, 0, 0), 0.25f}};
  m.segments = {{0, 1}};
  const std::string json = withoutSpaces(formatSphereMeshGltf(m, nullptr, false));
  EXPECT_NE(json.find(R"("KHR_implicit_shapes":{"shapes":[{"capsule":{)"), std::string::npos)
      << json;
  EXPECT_NE(json.find(R"("height":2.0)"), std::string::npos);
  EXPECT_NE(json.find(R"("radiusBottom":1.0)"), std::string::npos);
  EXPECT_NE(json.find(R"("radiusTop":0.5)"), std::string::npos);
  EXPECT_NE(json.find(R"("type":"capsule")"), std::string::npos);
  // Placed at the middle, +Y turned onto +Z: a quarter turn about X.
  EXPECT_NE(json.find(R"("translation":[0.0,0.0,1.0])"), std::string::npos) << json;
  EXPECT_NE(json.find(R"("rotation":[0.707106781186547)"), std::string::npos) << json;
  EXPECT_NE(json.find(R"(,0.0,0.0,0.707106781186547)"), std::string::npos) << json;
  EXPECT_NE(json.find(R"("KHR_physics_rigid_bodies":{"collider":{"geometry":{"shape":0}}})"),
            std::string::npos);
  EXPECT_NE(json.find(R"("extensionsUsed":["EXT_sphere_mesh","KHR_implicit_shapes")"),
            std::string::npos);
}

TEST(GltfFormat, CapsuleAlongMinusYAndCoincidentCentres) {
  SphereMesh m;
  m.spheres = {{glm::vec3(0, 3, 0), 1.0f}, {glm::vec3(0, 1, 0), 1.0f}, {glm::vec3(0, 1, 0), 2.0f}};
  m.segments = {{0, 1}, {1, 2}};
  const std::string json = withoutSpaces(formatSphereMeshGltf(m, nullptr, false));
  EXPECT_NE(json.find(R"("rotation":[1.0,0.0,0.0,0.0])"), std::string::npos) << json;
  EXPECT_NE(json.find(R"({"sphere":{"radius":2.0},"type":"sphere"})"), std::string::npos) << json;
  expectSameMesh(m, parse(json));
}

TEST(GltfFormat, RenderMeshIsStoredBesideAndReadByParseTriangleMeshGltf) {
  std::mt19937 rng(12);
  SphereMesh m = randomMesh(rng, 20);
  TriangleMesh render;
  render.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  render.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  for (bool binary : {false, true}) {
    SCOPED_TRACE(binary);
    const std::string bytes = formatSphereMeshGltf(m, &render, binary);
    expectSameMesh(m, parseSphereMeshGltf(bytes, "x"));
    TriangleMesh back = parseTriangleMeshGltf(bytes, "x");
    EXPECT_EQ(back.positions, render.positions);
    EXPECT_EQ(back.triangles, render.triangles);
  }
}

TEST(GltfFormat, ParseTriangleMeshAppliesNodeTransformsAndReadsUnindexedPrimitives) {
  // Buffer: 3 positions (a triangle), then 3 uint16 indices (+ 2 bytes padding).
  std::string bytes;
  for (float f : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) put(bytes, f);
  for (uint16_t i : {0, 1, 2, 0}) put(bytes, i);
  const std::string json =
      R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0,3]}],)"
      R"("nodes":[{"translation":[10,0,0],"children":[1,2]},)"
      R"({"mesh":0,"scale":[2,2,2]},)"
      R"({"mesh":1,"scale":[-1,1,1]},)"
      R"({"mesh":1,"matrix":[0,1,0,0, -1,0,0,0, 0,0,1,0, 0,0,5,1]},)"
      R"({"mesh":0}],)"  // node 4 is in no scene: left out
      R"("meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1},)"
      R"({"attributes":{"POSITION":0},"mode":1}]},)"  // LINES: ignored
      R"({"primitives":[{"attributes":{"POSITION":0}}]}],)"
      R"("accessors":[{"bufferView":0,"componentType":5126,"type":"VEC3","count":3,)"
      R"("min":[0,0,0],"max":[1,1,0]},)"
      R"({"bufferView":1,"componentType":5123,"type":"SCALAR","count":3}],)"
      R"("bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":36},)"
      R"({"buffer":0,"byteOffset":36,"byteLength":6}],)" +
      bufferJson(bytes) + "}";
  TriangleMesh t = parseTriangleMeshGltf(json, "scene.gltf");
  ASSERT_EQ(t.positions.size(), 9u);
  ASSERT_EQ(t.triangles.size(), 3u);
  // Node 1: scaled by 2 under a parent moved by 10 along x.
  EXPECT_EQ(t.positions[1], glm::vec3(12, 0, 0));
  EXPECT_EQ(t.positions[2], glm::vec3(10, 2, 0));
  EXPECT_EQ(t.triangles[0], glm::uvec3(0, 1, 2));
  // Node 2: mirrored in x, so the winding is flipped back to counter-clockwise.
  EXPECT_EQ(t.positions[4], glm::vec3(9, 0, 0));
  EXPECT_EQ(t.triangles[1], glm::uvec3(3, 5, 4));
  // Node 3: a quarter turn about z and a move by 5 along z, given as a matrix.
  EXPECT_EQ(t.positions[7], glm::vec3(0, 1, 5));
  EXPECT_EQ(t.positions[8], glm::vec3(-1, 0, 5));
  EXPECT_EQ(t.triangles[2], glm::uvec3(6, 7, 8));
}

TEST(GltfFormat, ReadsSphereMeshWithNarrowIndexTypes) {
  std::string idx;
  for (uint8_t i : {0, 1, 2, 1}) put(idx, i);  // one triangle (0 1 2) is 3 bytes, segment below
  const std::string json = sphereMeshJson(
      {0, 0, 0, 1, 1, 0, 0, 1, 0, 1, 0, 1, 0, 0, 1, 1}, R"("spheres":0,"triangles":1,"segments":2)",
      R"(,{"bufferView":1,"componentType":5121,"type":"SCALAR","count":3},)"
      R"({"bufferView":1,"byteOffset":2,"componentType":5121,"type":"SCALAR","count":2})",
      idx);
  SphereMesh m = parse(json);
  ASSERT_EQ(m.triangles.size(), 1u);
  ASSERT_EQ(m.segments.size(), 1u);
  EXPECT_EQ(m.segments[0].a, 2u);
  EXPECT_EQ(m.segments[0].b, 1u);
}

TEST(GltfFormat, RandomCorruptionThrowsOnlyError) {
  std::mt19937 rng(9);
  const SphereMesh m = randomMesh(rng, 8);
  TriangleMesh render;
  render.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  render.triangles = {{0, 1, 2}};
  const std::string glb = formatSphereMeshGltf(m, &render, true);
  const std::string json = formatSphereMeshGltf(m, &render, false);
  auto both = [](std::string_view s) {
    try {
      parseSphereMeshGltf(s, "fuzz");
    } catch (const Error&) {
    }
    parseTriangleMeshGltf(s, "fuzz");
  };
  testing::expectRobust(glb, both, 21, 7, 200);
  testing::expectRobust(json, both, 22, 31, 200);
}

// ---- malformed input ------------------------------------------------------------------------

TEST(GltfFormatErrors, EmptyInput) {
  expectError([] { parse(""); }, {"bad.gltf", "empty file"});
  expectError([] { parseTriangleMeshGltf("", "in.glb"); }, {"in.glb", "empty file"});
}

TEST(GltfFormatErrors, GlbGarbage) {
  std::mt19937 rng(1);
  std::string junk = "glTF";
  for (int i = 0; i < 200; ++i) junk += char(rng());
  expectError([&] { parse(junk); }, {"bad.gltf: byte "});
}

TEST(GltfFormatErrors, GlbTruncated) {
  std::mt19937 rng(2);
  const std::string glb = formatSphereMeshGltf(randomMesh(rng, 20), nullptr, true);
  expectError([&] { parse(glb.substr(0, glb.size() / 2)); },
              {"bad.gltf: byte 8", "declares " + std::to_string(glb.size()), "truncated"});
  expectError([&] { parse(glb.substr(0, 10)); }, {"bad.gltf: byte 10", "header needs 20"});
}

TEST(GltfFormatErrors, GlbWrongVersionAndChunks) {
  std::string glb = formatSphereMeshGltf(SphereMesh{}, nullptr, true);
  std::string v1 = glb;
  v1[4] = 1;
  expectError([&] { parse(v1); }, {"bad.gltf: byte 4", "GLB version 1"});
  std::string notJson = glb;
  notJson[16] = 'X';
  expectError([&] { parse(notJson); }, {"bad.gltf: byte 16", "not JSON"});
  std::string longJson = glb;
  longJson[14] = 0x7f;
  expectError([&] { parse(longJson); }, {"bad.gltf: byte 12", "JSON chunk"});
}

TEST(GltfFormatErrors, JsonGarbage) {
  expectError([] { parse("{\"asset\": [1, 2"); }, {"bad.gltf", "invalid glTF"});
  expectError([] { parse("{}"); }, {"bad.gltf", "invalid glTF"});
}

TEST(GltfFormatErrors, NoNodeCarriesTheExtension) {
  expectError([] { parse(R"({"asset":{"version":"2.0"},"nodes":[{}]})"); },
              {"bad.gltf", "no node carries the EXT_sphere_mesh"});
}

TEST(GltfFormatErrors, ExtensionMemberIsNotAnIndex) {
  expectError(
      [] {
        parse(sphereMeshJson({0, 0, 0, 1}, R"("spheres":"zero")"));
      },
      {"bad.gltf: node 0 EXT_sphere_mesh", "\"spheres\" must be an accessor index"});
  expectError(
      [] {
        parse(sphereMeshJson({0, 0, 0, 1}, R"("spheres":-1)"));
      },
      {"must be an accessor index"});
}

TEST(GltfFormatErrors, AccessorIndexOutOfRange) {
  expectError(
      [] {
        parse(sphereMeshJson({0, 0, 0, 1}, R"("spheres":0,"segments":9)"));
      },
      {"bad.gltf: node 0 EXT_sphere_mesh: segments", "accessor 9 out of range"});
}

TEST(GltfFormatErrors, AbsurdAccessorCountInASmallBuffer) {
  std::string json = sphereMeshJson({0, 0, 0, 1}, R"("spheres":0)");
  const std::string from = R"("count":1})";
  json.replace(json.find(from), from.size(), R"("count":2000000000})");
  expectError([&] { parse(json); }, {"spheres", "claims 2000000000 elements"});
}

TEST(GltfFormatErrors, WrongAccessorType) {
  expectError(
      [] {
        parse(sphereMeshJson({0, 0, 0, 1, 1, 0, 0, 1}, R"("spheres":0,"segments":0)"));
      },
      {"segments", "type VEC4, expected SCALAR"});
}

TEST(GltfFormatErrors, IndexOutOfRange) {
  std::string idx;
  for (uint32_t i : {0u, 3u}) put(idx, i);
  expectError(
      [&] {
        parse(sphereMeshJson({0, 0, 0, 1, 1, 0, 0, 1}, R"("spheres":0,"segments":1)",
                             R"(,{"bufferView":1,"componentType":5125,"type":"SCALAR","count":2})",
                             idx));
      },
      {"segments 0", "index 3 out of range (2 spheres)"});
}

TEST(GltfFormatErrors, OddIndexCount) {
  std::string idx;
  for (uint32_t i : {0u, 1u, 0u}) put(idx, i);
  expectError(
      [&] {
        parse(sphereMeshJson({0, 0, 0, 1, 1, 0, 0, 1}, R"("spheres":0,"segments":1)",
                             R"(,{"bufferView":1,"componentType":5125,"type":"SCALAR","count":3})",
                             idx));
      },
      {"segments accessor holds 3 indices, not a multiple of 2"});
}

TEST(GltfFormatErrors, NaNAndNegativeRadius) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  expectError(
      [&] {
        parse(sphereMeshJson({0, 0, 0, nan}, R"("spheres":0)"));
      },
      {"bad.gltf", "sphere 0", "radius"});
  expectError(
      [&] {
        parse(sphereMeshJson({0, 0, 0, -1}, R"("spheres":0)"));
      },
      {"bad.gltf", "sphere 0", "negative"});
}

TEST(GltfFormatErrors, TriangleMeshWithoutTriangles) {
  expectError([] { parseTriangleMeshGltf(formatSphereMeshGltf(SphereMesh{}, nullptr, true), "s"); },
              {"s: no triangles"});
}

TEST(GltfFormatErrors, TriangleMeshNodeCycle) {
  expectError(
      [] {
        parseTriangleMeshGltf(R"({"asset":{"version":"2.0"},"scenes":[{"nodes":[0]}],)"
                              R"("nodes":[{"children":[1]},{"children":[0]}]})",
                              "cycle.gltf");
      },
      {"cycle.gltf", "reached twice"});
}

TEST(GltfFormatErrors, TriangleMeshIndexOutOfRange) {
  std::string bytes;
  for (float f : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) put(bytes, f);
  for (uint32_t i : {0u, 1u, 3u}) put(bytes, i);
  const std::string json =
      R"({"asset":{"version":"2.0"},"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],)"
      R"("meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],)"
      R"("accessors":[{"bufferView":0,"componentType":5126,"type":"VEC3","count":3},)"
      R"({"bufferView":1,"componentType":5125,"type":"SCALAR","count":3}],)"
      R"("bufferViews":[{"buffer":0,"byteLength":36},{"buffer":0,"byteOffset":36,"byteLength":12}],)" +
      bufferJson(bytes) + "}";
  expectError([&] { parseTriangleMeshGltf(json, "t.gltf"); },
              {"t.gltf: mesh 0 primitive 0", "index 3 out of range (3 vertices)"});
}

TEST(GltfFormatErrors, WriterRefusesAnInvalidRenderMesh) {
  TriangleMesh render;
  render.positions = {{0, 0, 0}};
  render.triangles = {{0, 0, 1}};
  expectError([&] { formatSphereMeshGltf(SphereMesh{}, &render, true); },
              {"render mesh", "out of range"});
}

}  // namespace
}  // namespace spheremesh
