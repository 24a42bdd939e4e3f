// Orbit camera: matrices agree with rays through pixels, fit frames the sphere, orbit keeps
// the distance, pan follows the cursor, picking returns the nearest sphere.
#include <gtest/gtest.h>

#if __has_include(<spheremesh/viewer/camera.h>)
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include "spheremesh/viewer/camera.h"
#include "spheremesh/viewer/picking.h"

using namespace spheremesh;
using namespace spheremesh::viewer;

namespace {

// Window pixel (y down) of world point @p p.
glm::vec2 project(const Camera& cam, const Viewport& vp, glm::vec3 p) {
  glm::vec4 c = cam.projection(vp.aspect()) * cam.view() * glm::vec4(p, 1.0f);
  glm::vec2 n = glm::vec2(c) / c.w;
  return {(n.x + 1.0f) * 0.5f * vp.width, (1.0f - n.y) * 0.5f * vp.height};
}

Camera tilted(bool ortho) {
  Camera cam;
  cam.orientation =
      glm::angleAxis(0.7f, glm::vec3(0, 1, 0)) * glm::angleAxis(-0.4f, glm::vec3(1, 0, 0));
  cam.orthographic = ortho;
  cam.fit(glm::vec3(1, 2, 3), 2.0f, 1.6f);
  return cam;
}

}  // namespace

class ViewerCamera : public ::testing::TestWithParam<bool> {};

TEST_P(ViewerCamera, RayThroughPixelPassesThroughProjectedPoint) {
  Camera cam = tilted(GetParam());
  Viewport vp{800, 500};
  for (glm::vec3 p : {glm::vec3(1, 2, 3), glm::vec3(2.2f, 1.1f, 3.5f), glm::vec3(0, 3, 2)}) {
    Ray ray = cam.rayThroughPixel(project(cam, vp, p), vp);
    glm::vec3 toP = p - ray.origin;
    float along = glm::dot(toP, ray.direction);
    EXPECT_GT(along, 0.0f);
    EXPECT_LT(glm::length(toP - along * ray.direction), 1e-3f);
  }
}

TEST_P(ViewerCamera, FitKeepsTheSphereInsideTheViewAndDepthRange) {
  Camera cam = tilted(GetParam());
  Viewport vp{800, 500};
  glm::vec3 c(1, 2, 3);
  glm::vec3 right = cam.orientation * glm::vec3(1, 0, 0), up = cam.orientation * glm::vec3(0, 1, 0);
  for (glm::vec3 e : {right, -right, up, -up}) {
    glm::vec2 px = project(cam, vp, c + 2.0f * e);
    EXPECT_GE(px.x, 0.0f);
    EXPECT_LE(px.x, float(vp.width));
    EXPECT_GE(px.y, 0.0f);
    EXPECT_LE(px.y, float(vp.height));
  }
  float depthToCentre = glm::length(c - cam.eye());
  EXPECT_LT(cam.nearPlane(), depthToCentre - 2.0f);
  EXPECT_GT(cam.farPlane(), depthToCentre + 2.0f);
}

TEST_P(ViewerCamera, OrbitKeepsDistanceAndTarget) {
  Camera cam = tilted(GetParam());
  Viewport vp{800, 500};
  glm::vec3 target = cam.target;
  float before = glm::length(cam.eye() - target);
  cam.orbit({400, 250}, {520, 300}, vp);
  EXPECT_NEAR(glm::length(cam.eye() - target), before, 1e-3f * before);
  EXPECT_EQ(cam.target, target);
  EXPECT_NEAR(glm::length(cam.orientation), 1.0f, 1e-5f);
}

TEST_P(ViewerCamera, PanMovesTheTargetWithTheCursor) {
  Camera cam = tilted(GetParam());
  Viewport vp{800, 500};
  glm::vec2 before = project(cam, vp, glm::vec3(1, 2, 3));
  cam.pan({40, -25}, vp);
  glm::vec2 after = project(cam, vp, glm::vec3(1, 2, 3));
  EXPECT_NEAR(after.x - before.x, 40.0f, 0.5f);
  EXPECT_NEAR(after.y - before.y, -25.0f, 0.5f);
}

INSTANTIATE_TEST_SUITE_P(Projections, ViewerCamera, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "Ortho" : "Perspective"; });

TEST(ViewerPicking, NearestSphereWinsAndMissesGiveNothing) {
  std::vector<Sphere> s = {{{0, 0, -10}, 1.0f}, {{0, 0, -5}, 0.5f}, {{3, 0, -5}, 0.5f}};
  Ray ray{{0, 0, 0}, {0, 0, -1}};
  auto hit = pickSphere(s, ray);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->index, 1u);
  EXPECT_FLOAT_EQ(hit->distance, 4.5f);
  EXPECT_FALSE(pickSphere(s, Ray{{0, 0, 0}, {0, 1, 0}}));
  // A sphere around the origin is skipped (the renderer draws nothing for it).
  s.push_back({{0, 0, 0}, 2.0f});
  EXPECT_EQ(pickSphere(s, ray)->index, 1u);
}

TEST(ViewerPicking, PixelUnderProjectedCentrePicksThatSphere) {
  Camera cam = tilted(false);
  Viewport vp{640, 480};
  std::vector<Sphere> s = {{{1, 2, 3}, 0.3f}, {{2, 2, 3}, 0.3f}, {{1, 3, 3}, 0.3f}};
  for (uint32_t i = 0; i < s.size(); ++i) {
    auto hit = pickSphere(s, cam.rayThroughPixel(project(cam, vp, s[i].center), vp));
    ASSERT_TRUE(hit);
    EXPECT_EQ(hit->index, i);
  }
}
#else
TEST(ViewerCamera, Skipped) {
  GTEST_SKIP() << "viewer not built (no OpenGL/GLFW/ImGui)";
}
#endif
