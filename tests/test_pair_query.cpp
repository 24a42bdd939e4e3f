// Pair queries against oracles. Primitive pairs: the signed distance of two convex bodies is
// -min over unit n of h_A(n) + h_B(-n) with the exact support functions (max over corner
// spheres); the oracle samples 6000 directions and refines the best by shrinking random steps,
// independent of the closed-form candidates under test. For separated pairs a second oracle
// samples B's interpolated spheres against A's exact signed distance (an upper bound of the
// gap). Shapes: brute force over every primitive pair, and for spheres the exact point distance.

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include "spheremesh/pair_query.h"

namespace spheremesh {
namespace {

double support(const Primitive& p, glm::dvec3 n) {
  double m = -INFINITY;
  for (const Sphere& s : cornerSpheres(p))
    m = std::max(m, glm::dot(glm::dvec3(s.center), n) + double(s.radius));
  return m;
}

double directionOracle(const Primitive& a, const Primitive& b, std::mt19937& rng) {
  auto F = [&](glm::dvec3 n) { return support(a, n) + support(b, -n); };
  const int count = 6000;
  std::vector<std::pair<double, glm::dvec3>> samples;
  for (int i = 0; i < count; ++i) {  // Fibonacci sphere
    double z = 1.0 - 2.0 * (i + 0.5) / count, r = std::sqrt(1 - z * z);
    double phi = i * 2.399963229728653;
    glm::dvec3 n(r * std::cos(phi), r * std::sin(phi), z);
    samples.push_back({F(n), n});
  }
  std::sort(samples.begin(), samples.end(),
            [](const auto& x, const auto& y) { return x.first < y.first; });
  std::normal_distribution<double> g(0.0, 1.0);
  double best = INFINITY;
  for (int start = 0; start < 6; ++start) {
    glm::dvec3 n = samples[start].second;
    double v = samples[start].first, step = 0.05;
    int fails = 0;
    while (step > 1e-9) {
      glm::dvec3 m = glm::normalize(n + step * glm::dvec3(g(rng), g(rng), g(rng)));
      double w = F(m);
      if (w < v) {
        v = w, n = m, fails = 0;
      } else if (++fails > 150) {
        step *= 0.5, fails = 0;
      }
    }
    best = std::min(best, v);
  }
  return -best;
}

// Smallest sdA(c_B(w)) - r_B(w) over a barycentric grid of B's element (an upper bound of the
// distance when apart: each term is the distance from A to one of B's spheres).
double sphereSamplingOracle(const Primitive& a, const Primitive& b) {
  const int n = 60;
  double best = INFINITY;
  auto c = cornerSpheres(b);
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= (c.size() == 3 ? n - i : (c.size() == 2 ? 0 : 0)); ++j) {
      if (c.size() == 1 && i > 0) break;
      double w1 = double(i) / n, w2 = double(j) / n, w0 = 1 - w1 - w2;
      glm::vec3 p;
      float r;
      if (c.size() == 1) {
        p = c[0].center, r = c[0].radius;
      } else if (c.size() == 2) {
        p = glm::vec3((1 - w1) * glm::dvec3(c[0].center) + w1 * glm::dvec3(c[1].center));
        r = float((1 - w1) * c[0].radius + w1 * c[1].radius);
      } else {
        p = glm::vec3(w0 * glm::dvec3(c[0].center) + w1 * glm::dvec3(c[1].center) +
                      w2 * glm::dvec3(c[2].center));
        r = float(w0 * c[0].radius + w1 * c[1].radius + w2 * c[2].radius);
      }
      best = std::min(best, double(signedDistance(a, p)) - r);
    }
  return best;
}

Primitive randomPrimitive(std::mt19937& rng, int corners, glm::vec3 offset) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), r(0.0f, 0.5f);
  Sphere s[3];
  for (Sphere& x : s) x = {offset + glm::vec3(u(rng), u(rng), u(rng)), r(rng)};
  if (corners == 1) return makeSphere(s[0]);
  if (corners == 2) return makeRoundCone(s[0], s[1]);
  return makeWedge(s[0], s[1], s[2]);
}

TEST(PairDistance, AllPairingsMatchDirectionOracle) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), len(0.0f, 3.0f);
  int overlapping = 0, apart = 0;
  double worst = 0.0;
  for (int ca = 1; ca <= 3; ++ca)
    for (int cb = 1; cb <= 3; ++cb)
      for (int k = 0; k < 40; ++k) {
        Primitive a = randomPrimitive(rng, ca, glm::vec3(0.0f));
        glm::vec3 off = len(rng) * glm::normalize(glm::vec3(u(rng), u(rng), u(rng)));
        Primitive b = randomPrimitive(rng, cb, off);
        PairDistance d = pairDistance(a, b);
        double want = directionOracle(a, b, rng);
        worst = std::max(worst, std::abs(d.distance - want));
        // -F(n) <= the true distance for every n, so ours can never be below the oracle's
        // (beyond rounding); the oracle's search may stop short on a ridge of F, so it may be
        // below ours by a little.
        ASSERT_GE(d.distance, want - 1e-5) << ca << cb << " " << k;
        ASSERT_LE(d.distance, want + 1e-4) << ca << cb << " " << k;
        EXPECT_NEAR(glm::length(d.normal), 1.0f, 1e-5f);
        EXPECT_NEAR(signedDistance(a, d.pointA), 0.0f, 1e-3f) << ca << cb << " " << k;
        EXPECT_NEAR(signedDistance(b, d.pointB), 0.0f, 1e-3f) << ca << cb << " " << k;
        EXPECT_LT(glm::length(d.pointB - d.pointA - d.distance * d.normal), 1e-3f);
        if (d.distance > 0.0f) {
          ++apart;
          double upper = sphereSamplingOracle(a, b);
          EXPECT_GE(upper, d.distance - 1e-5) << ca << cb << " " << k;
        } else {
          ++overlapping;
        }
      }
  EXPECT_GT(overlapping, 40);
  EXPECT_GT(apart, 60);
  RecordProperty("max_abs_error_vs_direction_oracle", std::to_string(worst));
}

TEST(PairDistance, KnownAnswers) {
  // Two spheres.
  PairDistance d = pairDistance(makeSphere({{0, 0, 0}, 1}), makeSphere({{3, 0, 0}, 0.5f}));
  EXPECT_NEAR(d.distance, 1.5f, 1e-6f);
  EXPECT_NEAR(d.normal.x, 1.0f, 1e-6f);
  // Crossed capsules (X in the xy plane, one above the other): gap 1 - 2 * 0.25.
  Primitive c1 = makeRoundCone({{-1, 0, 0}, 0.25f}, {{1, 0, 0}, 0.25f});
  Primitive c2 = makeRoundCone({{0, -1, 1}, 0.25f}, {{0, 1, 1}, 0.25f});
  d = pairDistance(c1, c2);
  EXPECT_NEAR(d.distance, 0.5f, 1e-6f);
  EXPECT_NEAR(d.normal.z, 1.0f, 1e-6f);
  EXPECT_LT(glm::length(d.pointA - glm::vec3(0, 0, 0.25f)), 1e-5f);
  // Parallel capsules overlapping by 0.1 along their length: depth 0.1 straight across.
  Primitive c3 = makeRoundCone({{-1, 0, 0.4f}, 0.25f}, {{1, 0, 0.4f}, 0.25f});
  d = pairDistance(c1, c3);
  EXPECT_NEAR(d.distance, -0.1f, 1e-6f);
  EXPECT_NEAR(d.normal.z, 1.0f, 1e-6f);
  // Two thin crossed plates (zero radius): depth is the translation distance, not 0.
  Primitive t1 = makeWedge({{-1, -1, 0}, 0}, {{1, -1, 0}, 0}, {{0, 1, 0}, 0});
  Primitive t2 = makeWedge({{0, 0, -1}, 0}, {{0, 0.5f, 1}, 0}, {{0, -0.5f, 1}, 0});
  d = pairDistance(t1, t2);
  EXPECT_LT(d.distance, -0.1f);
  // Concentric spheres: depth is the sum of radii.
  d = pairDistance(makeSphere({{1, 1, 1}, 0.5f}), makeSphere({{1, 1, 1}, 0.25f}));
  EXPECT_NEAR(d.distance, -0.75f, 1e-6f);
}

TEST(PrimitiveContacts, ParallelCapsulesGetSpreadPoints) {
  Primitive c1 = makeRoundCone({{-1, 0, 0}, 0.25f}, {{1, 0, 0}, 0.25f});
  Primitive c3 = makeRoundCone({{-1, 0, 0.45f}, 0.25f}, {{1, 0, 0.45f}, 0.25f});
  std::vector<Contact> out;
  size_t n = primitiveContacts(c1, c3, 0.0f, out);
  ASSERT_GE(n, 2u);
  float xmin = INFINITY, xmax = -INFINITY;
  for (const Contact& c : out) {
    EXPECT_NEAR(c.depth, 0.05f, 1e-5f);
    EXPECT_NEAR(c.normal.z, 1.0f, 1e-5f);
    xmin = std::min(xmin, c.pointA.x), xmax = std::max(xmax, c.pointA.x);
  }
  EXPECT_NEAR(xmin, -1.0f, 1e-5f);
  EXPECT_NEAR(xmax, 1.0f, 1e-5f);
  reduceContacts(out, 2);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_NEAR(std::abs(out[0].pointA.x - out[1].pointA.x), 2.0f, 1e-4f);
}

SphereMesh randomMesh(uint32_t seed, int sphereCount = 20) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), r(0.02f, 0.25f);
  SphereMesh mesh;
  for (int i = 0; i < sphereCount; ++i) mesh.spheres.push_back({{u(rng), u(rng), u(rng)}, r(rng)});
  for (uint32_t i = 0; i + 3 < mesh.spheres.size(); i += 3) {
    if (i % 2)
      mesh.segments.push_back({i, i + 1});
    else
      mesh.triangles.push_back({i, i + 1, i + 2});
  }
  return mesh;
}

// A world-space copy of primitive @p i of @p inst.
Primitive worldPrimitive(const ShapeInstance& inst, uint32_t i) {
  const Primitive& p = inst.shape->primitives()[i];
  auto c = transformCorners(p, inst.transform);
  if (p.cornerCount == 1) return makeSphere(c[0]);
  if (p.cornerCount == 2) return makeRoundCone(c[0], c[1]);
  return makeWedge(c[0], c[1], c[2]);
}

Transform randomTransform(std::mt19937& rng, float spread) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), s(0.5f, 2.0f);
  return {glm::normalize(glm::quat(u(rng), u(rng), u(rng), u(rng))),
          spread * glm::vec3(u(rng), u(rng), u(rng)), s(rng)};
}

TEST(ShapePair, DistanceOverlapAndContactsMatchBruteForce) {
  std::mt19937 rng(9);
  int overlapping = 0, apart = 0;
  for (int k = 0; k < 40; ++k) {
    Shape sa(randomMesh(100 + k)), sb(randomMesh(200 + k));
    ShapeInstance a{&sa, randomTransform(rng, 1.0f)}, b{&sb, randomTransform(rng, 3.0f)};
    std::vector<Primitive> wa, wb;
    for (uint32_t i = 0; i < sa.primitives().size(); ++i) wa.push_back(worldPrimitive(a, i));
    for (uint32_t j = 0; j < sb.primitives().size(); ++j) wb.push_back(worldPrimitive(b, j));
    float brute = INFINITY;
    const float margin = 0.05f;
    std::set<std::pair<uint32_t, uint32_t>> within;
    for (uint32_t i = 0; i < wa.size(); ++i)
      for (uint32_t j = 0; j < wb.size(); ++j) {
        float d = pairDistance(wa[i], wb[j]).distance;
        brute = std::min(brute, d);
        if (d < margin) within.insert({i, j});
      }
    auto got = distance(a, b);
    ASSERT_TRUE(got);
    EXPECT_NEAR(got->pair.distance, brute, 2e-4f) << k;
    EXPECT_EQ(overlaps(a, b), brute < 0.0f) << k;
    std::vector<Contact> cs;
    contacts(a, b, margin, cs);
    std::set<std::pair<uint32_t, uint32_t>> found;
    for (const Contact& c : cs) found.insert({c.primitiveA, c.primitiveB});
    // Pairs right at the margin may go either way after the frame change.
    for (auto p : within) {
      if (pairDistance(wa[p.first], wb[p.second]).distance < margin - 1e-4f) {
        EXPECT_TRUE(found.count(p)) << k;
      }
    }
    for (auto p : found)
      EXPECT_LT(pairDistance(wa[p.first], wb[p.second]).distance, margin + 1e-4f);
    // maxDistance below the answer: nothing.
    if (brute > 0.01f) {
      EXPECT_FALSE(distance(a, b, brute - 0.01f));
    }
    (brute < 0.0f ? overlapping : apart)++;
  }
  EXPECT_GT(overlapping, 5);
  EXPECT_GT(apart, 5);
}

TEST(ShapeQuery, SphereCapsuleAndTaperedCapsuleAgainstShape) {
  std::mt19937 rng(12);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), r(0.05f, 0.4f);
  Shape s(randomMesh(7, 30));
  for (int k = 0; k < 300; ++k) {
    ShapeInstance inst{&s, randomTransform(rng, 0.5f)};
    glm::vec3 c = inst.transform.translation + 2.0f * glm::vec3(u(rng), u(rng), u(rng));
    Primitive query;
    if (k % 3 == 0) {
      query = makeSphere({c, r(rng)});
    } else if (k % 3 == 1) {
      float rr = r(rng);
      query = makeRoundCone({c, rr}, {c + glm::vec3(u(rng), u(rng), u(rng)), rr});  // capsule
    } else {
      query = makeRoundCone({c, r(rng)}, {c + glm::vec3(u(rng), u(rng), u(rng)), r(rng)});
    }
    float brute = INFINITY;
    for (uint32_t i = 0; i < s.primitives().size(); ++i)
      brute = std::min(brute, pairDistance(worldPrimitive(inst, i), query).distance);
    auto got = distance(inst, query);
    ASSERT_TRUE(got);
    EXPECT_NEAR(got->pair.distance, brute, 2e-4f);
    if (std::abs(brute) > 1e-4f) {
      EXPECT_EQ(overlaps(inst, query), brute < 0.0f);
    }
    if (k % 3 == 0) {  // a sphere: the exact point distance to the union decides overlap
      float sd = signedDistance(inst, query.corners[0].center) - query.corners[0].radius;
      if (sd > 0.0f) {
        EXPECT_NEAR(got->pair.distance, sd, 2e-4f);
      }
      if (std::abs(sd) > 1e-4f) {
        EXPECT_EQ(overlaps(inst, query), sd < 0.0f);
      }
    }
    std::vector<Contact> cs;
    contacts(inst, query, 0.0f, cs);
    EXPECT_EQ(!cs.empty(), brute < 0.0f || std::abs(brute) < 1e-4f);
    for (const Contact& c : cs) EXPECT_GE(c.depth, -1e-4f);
  }
}

}  // namespace
}  // namespace spheremesh
