// The runtime's triangle-mesh readers (PLY, Wavefront OBJ, OFF, STL; the builder reads every
// mesh through them, not OpenMesh): good files with known counts, polygons fanned, the syntax
// variants of each format, and every kind of malformed input, each answered by an Error that
// names the file and the line or byte.
#include "spheremesh/triangle_mesh_io.h"

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io_test_support.h"
#include "spheremesh/error.h"

namespace spheremesh {
namespace {

using testing::errorOf;

#define EXPECT_HAS(haystack, needle) \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << (haystack)

const std::string kHeader =
    "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
    "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";

TEST(TriangleMeshPly, QuadIsFannedKeepingOrientation) {
  TriangleMesh m = parseTriangleMeshPly(kHeader + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n", "q");
  ASSERT_EQ(m.positions.size(), 4u);
  ASSERT_EQ(m.triangles.size(), 2u);
  EXPECT_EQ(m.triangles[0], glm::uvec3(0, 1, 2));
  EXPECT_EQ(m.triangles[1], glm::uvec3(0, 2, 3));
}

TEST(TriangleMeshPly, RadiusPropertyIsNotNeeded) {
  TriangleMesh m = parseTriangleMeshPly(kHeader + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n", "t");
  EXPECT_EQ(m.triangles.size(), 1u);
}

TEST(TriangleMeshPly, DegenerateFaceOfTwoIndicesIsAnError) {
  EXPECT_THROW(parseTriangleMeshPly(kHeader + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 0 1\n", "s"), Error);
}

TEST(TriangleMeshPly, IndexOutOfRangeNamesTheLine) {
  try {
    parseTriangleMeshPly(kHeader + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 9\n", "bad.ply");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.ply:14"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("out of range"), std::string::npos) << e.what();
  }
}

TEST(TriangleMeshPly, NaNCoordinateIsAnError) {
  EXPECT_THROW(parseTriangleMeshPly(kHeader + "0 nan 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n", "n"),
               Error);
}

// Regression: a fuzzer found OpenMesh's PLY reader looping forever on this header, where
// "end_header" runs into the next line. Ours must answer at once.
TEST(TriangleMeshPly, RegressionEndHeaderRunOnDoesNotHang) {
  const std::string bytes =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
      "end_headerascii 1.0\nelement vertex 2\n";
  EXPECT_THROW(parseTriangleMeshPly(bytes, "fuzz.ply"), Error);
}

TEST(TriangleMeshPly, BinaryTruncatedFaceListIsAnError) {
  std::string bytes =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n";
  bytes.append(36, '\0');                   // three vertices at the origin
  bytes.push_back(static_cast<char>(200));  // a 200-index polygon with no indices following
  EXPECT_THROW(parseTriangleMeshPly(bytes, "t.ply"), Error);
}

// ---- OBJ ----------------------------------------------------------------------------------

// A unit cube, outward, with 8 shared vertices and the statements a triangle mesh ignores.
const std::string kCubeObj =
    "# a cube\nmtllib cube.mtl\no cube\ng side\ns off\nusemtl grey\n"
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
    "vt 0 0\nvt 1 0\nvn 0 0 1\nvp 0.5\nl 1 2\n"
    "f 1 4 3\nf 1 3 2\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\n"
    "f 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8  # last\n";

TEST(TriangleMeshObj, CubeHasKnownCounts) {
  const TriangleMesh m = parseTriangleMeshObj(kCubeObj, "cube.obj");
  EXPECT_EQ(m.positions.size(), 8u);
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_EQ(m.triangles[0], glm::uvec3(0, 3, 2));
  EXPECT_EQ(m.positions[6], glm::vec3(1, 1, 1));
}

TEST(TriangleMeshObj, PolygonsAreFannedKeepingOrientation) {
  const TriangleMesh m =
      parseTriangleMeshObj("v 0 0 0\nv 1 0 0\nv 2 1 0\nv 1 2 0\nv 0 1 0\nf 1 2 3 4 5\n", "p");
  ASSERT_EQ(m.triangles.size(), 3u);
  EXPECT_EQ(m.triangles[0], glm::uvec3(0, 1, 2));
  EXPECT_EQ(m.triangles[1], glm::uvec3(0, 2, 3));
  EXPECT_EQ(m.triangles[2], glm::uvec3(0, 3, 4));
}

TEST(TriangleMeshObj, SlashesAndRelativeIndices) {
  const TriangleMesh m = parseTriangleMeshObj(
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\n"
      "f 1/1 2/2 3/3\nf 1//1 2//1 3//1\nf 1/1/1 2/2/1 3/3/1\nf -3 -2 -1\nf -3/-3 -2//-1 "
      "+3/3/1\n"
      "v 0 0 1\nf -4 -3 -1\n",
      "s.obj");
  ASSERT_EQ(m.triangles.size(), 6u);
  for (int k = 0; k < 5; ++k) EXPECT_EQ(m.triangles[k], glm::uvec3(0, 1, 2)) << k;
  EXPECT_EQ(m.triangles[5], glm::uvec3(0, 1, 3));  // relative to the vertices read so far
}

TEST(TriangleMeshObj, WeightColoursContinuationAndForwardReferences) {
  const TriangleMesh m = parseTriangleMeshObj(
      "f 1 2 \\\n 3\nv 0 0 0 1\nv 1 0 0 0.5 0.5 0.5\r\nv 0 1 0 1 0 0 1\n", "w.obj");
  EXPECT_EQ(m.positions.size(), 3u);
  ASSERT_EQ(m.triangles.size(), 1u);
  EXPECT_EQ(m.triangles[0], glm::uvec3(0, 1, 2));
}

// Each continued line is looked at once: a long run of blank continued lines (which once made
// the joined statement's blanks be rescanned at every line) reads in linear time.
TEST(TriangleMeshObj, LongContinuationStaysLinear) {
  std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  for (int k = 0; k < 100000; ++k) obj += "    \\\n";
  obj += "f 1 2 3\n";
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(parseTriangleMeshObj(obj, "c.obj").triangles.size(), 1u);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
}

TEST(TriangleMeshObj, EmptyFileIsAnError) {
  EXPECT_HAS(errorOf([] { parseTriangleMeshObj("", "e.obj"); }), "e.obj: empty file");
  EXPECT_HAS(errorOf([] { parseTriangleMeshObj(" \n\r\n\t\n", "e.obj"); }), "empty file");
}

TEST(TriangleMeshObj, NoFacesIsAnError) {
  const std::string msg = errorOf([] { parseTriangleMeshObj("v 0 0 0\nv 1 0 0\n", "pts.obj"); });
  EXPECT_HAS(msg, "pts.obj: mesh has no faces");
  EXPECT_HAS(msg, "2 vertices");
}

TEST(TriangleMeshObj, BadNumberNamesTheLine) {
  const std::string msg =
      errorOf([] { parseTriangleMeshObj("v 0 0 0\nv 1 0 1,5\nf 1 2 1\n", "b.obj"); });
  EXPECT_HAS(msg, "b.obj:2:");
  EXPECT_HAS(msg, "bad number \"1,5\"");
}

TEST(TriangleMeshObj, TooFewCoordinatesIsAnError) {
  EXPECT_HAS(errorOf([] { parseTriangleMeshObj("v 0 0\n", "c.obj"); }), "c.obj:1: expected");
}

TEST(TriangleMeshObj, NaNAndInfiniteCoordinatesNameTheLine) {
  std::string msg =
      errorOf([] { parseTriangleMeshObj("v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n", "n.obj"); });
  EXPECT_HAS(msg, "n.obj:3:");
  EXPECT_HAS(msg, "x is NaN");
  msg = errorOf([] { parseTriangleMeshObj("v 0 0 -inf\nf 1 1 1\n", "i.obj"); });
  EXPECT_HAS(msg, "i.obj:1:");
  EXPECT_HAS(msg, "z is infinite");
  msg = errorOf([] { parseTriangleMeshObj("v 0 1e39 0\nf 1 1 1\n", "r.obj"); });
  EXPECT_HAS(msg, "out of float range");
}

TEST(TriangleMeshObj, IndexOutOfRangeNamesTheLine) {
  const std::string msg = errorOf(
      [] { parseTriangleMeshObj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 9\n", "o.obj"); });
  EXPECT_HAS(msg, "o.obj:5:");
  EXPECT_HAS(msg, "index 9 out of range (3 vertices");
}

TEST(TriangleMeshObj, RelativeIndexOutOfRangeNamesTheLine) {
  const std::string msg =
      errorOf([] { parseTriangleMeshObj("v 0 0 0\nv 1 0 0\nf -1 -2 -3\nv 0 1 0\n", "r.obj"); });
  EXPECT_HAS(msg, "r.obj:3:");
  EXPECT_HAS(msg, "-3 out of range (2 vertices so far)");
}

TEST(TriangleMeshObj, IndexZeroIsAnError) {
  const std::string msg =
      errorOf([] { parseTriangleMeshObj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "z.obj"); });
  EXPECT_HAS(msg, "z.obj:4:");
  EXPECT_HAS(msg, "index 0");
}

TEST(TriangleMeshObj, HugeIndexIsAnError) {
  EXPECT_HAS(
      errorOf([] { parseTriangleMeshObj("v 0 0 0\nf 1 1 99999999999999999999999\n", "h.obj"); }),
      "h.obj:2:");
  EXPECT_HAS(
      errorOf([] { parseTriangleMeshObj("v 0 0 0\nf 1 1 -9223372036854775808\n", "h.obj"); }),
      "out of range");
}

TEST(TriangleMeshObj, FaceOfTwoVerticesIsAnError) {
  const std::string msg =
      errorOf([] { parseTriangleMeshObj("v 0 0 0\nv 1 0 0\nf 1 2\n", "two.obj"); });
  EXPECT_HAS(msg, "two.obj:3:");
  EXPECT_HAS(msg, "at least 3 vertices, got 2");
}

TEST(TriangleMeshObj, BadReferenceIsAnError) {
  for (const char* face : {"f 1 2 3/x\n", "f 1 2 3///1\n", "f 1 2 3/0\n", "f 1 2 /3\n",
                           "f 1 2 3/1/\n", "f 1 2 3.0\n"}) {
    const std::string msg = errorOf(
        [&] { parseTriangleMeshObj(std::string("v 0 0 0\nv 1 0 0\nv 0 1 0\n") + face, "f.obj"); });
    EXPECT_HAS(msg, "f.obj:4: bad face vertex");
  }
}

TEST(TriangleMeshObj, BinaryDataIsNotAnObjFile) {
  const std::string bytes(
      "\x7f"
      "ELF\x02\x01\x01\0\0\0",
      10);
  EXPECT_HAS(errorOf([&] { parseTriangleMeshObj(bytes, "elf.obj"); }), "not an OBJ file");
}

// ---- OFF ----------------------------------------------------------------------------------

const std::string kCubeOffBody =
    "8 6 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
    "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 1 2 6 5\n4 2 3 7 6\n4 3 0 4 7\n";

TEST(TriangleMeshOff, CubeOfQuadsIsFanned) {
  const TriangleMesh m = parseTriangleMeshOff("OFF\n" + kCubeOffBody, "cube.off");
  EXPECT_EQ(m.positions.size(), 8u);
  ASSERT_EQ(m.triangles.size(), 12u);
  EXPECT_EQ(m.triangles[0], glm::uvec3(0, 3, 2));
  EXPECT_EQ(m.triangles[1], glm::uvec3(0, 2, 1));
}

TEST(TriangleMeshOff, HeaderIsOptionalAndCountsMayShareItsLine) {
  EXPECT_EQ(parseTriangleMeshOff(kCubeOffBody, "n.off").triangles.size(), 12u);
  EXPECT_EQ(parseTriangleMeshOff("OFF " + kCubeOffBody, "s.off").triangles.size(), 12u);
}

TEST(TriangleMeshOff, HeaderVariantsWithExtraColumnsAndComments) {
  // Comments before the header (CGAL writes them), blank lines, CRLF, per-vertex normals and
  // colours, per-face colours: all read past.
  const TriangleMesh c = parseTriangleMeshOff(
      "# made by hand\r\n\r\nCOFF\r\n3 1 0 # counts\r\n0 0 0 255 0 0 255\r\n"
      "1 0 0 0 255 0 255\r\n0 1 0 0 0 255 255\r\n\r\n3 0 1 2 1 0 0\r\n",
      "c.off");
  EXPECT_EQ(c.positions.size(), 3u);
  EXPECT_EQ(c.positions[1], glm::vec3(1, 0, 0));
  EXPECT_EQ(c.triangles.size(), 1u);
  for (const char* head : {"NOFF", "STOFF", "CNOFF", "STCNOFF"})
    EXPECT_EQ(parseTriangleMeshOff(
                  std::string(head) + "\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n",
                  "v.off")
                  .triangles.size(),
              1u)
        << head;
  EXPECT_EQ(parseTriangleMeshOff("nOFF\n3\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 7\n", "d.off")
                .triangles.size(),
            1u);
}

TEST(TriangleMeshOff, EmptyFileIsAnError) {
  EXPECT_HAS(errorOf([] { parseTriangleMeshOff("", "e.off"); }), "e.off: empty file");
  EXPECT_HAS(errorOf([] { parseTriangleMeshOff("# nothing\n", "e.off"); }), "e.off:");
}

TEST(TriangleMeshOff, NoFacesIsAnError) {
  EXPECT_HAS(errorOf([] { parseTriangleMeshOff("OFF\n1 0 0\n0 0 0\n", "nf.off"); }),
             "nf.off: mesh has no faces");
}

TEST(TriangleMeshOff, TruncatedVerticesNameTheLine) {
  const std::string msg =
      errorOf([] { parseTriangleMeshOff("OFF\n3 1 0\n0 0 0\n1 0 0\n", "t.off"); });
  EXPECT_HAS(msg, "t.off:5: unexpected end of file, expected vertex 2 of 3");
}

TEST(TriangleMeshOff, TruncatedFacesNameTheLine) {
  const std::string msg =
      errorOf([] { parseTriangleMeshOff("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "t.off"); });
  EXPECT_HAS(msg, "t.off:7: unexpected end of file, expected face 1 of 2");
}

TEST(TriangleMeshOff, AbsurdCountIsRefusedBeforeAllocating) {
  const std::string msg =
      errorOf([] { parseTriangleMeshOff("OFF\n4000000000 4000000000 0\n0 0 0\n", "a.off"); });
  EXPECT_HAS(msg, "a.off:2: counts 4000000000 vertices, 4000000000 faces need at least");
  EXPECT_HAS(msg, "but only 6 remain");
  EXPECT_HAS(errorOf([] { parseTriangleMeshOff("OFF\n5000000000 1 0\n", "a.off"); }),
             "bad vertex count");
}

TEST(TriangleMeshOff, BadCountsAreErrors) {
  EXPECT_HAS(errorOf([] { parseTriangleMeshOff("OFF\n3\n", "c.off"); }),
             "c.off:2: expected the counts");
  EXPECT_HAS(errorOf([] { parseTriangleMeshOff("OFF\n3 -1 0\n", "c.off"); }),
             "bad face count \"-1\"");
}

TEST(TriangleMeshOff, NaNCoordinateNamesTheLine) {
  const std::string msg = errorOf(
      [] { parseTriangleMeshOff("OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n", "n.off"); });
  EXPECT_HAS(msg, "n.off:4: vertex 1: y is NaN");
}

TEST(TriangleMeshOff, IndexOutOfRangeNamesTheLine) {
  const std::string msg =
      errorOf([] { parseTriangleMeshOff("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", "o.off"); });
  EXPECT_HAS(msg, "o.off:6: face 0: vertex index 3 out of range (3 vertices)");
  EXPECT_HAS(
      errorOf([] { parseTriangleMeshOff("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", "o.off"); }),
      "bad vertex index \"-1\"");
}

TEST(TriangleMeshOff, MalformedFacesAreErrors) {
  const std::string head = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n";
  EXPECT_HAS(errorOf([&] { parseTriangleMeshOff(head + "2 0 1\n", "f.off"); }),
             "f.off:6: face 0: a face needs at least 3 vertices, got 2");
  EXPECT_HAS(errorOf([&] { parseTriangleMeshOff(head + "4 0 1 2\n", "f.off"); }),
             "declares 4 vertices, but the line has 3 values");
  EXPECT_HAS(errorOf([&] { parseTriangleMeshOff(head + "3 0 1 2 1 1 1 1 1\n", "f.off"); }),
             "expected at most 4 (a colour)");
  EXPECT_HAS(errorOf([&] { parseTriangleMeshOff(head + "three 0 1 2\n", "f.off"); }),
             "bad vertex count");
}

TEST(TriangleMeshOff, NotAnOffFileIsAnError) {
  EXPECT_HAS(errorOf([] { parseTriangleMeshOff("ply\nformat ascii 1.0\n", "p.off"); }),
             "p.off:1: expected an OFF header");
  EXPECT_HAS(errorOf([] { parseTriangleMeshOff("4OFF\n3 1 0\n", "4.off"); }), "not supported");
  EXPECT_HAS(errorOf([] { parseTriangleMeshOff("nOFF\n2\n3 1 0\n", "d.off"); }),
             "only 3D vertices");
}

// Regression: a fuzzer found OpenMesh's OFF reader hanging (libFuzzer timeout) on these 16 bytes:
// "OFF" with NUL and high bytes after it and no newline. Ours must answer at once.
TEST(TriangleMeshOff, RegressionOpenMeshHangOnNulBytesAfterHeader) {
  const std::string bytes("OFF\0\0\x60\xc0\0\x34\xe1\xde\x30\0\0\0\0", 16);
  const auto start = std::chrono::steady_clock::now();
  const std::string msg = errorOf([&] { parseTriangleMeshOff(bytes, "fuzz.off"); });
  EXPECT_HAS(msg, "fuzz.off:1: expected an OFF header");
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(1));
  EXPECT_THROW(parseTriangleMesh(bytes, "fuzz.off"), Error);
}

// Geomview's binary OFF: big-endian int32 and float32 after an "OFF BINARY" line.
class BinaryOff {
 public:
  explicit BinaryOff(const std::string& header = "OFF BINARY\n") : bytes_(header) {}
  BinaryOff& i(int32_t v) { return word(static_cast<uint32_t>(v)); }
  BinaryOff& f(float v) {
    uint32_t bits;
    std::memcpy(&bits, &v, 4);
    return word(bits);
  }
  const std::string& bytes() const { return bytes_; }

 private:
  BinaryOff& word(uint32_t w) {
    for (int s = 24; s >= 0; s -= 8) bytes_ += static_cast<char>((w >> s) & 0xff);
    return *this;
  }
  std::string bytes_;
};

BinaryOff binaryQuad() {
  BinaryOff b;
  b.i(4).i(1).i(0);
  for (float v : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 1.f, 1.f, 0.f, 0.f, 1.f, 0.f}) b.f(v);
  b.i(4).i(0).i(1).i(2).i(3).i(3).f(1).f(0).f(0);  // a quad with an RGB colour
  return b;
}

TEST(TriangleMeshOff, BinaryQuadIsFanned) {
  const TriangleMesh m = parseTriangleMeshOff(binaryQuad().bytes(), "b.off");
  EXPECT_EQ(m.positions.size(), 4u);
  ASSERT_EQ(m.triangles.size(), 2u);
  EXPECT_EQ(m.positions[2], glm::vec3(1, 1, 0));
  EXPECT_EQ(m.triangles[1], glm::uvec3(0, 2, 3));
}

TEST(TriangleMeshOff, BinaryWithColoursAndNormals) {
  BinaryOff b("CNOFF BINARY\n");
  b.i(3).i(1).i(0);
  for (int v = 0; v < 3; ++v) {
    b.f(float(v == 1)).f(float(v == 2)).f(0);  // position
    b.f(0).f(0).f(1);                          // normal
    b.f(1).f(1).f(1).f(1);                     // colour
  }
  b.i(3).i(0).i(1).i(2).i(0);
  const TriangleMesh m = parseTriangleMeshOff(b.bytes(), "cn.off");
  EXPECT_EQ(m.positions[2], glm::vec3(0, 1, 0));
  EXPECT_EQ(m.triangles.size(), 1u);
}

TEST(TriangleMeshOff, BinaryTruncatedAndAbsurdAreErrors) {
  std::string bytes = binaryQuad().bytes();
  EXPECT_HAS(errorOf([&] { parseTriangleMeshOff(bytes.substr(0, bytes.size() - 2), "t.off"); }),
             "t.off: byte ");
  BinaryOff absurd;
  absurd.i(2000000000).i(2000000000).i(0);
  EXPECT_HAS(errorOf([&] { parseTriangleMeshOff(absurd.bytes(), "a.off"); }),
             "a.off: byte 11: counts 2000000000 vertices, 2000000000 faces need at least");
  BinaryOff bad = BinaryOff();
  bad.i(3).i(1).i(0).f(0).f(0).f(NAN);
  for (int k = 0; k < 6; ++k) bad.f(1);
  bad.i(3).i(0).i(1).i(2).i(0);
  EXPECT_HAS(errorOf([&] { parseTriangleMeshOff(bad.bytes(), "n.off"); }), "vertex 0: z is NaN");
}

// ---- STL ----------------------------------------------------------------------------------

const std::string kQuadStl =
    "solid quad\n  facet normal 0 0 1\n    outer loop\n      vertex 0 0 0\n      vertex 1 0 0\n"
    "      vertex 0 1 0\n    endloop\n  endfacet\n  facet normal 0 0 1\n    outer loop\n"
    "      vertex 1 0 0\n      vertex 1 1 0\n      vertex 0 1 0\n    endloop\n  endfacet\n"
    "endsolid quad\n";

TEST(TriangleMeshStl, AsciiIsWeldedInFirstOccurrenceOrder) {
  const TriangleMesh m = parseTriangleMeshStl(kQuadStl, "q.stl");
  ASSERT_EQ(m.positions.size(), 4u);
  ASSERT_EQ(m.triangles.size(), 2u);
  EXPECT_EQ(m.positions[0], glm::vec3(0, 0, 0));
  EXPECT_EQ(m.positions[1], glm::vec3(1, 0, 0));
  EXPECT_EQ(m.positions[2], glm::vec3(0, 1, 0));
  EXPECT_EQ(m.positions[3], glm::vec3(1, 1, 0));
  EXPECT_EQ(m.triangles[0], glm::uvec3(0, 1, 2));
  EXPECT_EQ(m.triangles[1], glm::uvec3(1, 3, 2));
}

TEST(TriangleMeshStl, AsciiFreeFormCrlfSeveralSolidsAndNaNNormal) {
  const std::string stl =
      "solid\r\nfacet normal nan nan nan outer loop vertex 0 0 0 vertex 1 0 0\r\n"
      "vertex 0 1 0 endloop endfacet\r\nendsolid\r\nsolid two\nfacet normal 0 0 1\nouter loop\n"
      "vertex -0 0 0\nvertex 0 1 0\nvertex 0 0 1\nendloop\nendfacet\nendsolid two";
  const TriangleMesh m = parseTriangleMeshStl(stl, "f.stl");
  EXPECT_EQ(m.triangles.size(), 2u);
  EXPECT_EQ(m.positions.size(), 4u);  // -0 and +0 are one position
  EXPECT_EQ(m.triangles[1], glm::uvec3(0, 2, 3));
}

// A binary STL of @p triangles (nine floats each), with @p header as its first bytes.
std::string binaryStl(const std::vector<float>& corners, const std::string& header = "binary") {
  std::string bytes = header;
  bytes.resize(80, ' ');
  const uint32_t n = static_cast<uint32_t>(corners.size() / 9);
  for (int s = 0; s < 32; s += 8) bytes += static_cast<char>((n >> s) & 0xff);
  for (uint32_t t = 0; t < n; ++t) {
    bytes.append(12, '\0');  // normal
    for (int k = 0; k < 9; ++k) {
      char b[4];
      std::memcpy(b, &corners[9 * t + k], 4);  // little endian (the test hosts are)
      bytes.append(b, 4);
    }
    bytes.append(2, '\0');  // attribute
  }
  return bytes;
}

const std::vector<float> kQuadCorners = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};

TEST(TriangleMeshStl, BinaryIsWelded) {
  const TriangleMesh m = parseTriangleMeshStl(binaryStl(kQuadCorners), "b.stl");
  ASSERT_EQ(m.positions.size(), 4u);
  ASSERT_EQ(m.triangles.size(), 2u);
  EXPECT_EQ(m.triangles[1], glm::uvec3(1, 3, 2));
  EXPECT_EQ(m.positions[3], glm::vec3(1, 1, 0));
}

TEST(TriangleMeshStl, BinaryWhoseHeaderSaysSolidIsBinary) {
  // The usual ambiguity: the size matches 84 + 50 n, so it is binary.
  const TriangleMesh m = parseTriangleMeshStl(binaryStl(kQuadCorners, "solid exported"), "s.stl");
  EXPECT_EQ(m.triangles.size(), 2u);
}

TEST(TriangleMeshStl, BinarySizeMismatchNamesBothSizes) {
  std::string bytes = binaryStl(kQuadCorners);
  std::string msg = errorOf([&] { parseTriangleMeshStl(bytes.substr(0, 150), "t.stl"); });
  EXPECT_HAS(msg,
             "t.stl: binary STL header says 2 triangles, which take 184 bytes, but the file "
             "has 150");
  msg = errorOf([&] { parseTriangleMeshStl(bytes + "xx", "t.stl"); });
  EXPECT_HAS(msg, "take 184 bytes, but the file has 186");
  // An absurd count is the same mismatch: nothing is allocated for it.
  bytes[80] = bytes[81] = bytes[82] = bytes[83] = '\xff';
  msg = errorOf([&] { parseTriangleMeshStl(bytes, "a.stl"); });
  EXPECT_HAS(msg, "says 4294967295 triangles, which take 214748364834 bytes");
  // With "solid" in its header it reads as ASCII first; the message tells both readings.
  msg = errorOf(
      [&] { parseTriangleMeshStl(binaryStl(kQuadCorners, "solid x").substr(0, 150), "s.stl"); });
  EXPECT_HAS(msg, "s.stl:");
  EXPECT_HAS(msg, "which take 184 bytes, but the file has 150");
}

TEST(TriangleMeshStl, BinaryShorterThanItsHeaderIsAnError) {
  EXPECT_HAS(errorOf([] { parseTriangleMeshStl(std::string(40, '\x01'), "h.stl"); }),
             "h.stl: binary STL of 40 bytes is shorter than its 84-byte header");
}

TEST(TriangleMeshStl, BinaryWithNoTrianglesHasNoFaces) {
  EXPECT_HAS(errorOf([] { parseTriangleMeshStl(binaryStl({}), "z.stl"); }),
             "z.stl: mesh has no faces");
}

TEST(TriangleMeshStl, BinaryNaNNamesTheTriangle) {
  std::vector<float> corners = kQuadCorners;
  corners[13] = NAN;
  EXPECT_HAS(errorOf([&] { parseTriangleMeshStl(binaryStl(corners), "n.stl"); }),
             "n.stl: byte 134: triangle 1: corner 1: y is NaN");
}

TEST(TriangleMeshStl, EmptyFileIsAnError) {
  EXPECT_HAS(errorOf([] { parseTriangleMeshStl("", "e.stl"); }), "e.stl: empty file");
}

TEST(TriangleMeshStl, AsciiTruncatedNamesTheLine) {
  const std::string msg = errorOf([] { parseTriangleMeshStl(kQuadStl.substr(0, 150), "t.stl"); });
  EXPECT_HAS(msg, "t.stl:");
  EXPECT_HAS(msg, "unexpected end of file");
  EXPECT_HAS(errorOf([] { parseTriangleMeshStl("solid x\n", "t.stl"); }),
             "t.stl:2: unexpected end of file");
}

TEST(TriangleMeshStl, AsciiNoFacetsHasNoFaces) {
  EXPECT_HAS(errorOf([] { parseTriangleMeshStl("solid x\nendsolid x\n", "n.stl"); }),
             "n.stl: mesh has no faces");
}

TEST(TriangleMeshStl, AsciiBadNumberAndNaNNameTheLine) {
  std::string stl = kQuadStl;
  stl.replace(stl.find("vertex 1 1 0"), 12, "vertex 1 nan 0");
  EXPECT_HAS(errorOf([&] { parseTriangleMeshStl(stl, "n.stl"); }),
             "n.stl:12: facet 1: vertex 1: y is NaN");
  stl = kQuadStl;
  stl.replace(stl.find("vertex 1 1 0"), 12, "vertex 1 1 O");
  EXPECT_HAS(errorOf([&] { parseTriangleMeshStl(stl, "b.stl"); }),
             "b.stl:12: facet 1: vertex 1: bad number \"O\" for z");
}

TEST(TriangleMeshStl, AsciiWrongKeywordNamesTheLine) {
  std::string stl = kQuadStl;
  stl.replace(stl.find("endloop"), 7, "endlop");
  EXPECT_HAS(errorOf([&] { parseTriangleMeshStl(stl, "k.stl"); }),
             "k.stl:7: expected \"endloop\", got \"endlop\"");
  EXPECT_HAS(errorOf([&] { parseTriangleMeshStl(kQuadStl + "junk\n", "k.stl"); }),
             "k.stl:17: expected \"solid\" or the end of the file");
}

// ---- by extension -------------------------------------------------------------------------

TEST(TriangleMeshAny, DispatchesByExtension) {
  EXPECT_EQ(parseTriangleMesh(kCubeObj, "dir.x/Cube.OBJ").triangles.size(), 12u);
  EXPECT_EQ(parseTriangleMesh("OFF\n" + kCubeOffBody, "c.off").triangles.size(), 12u);
  EXPECT_EQ(parseTriangleMesh(kQuadStl, "q.Stl").triangles.size(), 2u);
  EXPECT_EQ(parseTriangleMesh(kHeader + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n", "t.ply")
                .triangles.size(),
            1u);
  EXPECT_HAS(errorOf([] { parseTriangleMesh("1 2 3\n", "points.xyz"); }),
             "points.xyz: unknown mesh format 'xyz'");
}

}  // namespace
}  // namespace spheremesh
