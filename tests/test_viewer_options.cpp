// The shared camera/output options (view_options.h) and the per-vertex distances the viewer
// colours a target mesh by (mesh_distance.h): both GL-free.
#include <gtest/gtest.h>

#if __has_include(<spheremesh/viewer/view_options.h>)
#include <cmath>
#include <string>
#include <vector>

#include "spheremesh/shape.h"
#include "spheremesh/viewer/mesh_distance.h"
#include "spheremesh/viewer/view_options.h"

using namespace spheremesh;
using namespace spheremesh::viewer;

namespace {

// Runs parseViewOption over @p args the way a program's loop does; returns the arguments it
// did not take.
std::vector<std::string> parseAll(ViewOptions& o, std::vector<std::string> args) {
  std::vector<char*> argv = {const_cast<char*>("prog")};
  for (std::string& a : args) argv.push_back(a.data());
  std::vector<std::string> rest;
  for (int i = 1; i < int(argv.size()); ++i)
    if (!parseViewOption(o, int(argv.size()), argv.data(), i)) rest.push_back(argv[i]);
  return rest;
}

}  // namespace

TEST(ViewerOptions, ParsesEveryOptionAndLeavesOthers) {
  ViewOptions o;
  auto rest = parseAll(o, {"model.ply", "--yaw", "45", "--pitch", "-10", "--zoom", "0.5", "--width",
                           "320", "--height", "200", "--supersample", "2", "--ortho", "--headless",
                           "--screenshot", "out.png"});
  EXPECT_EQ(rest, (std::vector<std::string>{"model.ply", "--ortho"}));
  EXPECT_FLOAT_EQ(o.yaw, 45.0f);
  EXPECT_FLOAT_EQ(o.pitch, -10.0f);
  EXPECT_FLOAT_EQ(o.zoom, 0.5f);
  EXPECT_EQ(o.width, 320);
  EXPECT_EQ(o.height, 200);
  EXPECT_EQ(o.supersample, 2);
  EXPECT_TRUE(o.headless);
  EXPECT_EQ(o.screenshot, "out.png");
  EXPECT_NO_THROW(checkViewOptions(o));
}

TEST(ViewerOptions, RefusesBadValuesWithTheFlagNamed) {
  for (auto args : std::vector<std::vector<std::string>>{{"--width", "12px"},
                                                         {"--width", "8"},
                                                         {"--pitch", "91"},
                                                         {"--zoom", "nan"},
                                                         {"--supersample", "5"},
                                                         {"--yaw"}}) {
    ViewOptions o;
    try {
      parseAll(o, args);
      ADD_FAILURE() << args[0] << " accepted";
    } catch (const OptionError& e) {
      EXPECT_NE(std::string(e.what()).find(args[0]), std::string::npos) << e.what();
    }
  }
}

TEST(ViewerOptions, SupersampleCanBeLeftOutAndScreenshotNeedsHeadless) {
  ViewOptions o;
  o.maxSupersample = 1;  // a program that does not offer it sees it as not its option
  EXPECT_EQ(parseAll(o, {"--supersample", "2"}).front(), "--supersample");
  ViewOptions s;
  parseAll(s, {"--screenshot", "x.png"});
  EXPECT_THROW(checkViewOptions(s), OptionError);
}

TEST(ViewerOptions, FrameLooksAlongYawAndPitchAndZooms) {
  ViewOptions o;
  o.yaw = 90.0f;
  o.pitch = 0.0f;
  o.zoom = 0.5f;
  Camera a, b;
  Bounds box{glm::vec3(-1.0f), glm::vec3(1.0f)};
  o.frame(a, box, 1.5f);
  b.fit(box, 1.5f);
  EXPECT_NEAR(a.distance, 0.5f * b.distance, 1e-5f);
  // Yaw 90 degrees about +Y: the eye sits on +X of the target.
  glm::vec3 toEye = glm::normalize(a.eye() - a.target);
  EXPECT_NEAR(toEye.x, 1.0f, 1e-5f);
}

TEST(ViewerMeshDistance, IsTheExactUnsignedDistanceToTheSolid) {
  SphereMesh m;
  m.spheres = {{{0, 0, 0}, 1.0f}, {{4, 0, 0}, 0.5f}};
  m.segments = {{0, 1}};
  TriangleMesh mesh;
  // Outside the big sphere, inside it, above the middle of the cone, beyond the small end.
  mesh.positions = {{-3, 0, 0}, {-0.25f, 0, 0}, {2, 3, 0}, {5, 0, 0}};
  mesh.triangles = {{0, 1, 2}, {1, 3, 2}};
  std::vector<float> d = vertexDistances(mesh, m);
  ASSERT_EQ(d.size(), 4u);
  EXPECT_NEAR(d[0], 2.0f, 1e-5f);
  EXPECT_NEAR(d[1], 0.75f, 1e-5f);  // inside: as far off as outside
  EXPECT_NEAR(d[3], 0.5f, 1e-5f);
  // Everywhere, the runtime's exact query (the cone's flank included), not a sampled stand-in.
  Shape shape(m);
  for (size_t i = 0; i < d.size(); ++i)
    EXPECT_FLOAT_EQ(d[i], std::abs(shape.signedDistance(mesh.positions[i]))) << i;
  EXPECT_GT(d[2], 0.0f);
}

#else
TEST(ViewerOptions, Skipped) {
  GTEST_SKIP() << "viewer core not built (no GUI parts)";
}
#endif
