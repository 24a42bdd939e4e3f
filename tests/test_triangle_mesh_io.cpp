// The runtime's PLY triangle-mesh reader (the builder reads .ply through it, not OpenMesh).
#include "spheremesh/triangle_mesh_io.h"

#include <string>

#include <gtest/gtest.h>

#include "spheremesh/error.h"

namespace spheremesh {
namespace {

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

}  // namespace
}  // namespace spheremesh
