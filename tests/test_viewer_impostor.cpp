// Impostor placement (the quad must bound the sphere's projected silhouette under perspective
// and orthographic projection) and the ray-sphere hit the fragment shader computes.
#include <gtest/gtest.h>

#if __has_include(<spheremesh/viewer/impostor.h>)
#include <cmath>
#include <random>

#include <glm/ext/matrix_clip_space.hpp>
#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>
#include <glm/vector_relational.hpp>

#include "spheremesh/viewer/impostor.h"

using namespace spheremesh::viewer;

namespace {

// Projects view-space @p p to normalised device x, y.
glm::vec2 ndc(const glm::mat4& proj, glm::vec3 p) {
  glm::vec4 c = proj * glm::vec4(p, 1.0f);
  return glm::vec2(c) / c.w;
}

// True when @p q lies inside the convex quad (corner order of ImpostorQuad) drawn as a strip.
bool insideQuad(const std::array<glm::vec2, 4>& k, glm::vec2 q, float slack) {
  const glm::vec2 ring[4] = {k[0], k[1], k[3], k[2]};
  // Orientation from the quad itself: the point may lie on an edge (the silhouette touches it).
  glm::vec2 e0 = ring[1] - ring[0], e1 = ring[2] - ring[1];
  float sign = e0.x * e1.y - e0.y * e1.x > 0 ? 1.0f : -1.0f;
  for (int i = 0; i < 4; ++i) {
    glm::vec2 e = ring[(i + 1) % 4] - ring[i], d = q - ring[i];
    float cross = (e.x * d.y - e.y * d.x) / glm::length(e);
    if (cross * sign < -slack) return false;
  }
  return true;
}

}  // namespace

// Sample the silhouette (the tangent circle of the cone from the eye) of random off-axis
// spheres, some close and large, and check every silhouette point falls inside the quad.
TEST(ViewerImpostor, PerspectiveQuadBoundsSilhouetteOffAxis) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  glm::mat4 proj = glm::perspective(1.2f, 1.5f, 0.01f, 100.0f);
  for (int trial = 0; trial < 500; ++trial) {
    glm::vec3 c(4.0f * u(rng), 3.0f * u(rng), -2.0f - 6.0f * (u(rng) + 1.0f));
    float d = glm::length(c);
    float r = (0.05f + 0.9f * 0.5f * (u(rng) + 1.0f)) * (d - 0.05f);
    ImpostorQuad q = impostorQuad(c, r, false, 0.01f);
    ASSERT_TRUE(q.visible);
    glm::vec3 o = 0.5f * (q.corners[0] + q.corners[3]);
    glm::vec3 qu = 0.5f * (q.corners[1] - q.corners[0]), qv = 0.5f * (q.corners[2] - q.corners[0]);
    glm::vec3 qn = glm::normalize(glm::cross(qu, qv));
    // Tangent points: at angle asin(r/d) off the centre direction, all around.
    glm::vec3 w = c / d;
    glm::vec3 a = glm::normalize(glm::cross(w, glm::vec3(0.3f, 1.0f, 0.1f)));
    glm::vec3 b = glm::cross(w, a);
    float s = r / d, cs = std::sqrt(1.0f - s * s);
    for (int j = 0; j < 64; ++j) {
      float phi = 6.2831853f * j / 64.0f;
      glm::vec3 dir = cs * w + s * (std::cos(phi) * a + std::sin(phi) * b);
      glm::vec3 p = dir * (d * cs);  // tangent point on the sphere
      EXPECT_NEAR(glm::length(p - c), r, 1e-3f * d);
      // The eye ray to the tangent point crosses the quad's plane inside the quad (checked in
      // 3D: off-axis tangent points may lie behind the eye plane, where NDC means nothing).
      glm::vec3 dirP = glm::normalize(p);
      float t = glm::dot(o, qn) / glm::dot(dirP, qn);
      ASSERT_GT(t, 0.0f);
      glm::vec3 x = t * dirP - o;
      EXPECT_LE(std::abs(glm::dot(x, qu)) / glm::dot(qu, qu), 1.0f + 1e-4f) << trial << " " << phi;
      EXPECT_LE(std::abs(glm::dot(x, qv)) / glm::dot(qv, qv), 1.0f + 1e-4f) << trial << " " << phi;
      // And where the tangent point projects in front of the eye, its image is inside the
      // quad's image too.
      if (p.z < -0.01f && glm::all(glm::lessThan(glm::vec4(q.corners[0].z, q.corners[1].z,
                                                           q.corners[2].z, q.corners[3].z),
                                                 glm::vec4(-0.01f)))) {
        std::array<glm::vec2, 4> k;
        for (int i = 0; i < 4; ++i) k[i] = ndc(proj, q.corners[i]);
        EXPECT_TRUE(insideQuad(k, ndc(proj, p), 1e-3f)) << "trial " << trial << " phi " << phi;
      }
    }
    // The quad lies in front of the sphere along every ray through it (depth_greater).
    for (const glm::vec3& corner : q.corners) EXPECT_LE(glm::length(corner), d + 1e-4f);
    EXPECT_LE(glm::dot(q.corners[0], w), d - r + 1e-4f);
  }
}

// The radius-sized quad would cut off an off-axis sphere's image under perspective.
TEST(ViewerImpostor, RadiusSizedQuadIsNotEnoughUnderPerspective) {
  glm::vec3 c(3.0f, 0.0f, -3.0f);
  float r = 1.5f, d = glm::length(c);
  ImpostorQuad q = impostorQuad(c, r, false, 0.01f);
  float half = glm::length(q.corners[1] - q.corners[0]) * 0.5f;
  float atCentre = half * d / (d - r);  // size scaled to the centre's plane
  EXPECT_GT(atCentre, r * 1.05f);
}

TEST(ViewerImpostor, OrthographicQuadIsRadiusSizedAtTheFront) {
  ImpostorQuad q = impostorQuad(glm::vec3(1.0f, 2.0f, -5.0f), 0.5f, true, 0.1f);
  ASSERT_TRUE(q.visible);
  EXPECT_FLOAT_EQ(q.corners[0].x, 0.5f);
  EXPECT_FLOAT_EQ(q.corners[3].y, 2.5f);
  EXPECT_FLOAT_EQ(q.corners[0].z, -4.5f);
  // Clamped to the near plane when the front is nearer.
  EXPECT_FLOAT_EQ(impostorQuad(glm::vec3(0, 0, -0.3f), 0.5f, true, 0.1f).corners[0].z, -0.1f);
}

TEST(ViewerImpostor, EyeInsideSphereDrawsNothing) {
  EXPECT_FALSE(impostorQuad(glm::vec3(0.1f, 0, -0.2f), 1.0f, false, 0.01f).visible);
}

TEST(ViewerImpostor, RaySphereHitsMissesAndStartsInside) {
  glm::vec3 c(0, 0, -5);
  auto t = raySphere(glm::vec3(0), glm::vec3(0, 0, -1), c, 1.0f);
  ASSERT_TRUE(t);
  EXPECT_FLOAT_EQ(*t, 4.0f);
  EXPECT_FALSE(raySphere(glm::vec3(0), glm::vec3(0, 1, 0), c, 1.0f));
  // Grazing: tangent ray touches once.
  auto g = raySphere(glm::vec3(1, 0, 0), glm::vec3(0, 0, -1), c, 1.0f);
  ASSERT_TRUE(g);
  EXPECT_NEAR(*g, 5.0f, 1e-3f);
  // From inside: the exit.
  auto in = raySphere(c, glm::vec3(0, 0, -1), c, 1.0f);
  ASSERT_TRUE(in);
  EXPECT_FLOAT_EQ(*in, 1.0f);
  // Past tMin (the near plane cutting the sphere): the far side.
  auto far = raySphere(glm::vec3(0), glm::vec3(0, 0, -1), c, 1.0f, 4.5f);
  ASSERT_TRUE(far);
  EXPECT_FLOAT_EQ(*far, 6.0f);
}
#else
TEST(ViewerImpostor, Skipped) {
  GTEST_SKIP() << "viewer not built (no OpenGL/GLFW/ImGui)";
}
#endif
