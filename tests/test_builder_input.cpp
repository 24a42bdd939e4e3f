// Triangle-mesh input (OBJ, OFF, PLY, STL and glTF through the runtime's readers) and
// preparation: welding, degenerate faces, orientation, non-manifold input, pre-decimation.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>
#include <glm/geometric.hpp>

#include "io_test_support.h"
#include "procedural_meshes.h"
#include "spheremesh/error.h"
#include "spheremesh/mesh_input.h"

#if __has_include("spheremesh/gltf_io.h")
#include "spheremesh/gltf_io.h"
#define HAVE_GLTF 1
#endif

namespace spheremesh {
namespace {

namespace fs = std::filesystem;

class TempDir {
 public:
  TempDir() {
    path_ = fs::temp_directory_path() /
            ("spheremesh_input_test_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string write(const std::string& name, const std::string& text) const {
    const std::string p = (path_ / name).string();
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  std::string path(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

// A unit cube, outward, as OBJ text with 8 shared vertices.
const char* kCubeObj =
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
    "f 1 4 3\nf 1 3 2\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\n"
    "f 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n";

double signedVolume(const TriangleMesh& m) {
  double v = 0.0;
  for (const glm::uvec3& t : m.triangles) {
    const glm::dvec3 a(m.positions[t[0]]), b(m.positions[t[1]]), c(m.positions[t[2]]);
    v += glm::dot(a, glm::cross(b, c)) / 6.0;
  }
  return v;
}

using testing::errorOf;

TEST(MeshInput, ReadsObjCube) {
  TempDir dir;
  PrepareReport report;
  const TriangleMesh m = readTriangleMesh(dir.write("cube.obj", kCubeObj), {}, &report);
  EXPECT_EQ(m.positions.size(), 8u);
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_NEAR(signedVolume(m), 1.0, 1e-6);
  EXPECT_FALSE(report.flipped);
}

TEST(MeshInput, ReadsOffAndTriangulatesQuads) {
  TempDir dir;
  const std::string off =
      "OFF\n8 6 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
      "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 1 2 6 5\n4 2 3 7 6\n4 3 0 4 7\n";
  const TriangleMesh m = readTriangleMesh(dir.write("cube.off", off));
  EXPECT_EQ(m.positions.size(), 8u);
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_NEAR(signedVolume(m), 1.0, 1e-6);
}

TEST(MeshInput, ReadsAsciiStlAndPly) {
  TempDir dir;
  const std::string stl =
      "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
      "endloop\nendfacet\nfacet normal 0 0 1\nouter loop\nvertex 1 0 0\nvertex 1 1 0\n"
      "vertex 0 1 0\nendloop\nendfacet\nendsolid t\n";
  const TriangleMesh s = readTriangleMesh(dir.write("quad.stl", stl));
  EXPECT_EQ(s.triangles.size(), 2u);
  EXPECT_EQ(s.positions.size(), 4u);  // STL repeats vertices; they are welded
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n";
  const TriangleMesh p = readTriangleMesh(dir.write("quad.ply", ply));
  EXPECT_EQ(p.triangles.size(), 2u);
  EXPECT_EQ(p.positions.size(), 4u);
}

TEST(MeshInput, MissingFileIsClearError) {
  const std::string msg = errorOf([] { readTriangleMesh("/nonexistent/dir/mesh.obj"); });
  EXPECT_NE(msg.find("no such file"), std::string::npos) << msg;
  EXPECT_NE(msg.find("/nonexistent/dir/mesh.obj"), std::string::npos) << msg;
}

TEST(MeshInput, DirectoryAndUnknownExtensionAreErrors) {
  TempDir dir;
  EXPECT_NE(errorOf([&] { readTriangleMesh(dir.path("")); }).find("directory"), std::string::npos);
  const std::string msg = errorOf([&] { readTriangleMesh(dir.write("a.xyz", "1 2 3\n")); });
  EXPECT_NE(msg.find("unknown mesh format"), std::string::npos) << msg;
}

TEST(MeshInput, EmptyAndFacelessFilesAreErrors) {
  TempDir dir;
  const std::string empty = errorOf([&] { readTriangleMesh(dir.write("empty.obj", "")); });
  EXPECT_NE(empty.find("empty.obj"), std::string::npos) << empty;
  const std::string faceless =
      errorOf([&] { readTriangleMesh(dir.write("pts.obj", "v 0 0 0\nv 1 0 0\n")); });
  EXPECT_NE(faceless.find("pts.obj"), std::string::npos) << faceless;
}

TEST(MeshInput, MalformedOffIsError) {
  TempDir dir;
  const std::string msg =
      errorOf([&] { readTriangleMesh(dir.write("bad.off", "OFF\n3 1 0\n0 0 0\nfoo\n")); });
  EXPECT_NE(msg.find("bad.off"), std::string::npos) << msg;
}

TEST(MeshInput, NanCoordinatesAreError) {
  TempDir dir;
  const std::string msg = errorOf(
      [&] { readTriangleMesh(dir.write("nan.obj", "v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n")); });
  EXPECT_NE(msg.find("nan.obj"), std::string::npos) << msg;
}

TEST(MeshInput, AllDegenerateFacesIsError) {
  TempDir dir;
  const std::string msg = errorOf(
      [&] { readTriangleMesh(dir.write("flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n")); });
  EXPECT_NE(msg.find("no faces"), std::string::npos) << msg;
}

TEST(MeshInput, NonManifoldFinIsKept) {
  // Three triangles on one edge: OpenMesh separates the third; welding joins it back.
  TempDir dir;
  const std::string obj =
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\n"
      "f 1 2 3\nf 2 1 4\nf 1 2 5\n";
  const TriangleMesh m = readTriangleMesh(dir.write("fin.obj", obj));
  EXPECT_EQ(m.triangles.size(), 3u);
  EXPECT_EQ(m.positions.size(), 5u);
}

TEST(MeshInput, WithoutPreparationKeepsFileAsIs) {
  TempDir dir;
  InputOptions o;
  o.prepare = false;
  const TriangleMesh m =
      readTriangleMesh(dir.write("v.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 5 5\nf 1 2 3\n"), o);
  EXPECT_EQ(m.positions.size(), 4u);  // the unused vertex stays
}

#ifdef HAVE_GLTF
TEST(MeshInput, ReadsGltfRenderMesh) {
  TempDir dir;
  TriangleMesh cube;
  cube.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  cube.triangles = {{0, 1, 2}};
  SphereMesh sm;
  sm.spheres.push_back({});
  const std::string path = dir.write("tri.glb", formatSphereMeshGltf(sm, &cube, true));
  const TriangleMesh m = readTriangleMesh(path);
  EXPECT_EQ(m.triangles.size(), 1u);
  EXPECT_EQ(m.positions.size(), 3u);
}
#endif

// ---- prepareMesh ----

TEST(PrepareMesh, WeldsExactAndNearDuplicates) {
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 0, 0}, {1, 1, 1e-9f}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}, {3, 4, 5}};
  PrepareReport r;
  const TriangleMesh out = prepareMesh(m, {}, &r);
  EXPECT_EQ(out.positions.size(), 4u);
  EXPECT_EQ(out.triangles.size(), 2u);
  EXPECT_EQ(r.weldedVertices, 2u);
  PrepareOptions exact;
  exact.weldTolerance = 0.0;
  EXPECT_EQ(prepareMesh(m, exact).positions.size(), 5u);
}

TEST(PrepareMesh, DropsDegenerateAndDuplicateFaces) {
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}};
  m.triangles = {{0, 1, 2}, {1, 2, 0}, {0, 0, 1}, {0, 1, 3}, {0, 2, 1}};
  PrepareReport r;
  const TriangleMesh out = prepareMesh(m, {}, &r);
  // Kept: (0,1,2) and its opposite (0,2,1) (a two-sided sheet); gone: the rotation, the
  // repeated index, the collinear one; vertex 3 goes unused.
  EXPECT_EQ(out.triangles.size(), 2u);
  EXPECT_EQ(r.degenerateFaces, 3u);
  EXPECT_EQ(out.positions.size(), 3u);
}

TEST(PrepareMesh, FlipsInsideOutClosedMesh) {
  TempDir dir;
  InputOptions raw;
  raw.prepare = false;
  TriangleMesh cube = readTriangleMesh(dir.write("c.obj", kCubeObj), raw);
  for (glm::uvec3& t : cube.triangles) std::swap(t[1], t[2]);
  ASSERT_LT(signedVolume(cube), 0.0);
  PrepareReport r;
  const TriangleMesh out = prepareMesh(cube, {}, &r);
  EXPECT_TRUE(r.flipped);
  EXPECT_NEAR(signedVolume(out), 1.0, 1e-6);
}

TEST(PrepareMesh, OpenMeshIsNotFlipped) {
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.triangles = {{0, 2, 1}};
  PrepareReport r;
  const TriangleMesh out = prepareMesh(m, {}, &r);
  EXPECT_FALSE(r.flipped);
  EXPECT_EQ(out.triangles[0], glm::uvec3(0, 2, 1));
}

TEST(PrepareMesh, NonFiniteThrows) {
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, INFINITY, 0}};
  m.triangles = {{0, 1, 2}};
  EXPECT_THROW(prepareMesh(m), Error);
}

TriangleMesh gridTorus(int nu, int nv) {
  return procedural::makeTorus(2.0f, 0.5f, nu, nv);
}

TEST(PrepareMesh, PredecimatesToFaceCount) {
  const TriangleMesh torus = gridTorus(64, 32);  // 4096 faces
  PrepareOptions o;
  o.predecimateFaces = 500;
  PrepareReport r;
  const TriangleMesh out = prepareMesh(torus, o, &r);
  EXPECT_TRUE(r.decimated) << r.note;
  EXPECT_LE(out.triangles.size(), 520u);
  EXPECT_GE(out.triangles.size(), 400u);
  EXPECT_FALSE(r.flipped);
  EXPECT_GT(signedVolume(out), 0.0);
}

TEST(PrepareMesh, PredecimationSurvivesNonManifoldInput) {
  TriangleMesh torus = gridTorus(32, 16);
  // A fin on an edge (a third face on it) makes the input non-manifold.
  const uint32_t n = static_cast<uint32_t>(torus.positions.size());
  torus.positions.push_back({0, 0, 5});
  torus.triangles.push_back({torus.triangles[0][0], torus.triangles[0][1], n});
  PrepareOptions o;
  o.predecimateFaces = 200;
  PrepareReport r;
  const TriangleMesh out = prepareMesh(torus, o, &r);
  EXPECT_GT(out.triangles.size(), 0u);
  EXPECT_LE(out.triangles.size(), torus.triangles.size());
}

}  // namespace
}  // namespace spheremesh
