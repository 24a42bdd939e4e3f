// Validation and canonical form of the sphere-mesh type.
#include "spheremesh/sphere_mesh.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "spheremesh/error.h"

namespace spheremesh {
namespace {

SphereMesh fourSpheres() {
  SphereMesh m;
  for (int i = 0; i < 4; ++i) m.spheres.push_back({glm::vec3(float(i), 0, 0), 0.5f});
  return m;
}

TEST(Validate, EmptyMeshIsValid) {
  EXPECT_FALSE(validate(SphereMesh{}).has_value());
}

TEST(Validate, ValidMeshHasNoIssue) {
  SphereMesh m = fourSpheres();
  m.segments = {{0, 1}, {2, 3}};
  m.triangles = {{0, 1, 2}};
  EXPECT_FALSE(validate(m).has_value());
}

TEST(Validate, NamesNaNCenter) {
  SphereMesh m = fourSpheres();
  m.spheres[2].center.y = std::numeric_limits<float>::quiet_NaN();
  auto issue = validate(m);
  ASSERT_TRUE(issue);
  EXPECT_EQ(issue->kind, ValidationIssue::Kind::NonFiniteCenter);
  EXPECT_NE(issue->message.find("sphere 2"), std::string::npos) << issue->message;
}

TEST(Validate, NamesInfiniteRadius) {
  SphereMesh m = fourSpheres();
  m.spheres[1].radius = INFINITY;
  auto issue = validate(m);
  ASSERT_TRUE(issue);
  EXPECT_EQ(issue->kind, ValidationIssue::Kind::NonFiniteRadius);
}

TEST(Validate, NamesNegativeRadius) {
  SphereMesh m = fourSpheres();
  m.spheres[3].radius = -0.1f;
  auto issue = validate(m);
  ASSERT_TRUE(issue);
  EXPECT_EQ(issue->kind, ValidationIssue::Kind::NegativeRadius);
  EXPECT_NE(issue->message.find("sphere 3"), std::string::npos);
}

TEST(Validate, ZeroRadiusIsValid) {
  SphereMesh m = fourSpheres();
  m.spheres[0].radius = 0.0f;
  EXPECT_FALSE(validate(m));
}

TEST(Validate, NamesSegmentIndexOutOfRange) {
  SphereMesh m = fourSpheres();
  m.segments = {{0, 1}, {1, 4}};
  auto issue = validate(m);
  ASSERT_TRUE(issue);
  EXPECT_EQ(issue->kind, ValidationIssue::Kind::IndexOutOfRange);
  EXPECT_NE(issue->message.find("segment 1"), std::string::npos) << issue->message;
  EXPECT_NE(issue->message.find("index 4"), std::string::npos) << issue->message;
}

TEST(Validate, NamesTriangleIndexOutOfRange) {
  SphereMesh m = fourSpheres();
  m.triangles = {{0, 1, 99}};
  auto issue = validate(m);
  ASSERT_TRUE(issue);
  EXPECT_EQ(issue->kind, ValidationIssue::Kind::IndexOutOfRange);
}

TEST(Validate, NamesSegmentRepeatingSphere) {
  SphereMesh m = fourSpheres();
  m.segments = {{2, 2}};
  auto issue = validate(m);
  ASSERT_TRUE(issue);
  EXPECT_EQ(issue->kind, ValidationIssue::Kind::RepeatedSphere);
}

TEST(Validate, NamesTriangleRepeatingSphere) {
  SphereMesh m = fourSpheres();
  m.triangles = {{0, 1, 0}};
  auto issue = validate(m);
  ASSERT_TRUE(issue);
  EXPECT_EQ(issue->kind, ValidationIssue::Kind::RepeatedSphere);
}

TEST(Validate, NamesDuplicateSegmentInEitherOrder) {
  SphereMesh m = fourSpheres();
  m.segments = {{0, 1}, {1, 0}};
  auto issue = validate(m);
  ASSERT_TRUE(issue);
  EXPECT_EQ(issue->kind, ValidationIssue::Kind::DuplicateElement);
  EXPECT_NE(issue->message.find("segment 1"), std::string::npos);
}

TEST(Validate, NamesDuplicateTriangleInAnyOrder) {
  SphereMesh m = fourSpheres();
  m.triangles = {{0, 1, 2}, {2, 1, 0}};
  auto issue = validate(m);
  ASSERT_TRUE(issue);
  EXPECT_EQ(issue->kind, ValidationIssue::Kind::DuplicateElement);
}

TEST(Validate, OrOrThrowPrefixesContext) {
  SphereMesh m = fourSpheres();
  m.spheres[0].radius = -1;
  try {
    validateOrThrow(m, "x.sphere-mesh");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("x.sphere-mesh: sphere 0", 0), 0u) << e.what();
  }
}

TEST(Canonicalize, DropsSegmentThatIsTriangleSide) {
  SphereMesh m = fourSpheres();
  m.triangles = {{0, 1, 2}};
  m.segments = {{1, 0}, {2, 3}, {2, 1}};
  SphereMesh c = canonicalize(m);
  ASSERT_EQ(c.segments.size(), 1u);
  EXPECT_EQ(c.segments[0].a, 2u);
  EXPECT_EQ(c.segments[0].b, 3u);
  EXPECT_EQ(c.triangles.size(), 1u);
  EXPECT_FALSE(validate(c));
}

TEST(Canonicalize, RemovesDuplicatesAndKeepsOrientation) {
  SphereMesh m = fourSpheres();
  m.triangles = {{2, 0, 1}, {0, 2, 1}, {1, 2, 0}};
  m.segments = {{3, 2}, {2, 3}};
  SphereMesh c = canonicalize(m);
  ASSERT_EQ(c.triangles.size(), 1u);
  // (2, 0, 1) rotated smallest-first keeps its cyclic order: (0, 1, 2).
  EXPECT_EQ(c.triangles[0].a, 0u);
  EXPECT_EQ(c.triangles[0].b, 1u);
  EXPECT_EQ(c.triangles[0].c, 2u);
  ASSERT_EQ(c.segments.size(), 1u);
}

TEST(Canonicalize, TriangleWithTwoCoincidentCornersBecomesSegmentWhicheverTwo) {
  for (Triangle t : {Triangle{1, 1, 3}, Triangle{1, 3, 1}, Triangle{3, 1, 1}}) {
    SphereMesh m = fourSpheres();
    m.triangles = {t};
    SphereMesh c = canonicalize(m);
    EXPECT_TRUE(c.triangles.empty());
    ASSERT_EQ(c.segments.size(), 1u);
    EXPECT_EQ(c.segments[0].a, 1u);
    EXPECT_EQ(c.segments[0].b, 3u);
  }
}

TEST(Canonicalize, DegenerateElementsLeaveIsolatedSpheresInPlace) {
  SphereMesh m = fourSpheres();
  m.segments = {{2, 2}};
  m.triangles = {{1, 1, 1}};
  SphereMesh c = canonicalize(m);
  EXPECT_EQ(c.spheres.size(), 4u);
  EXPECT_TRUE(c.segments.empty());
  EXPECT_TRUE(c.triangles.empty());
  EXPECT_EQ(countElements(c).isolated, 4u);
}

TEST(Canonicalize, ThrowsOnIndexOutOfRange) {
  SphereMesh m = fourSpheres();
  m.segments = {{0, 7}};
  EXPECT_THROW(canonicalize(m), Error);
}

TEST(Canonicalize, IsIdempotent) {
  SphereMesh m = fourSpheres();
  m.triangles = {{3, 1, 2}, {0, 1, 1}};
  m.segments = {{0, 3}, {3, 0}, {1, 2}};
  SphereMesh once = canonicalize(m), twice = canonicalize(once);
  ASSERT_EQ(once.segments.size(), twice.segments.size());
  ASSERT_EQ(once.triangles.size(), twice.triangles.size());
  for (size_t i = 0; i < once.segments.size(); ++i) {
    EXPECT_EQ(once.segments[i].a, twice.segments[i].a);
    EXPECT_EQ(once.segments[i].b, twice.segments[i].b);
  }
}

TEST(Bounds, CoverCentresPlusRadii) {
  SphereMesh m = fourSpheres();
  m.spheres[3].radius = 2.0f;
  Bounds b = solidBounds(m);
  EXPECT_FLOAT_EQ(b.min.x, -0.5f);
  EXPECT_FLOAT_EQ(b.max.x, 5.0f);
  EXPECT_FLOAT_EQ(b.min.y, -2.0f);
}

}  // namespace
}  // namespace spheremesh
