// PLY sphere-meshes: ASCII and binary round trips, files from other writers (radius named r,
// doubles, extra properties and elements, an edge element, big endian), and malformed input.
#include <bit>
#include <cstring>
#include <limits>

#include "io_test_support.h"
#include "spheremesh/sphere_mesh_io.h"

namespace spheremesh {
namespace {

using testing::expectError;
using testing::expectSameMesh;
using testing::randomMesh;

SphereMesh parse(std::string_view bytes) {
  return parseSphereMeshPly(bytes, "bad.ply");
}

// Appends @p v in little or big endian byte order.
template <class T>
void put(std::string& out, T v, bool bigEndian = false) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &v, sizeof v);
  if (bigEndian)
    for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  out.append(reinterpret_cast<const char*>(b), sizeof b);
}

constexpr const char* kBinaryHeader =
    "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\n"
    "property float y\nproperty float z\nproperty float radius\nelement face 1\n"
    "property list uchar int vertex_indices\nend_header\n";

TEST(PlyFormat, RandomMeshesRoundTripBinaryBitExactly) {
  std::mt19937 rng(31337);
  for (int i = 0; i < 40; ++i) {
    SCOPED_TRACE(i);
    SphereMesh m = randomMesh(rng, 50, i % 2 == 1);
    const std::string bytes = formatSphereMeshPly(m, true);
    EXPECT_EQ(bytes.substr(0, 36), "ply\nformat binary_little_endian 1.0\n");
    expectSameMesh(m, parseSphereMeshPly(bytes, "rt.ply"));
  }
}

TEST(PlyFormat, RandomMeshesRoundTripAsciiBitExactly) {
  std::mt19937 rng(4242);
  for (int i = 0; i < 40; ++i) {
    SCOPED_TRACE(i);
    SphereMesh m = randomMesh(rng, 50, i % 2 == 1);
    const std::string bytes = formatSphereMeshPly(m, false);
    EXPECT_EQ(bytes.substr(0, 21), "ply\nformat ascii 1.0\n");
    expectSameMesh(m, parseSphereMeshPly(bytes, "rt.ply"));
    EXPECT_EQ(bytes, formatSphereMeshPly(m, false));
  }
}

TEST(PlyFormat, EmptyMeshRoundTrips) {
  EXPECT_TRUE(parse(formatSphereMeshPly(SphereMesh{}, true)).empty());
  EXPECT_TRUE(parse(formatSphereMeshPly(SphereMesh{}, false)).empty());
}

TEST(PlyFormat, ReadsOtherWritersAsciiWithRNamedRadiusDoublesExtrasAndEdges) {
  SphereMesh m = parse(
      "ply\r\nformat ascii 1.0\r\ncomment made by hand\r\nobj_info none\r\n"
      "element vertex 4\r\nproperty double x\r\nproperty double y\r\nproperty double z\r\n"
      "property uchar red\r\nproperty double r\r\nproperty list uchar float normal\r\n"
      "element material 1\r\nproperty list int int ids\r\n"
      "element face 2\r\nproperty uchar flags\r\nproperty list uchar uint vertex_index\r\n"
      "element edge 1\r\nproperty int vertex1\r\nproperty int vertex2\r\nproperty uchar kind\r\n"
      "end_header\r\n"
      "0 0 0 255 1.5 3 0 0 1\r\n"
      "1 0 0 0 0.5 0\r\n"
      "0  1 0 9 0.25 1 7\r\n"
      "\r\n"
      "0 0 1 9 0 0\r\n"
      "5 1 2 3 4 5\r\n"
      "7 3 0 1 2\r\n"
      "0 2 1 3\r\n"
      "2 3 0\r\n");
  ASSERT_EQ(m.spheres.size(), 4u);
  EXPECT_EQ(m.spheres[0].radius, 1.5f);
  EXPECT_EQ(m.spheres[2].center, glm::vec3(0, 1, 0));
  EXPECT_EQ(m.spheres[2].radius, 0.25f);
  ASSERT_EQ(m.triangles.size(), 1u);
  EXPECT_EQ(m.triangles[0].c, 2u);
  ASSERT_EQ(m.segments.size(), 2u);  // one face of 2, one edge
  EXPECT_EQ(m.segments[0].a, 1u);
  EXPECT_EQ(m.segments[0].b, 3u);
  EXPECT_EQ(m.segments[1].a, 2u);
  EXPECT_EQ(m.segments[1].b, 3u);
}

TEST(PlyFormat, ReadsBigEndianBinaryWithDoublesAndSkipsForeignLists) {
  std::string b =
      "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty double x\n"
      "property double y\nproperty double z\nproperty float radius\nproperty list uchar short "
      "extra\nelement face 1\nproperty list uchar ushort vertex_indices\n"
      "element edge 1\nproperty uint vertex1\nproperty uint vertex2\nend_header\n";
  for (int i = 0; i < 3; ++i) {
    put(b, double(i), true);
    put(b, double(-i), true);
    put(b, 0.5 * i, true);
    put(b, 0.25f * float(i + 1), true);
    put<uint8_t>(b, 2);
    put<int16_t>(b, -7, true);
    put<int16_t>(b, 300, true);
  }
  put<uint8_t>(b, 3);
  for (uint16_t v : {2, 1, 0}) put(b, v, true);
  put<uint32_t>(b, 0, true);
  put<uint32_t>(b, 2, true);
  SphereMesh m = parse(b);
  ASSERT_EQ(m.spheres.size(), 3u);
  EXPECT_EQ(m.spheres[2].center, glm::vec3(2, -2, 1));
  EXPECT_EQ(m.spheres[2].radius, 0.75f);
  ASSERT_EQ(m.triangles.size(), 1u);
  EXPECT_EQ(m.triangles[0].a, 2u);
  ASSERT_EQ(m.segments.size(), 1u);
  EXPECT_EQ(m.segments[0].b, 2u);
}

TEST(PlyFormat, RandomCorruptionThrowsOnlyError) {
  std::mt19937 rng(3);
  const SphereMesh m = randomMesh(rng, 10);
  testing::expectRobust(
      formatSphereMeshPly(m, true), [](std::string_view s) { parse(s); }, 1);
  testing::expectRobust(
      formatSphereMeshPly(m, false), [](std::string_view s) { parse(s); }, 2);
}

// ---- malformed input ------------------------------------------------------------------------

TEST(PlyFormatErrors, EmptyFile) {
  expectError([] { parse(""); }, {"bad.ply", "empty file"});
}

TEST(PlyFormatErrors, NotAPlyFile) {
  expectError([] { parse("solid cube\nfacet normal 0 0 1\n"); }, {"bad.ply:1:", "not a PLY"});
}

TEST(PlyFormatErrors, TriangleMeshWithoutRadiusIsNotASphereMesh) {
  expectError(
      [] {
        parse(
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
            "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
            "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
      },
      {"bad.ply", "not a sphere-mesh", "radius"});
}

TEST(PlyFormatErrors, MissingCoordinate) {
  expectError(
      [] {
        parse(
            "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float z\n"
            "property float radius\nend_header\n0 0 1\n");
      },
      {"bad.ply:3:", "no y property"});
}

TEST(PlyFormatErrors, NoVertexElement) {
  expectError([] { parse("ply\nformat ascii 1.0\nend_header\n"); }, {"bad.ply", "no vertex"});
}

TEST(PlyFormatErrors, HeaderWithoutEndHeader) {
  expectError([] { parse("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"); },
              {"bad.ply", "no end_header"});
}

TEST(PlyFormatErrors, HeaderWithoutFormat) {
  expectError([] { parse("ply\nelement vertex 0\nend_header\n"); }, {"bad.ply", "no format"});
}

TEST(PlyFormatErrors, UnknownFormatVersionOrType) {
  expectError([] { parse("ply\nformat binary_middle_endian 1.0\nend_header\n"); },
              {"bad.ply:2:", "unknown PLY format"});
  expectError([] { parse("ply\nformat ascii 2.0\nend_header\n"); }, {"bad.ply:2:", "version"});
  expectError([] { parse("ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\n"); },
              {"bad.ply:4:", "unknown PLY type"});
  expectError([] { parse("ply\nformat ascii 1.0\nproperty float x\nend_header\n"); },
              {"bad.ply:3:", "before any element"});
  expectError([] { parse("ply\nformat ascii 1.0\nelement vertex many\nend_header\n"); },
              {"bad.ply:3:", "element <name> <count>"});
}

TEST(PlyFormatErrors, BinaryTruncatedMidVertex) {
  std::string b = kBinaryHeader;
  const size_t body = b.size();
  for (float f : {0.f, 0.f, 0.f, 1.f, 1.f, 0.f}) put(b, f);  // vertex 1 stops after y
  expectError([&] { parse(b); }, {"bad.ply: byte " + std::to_string(body + 24),
                                  "unexpected end of file", "vertex 1 of 2", "property z"});
}

TEST(PlyFormatErrors, BinaryTruncatedMidFace) {
  std::string b = kBinaryHeader;
  for (float f : {0.f, 0.f, 0.f, 1.f, 1.f, 0.f, 0.f, 1.f}) put(b, f);
  put<uint8_t>(b, 3);
  put<int32_t>(b, 0);
  expectError([&] { parse(b); }, {"bad.ply: byte ", "face 0 of 1"});
}

TEST(PlyFormatErrors, AsciiTruncated) {
  expectError(
      [] {
        parse(
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
            "property float z\nproperty float radius\nend_header\n0 0 0 1\n1 0 0 1\n");
      },
      {"bad.ply:11:", "unexpected end of file", "vertex 2 of 3"});
}

TEST(PlyFormatErrors, AbsurdVertexCountInA100ByteFile) {
  std::string b =
      "ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\nproperty float x\n"
      "property float y\nproperty float z\nproperty float radius\nend_header\n";
  b.resize(b.size() + 100, '\0');
  expectError([&] { parse(b); }, {"bad.ply: byte ", "2000000000 rows", "100 bytes remain"});
  std::string a =
      "ply\nformat ascii 1.0\nelement vertex 2000000000\nproperty float x\nproperty float y\n"
      "property float z\nproperty float r\nend_header\n0 0 0 1\n";
  expectError([&] { parse(a); }, {"bad.ply:", "2000000000 rows"});
}

TEST(PlyFormatErrors, VertexCountBeyond32Bits) {
  expectError(
      [] {
        parse(
            "ply\nformat ascii 1.0\nelement vertex 99999999999\nproperty float x\n"
            "property float y\nproperty float z\nproperty float r\nend_header\n");
      },
      {"bad.ply", "99999999999"});
}

TEST(PlyFormatErrors, AbsurdListLengthInAForeignElement) {
  std::string b =
      "ply\nformat binary_little_endian 1.0\nelement vertex 0\nproperty float x\n"
      "property float y\nproperty float z\nproperty float radius\nelement blob 1\n"
      "property list uint double data\nend_header\n";
  put<uint32_t>(b, 0xFFFFFFFFu);
  put(b, 1.0);
  expectError([&] { parse(b); }, {"bad.ply: byte ", "unexpected end of file", "blob 0"});
}

TEST(PlyFormatErrors, FaceWithFourIndices) {
  expectError(
      [] {
        parse(
            "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
            "property float z\nproperty float radius\nelement face 1\n"
            "property list uchar int vertex_indices\nend_header\n0 0 0 1\n1 0 0 1\n0 1 0 1\n"
            "1 1 0 1\n4 0 1 2 3\n");
      },
      {"bad.ply:15:", "face 0", "expected 2 (segment) or 3 (triangle) indices, got 4"});
}

TEST(PlyFormatErrors, BinaryIndexOutOfRangeNamesTheByte) {
  std::string b = kBinaryHeader;
  for (float f : {0.f, 0.f, 0.f, 1.f, 1.f, 0.f, 0.f, 1.f}) put(b, f);
  const size_t face = b.size();
  put<uint8_t>(b, 2);
  put<int32_t>(b, 0);
  put<int32_t>(b, 5);
  expectError([&] { parse(b); }, {"bad.ply: byte " + std::to_string(face), "face 0",
                                  "index 5 out of range (2 spheres)"});
}

TEST(PlyFormatErrors, NegativeIndex) {
  std::string b = kBinaryHeader;
  for (float f : {0.f, 0.f, 0.f, 1.f, 1.f, 0.f, 0.f, 1.f}) put(b, f);
  put<uint8_t>(b, 2);
  put<int32_t>(b, -1);
  put<int32_t>(b, 1);
  expectError([&] { parse(b); }, {"bad.ply: byte ", "face 0", "bad index"});
}

TEST(PlyFormatErrors, BinaryNaNRadius) {
  std::string b = kBinaryHeader;
  const size_t body = b.size();
  for (float f : {0.f, 0.f, 0.f, 1.f, 1.f, 0.f, 0.f, std::numeric_limits<float>::quiet_NaN()})
    put(b, f);
  expectError([&] { parse(b); },
              {"bad.ply: byte " + std::to_string(body + 16), "vertex 1", "radius is NaN"});
}

TEST(PlyFormatErrors, NegativeRadius) {
  expectError(
      [] {
        parse(
            "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
            "property float z\nproperty float radius\nend_header\n0 0 0 -2\n");
      },
      {"bad.ply:9:", "vertex 0", "negative radius"});
}

TEST(PlyFormatErrors, NonNumericAsciiValue) {
  expectError(
      [] {
        parse(
            "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
            "property float z\nproperty float radius\nend_header\n0 zero 0 1\n");
      },
      {"bad.ply:9:", "bad number \"zero\"", "for y"});
}

TEST(PlyFormatErrors, AsciiRowWithTooFewOrTooManyValues) {
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
      "property float z\nproperty float radius\nend_header\n";
  expectError([&] { parse(head + "0 0 0\n"); }, {"bad.ply:9:", "too few values", "radius"});
  expectError([&] { parse(head + "0 0 0 1 9\n"); }, {"bad.ply:9:", "expected 4 values, got 5"});
  expectError([&] { parse(head + "0 0 0 1\n7\n"); }, {"bad.ply:10:", "after the last PLY element"});
}

TEST(PlyFormatErrors, DuplicateElementFromFaceAndEdge) {
  expectError(
      [] {
        parse(
            "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
            "property float z\nproperty float radius\nelement face 1\n"
            "property list uchar int vertex_indices\nelement edge 1\nproperty int vertex1\n"
            "property int vertex2\nend_header\n0 0 0 1\n1 0 0 1\n2 0 1\n1 0\n");
      },
      {"bad.ply", "segment 1", "duplicates"});
}

// Regression (fuzzer): an ASCII face index far beyond uint64_t used to be converted to an
// integer for the message, which is undefined behaviour; it must be a plain out-of-range error.
TEST(PlyFormat, RegressionHugeAsciiIndexIsOutOfRange) {
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
      "property float z\nproperty float radius\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n0 0 0 1\n2 0 0 0.5\n"
      "2 0 222222222222222222222222222 \n";
  try {
    parseSphereMeshPly(ply, "huge.ply");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("out of range"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace spheremesh
