// The editor's document: counts after each operation, the collapse against collapseSpheres()
// with the summed quadrics, the automatic collapse against a brute-force cheapest pair, and
// undo/redo restoring bit for bit after seeded random sequences of operations.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <random>

#include <glm/geometric.hpp>

#include "spheremesh/builder.h"
#include "spheremesh/collapse.h"
#include "spheremesh/editor/document.h"
#include "spheremesh/editor/fit.h"
#include "spheremesh/sphere_mesh_io.h"

using namespace spheremesh;
using namespace spheremesh::editor;

namespace {

// A closed ellipsoid (UV sphere scaled by @p radii), outward triangles.
TriangleMesh ellipsoid(glm::vec3 radii, int rings = 12, int sectors = 20) {
  TriangleMesh m;
  m.positions.push_back({0, 0, radii.z});
  for (int i = 1; i < rings; ++i) {
    const float th = float(M_PI) * float(i) / float(rings);
    for (int j = 0; j < sectors; ++j) {
      const float ph = 2.0f * float(M_PI) * float(j) / float(sectors);
      m.positions.push_back({radii.x * std::sin(th) * std::cos(ph),
                             radii.y * std::sin(th) * std::sin(ph), radii.z * std::cos(th)});
    }
  }
  m.positions.push_back({0, 0, -radii.z});
  const uint32_t south = uint32_t(m.positions.size() - 1);
  auto at = [&](int ring, int j) { return uint32_t(1 + (ring - 1) * sectors + (j % sectors)); };
  for (int j = 0; j < sectors; ++j) m.triangles.push_back({0, at(1, j), at(1, j + 1)});
  for (int i = 1; i < rings - 1; ++i)
    for (int j = 0; j < sectors; ++j) {
      m.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  for (int j = 0; j < sectors; ++j)
    m.triangles.push_back({south, at(rings - 1, j + 1), at(rings - 1, j)});
  return m;
}

std::shared_ptr<const FitTarget> target() {
  static auto t = std::make_shared<const FitTarget>(ellipsoid({2.0f, 0.7f, 0.5f}));
  return t;
}

SphereMesh built(size_t spheres) {
  BuildSettings s;
  s.targetSpheres = spheres;
  return buildSphereMesh(target()->mesh(), s).mesh;
}

// Bitwise equality of two sphere-meshes (floats compared by bits, so -0 != 0 and NaN == NaN).
bool sameBits(const SphereMesh& a, const SphereMesh& b) {
  if (a.spheres.size() != b.spheres.size() || a.segments.size() != b.segments.size() ||
      a.triangles.size() != b.triangles.size())
    return false;
  if (std::memcmp(a.spheres.data(), b.spheres.data(), a.spheres.size() * sizeof(Sphere)))
    return false;
  for (size_t i = 0; i < a.segments.size(); ++i)
    if (a.segments[i].a != b.segments[i].a || a.segments[i].b != b.segments[i].b) return false;
  for (size_t i = 0; i < a.triangles.size(); ++i)
    if (a.triangles[i].a != b.triangles[i].a || a.triangles[i].b != b.triangles[i].b ||
        a.triangles[i].c != b.triangles[i].c)
      return false;
  return true;
}

// Four spheres: triangle (0, 1, 2), segment (2, 3).
SphereMesh small() {
  SphereMesh m;
  m.spheres = {{{0, 0, 0}, 0.3f}, {{1, 0, 0}, 0.2f}, {{0, 1, 0}, 0.25f}, {{0, 2, 0}, 0.1f}};
  m.triangles = {{0, 1, 2}};
  m.segments = {{2, 3}};
  return m;
}

void sel(Document& d, std::initializer_list<uint32_t> ids) {
  std::vector<uint32_t> v(ids);
  d.select(v);
}

}  // namespace

TEST(EditorDocument, CountsAfterEachOperation) {
  Document d(small());
  d.setTarget(target());
  auto counts = [&] { return countElements(d.mesh()); };
  sel(d, {3});
  d.duplicate({0, 0.5f, 0});
  EXPECT_EQ(counts().spheres, 5u);
  EXPECT_EQ(counts().segments, 2u);
  EXPECT_EQ(d.selection(), std::vector<uint32_t>{4});
  sel(d, {0, 1});
  d.addTriangle({0, -1, 0});
  EXPECT_EQ(counts().spheres, 6u);
  EXPECT_EQ(counts().triangles, 2u);
  EXPECT_EQ(d.mesh().spheres[5].radius, 0.25f);  // mean of 0.3 and 0.2
  EXPECT_EQ(d.mesh().spheres[5].center, glm::vec3(0.5f, -1.0f, 0.0f));
  sel(d, {3, 4});
  d.disconnect();
  EXPECT_EQ(counts().segments, 1u);
  EXPECT_EQ(counts().isolated, 1u);
  d.connect();
  EXPECT_EQ(counts().segments, 2u);
  EXPECT_THROW(d.connect(), EditError);  // already joined
  sel(d, {1, 2, 3});
  d.connect();
  EXPECT_EQ(counts().triangles, 3u);
  EXPECT_EQ(counts().segments, 1u);  // (2, 3) is now a side of (1, 2, 3)
  sel(d, {5});
  d.deleteSelected();
  EXPECT_EQ(counts().spheres, 5u);
  EXPECT_EQ(counts().triangles, 2u);
  EXPECT_TRUE(d.selection().empty());
  sel(d, {3, 4});
  d.collapse();
  EXPECT_EQ(counts().spheres, 4u);
  EXPECT_EQ(d.selection(), std::vector<uint32_t>{3});
}

TEST(EditorDocument, MoveAndRadius) {
  Document d(small());
  sel(d, {0, 2});
  d.translate({1, 2, 3});
  EXPECT_EQ(d.mesh().spheres[0].center, glm::vec3(1, 2, 3));
  EXPECT_EQ(d.mesh().spheres[2].center, glm::vec3(1, 3, 3));
  d.scaleRadius(2.0f);
  EXPECT_EQ(d.mesh().spheres[0].radius, 0.6f);
  d.addRadius(-1.0f);
  EXPECT_EQ(d.mesh().spheres[0].radius, 0.0f);  // clamped
  d.setRadius(0.4f);
  EXPECT_EQ(d.mesh().spheres[2].radius, 0.4f);
  EXPECT_THROW(d.setRadius(-1.0f), EditError);
  EXPECT_THROW(d.moveTo({0, 0, 0}), EditError);  // two selected
  sel(d, {1});
  d.moveTo({5, 5, 5});
  EXPECT_EQ(d.mesh().spheres[1].center, glm::vec3(5, 5, 5));
}

TEST(EditorDocument, FailedOperationChangesNothing) {
  Document d(small());
  sel(d, {1});
  const uint64_t rev = d.revision();
  EXPECT_THROW(d.collapse(), EditError);
  EXPECT_THROW(d.addTriangle(), EditError);
  EXPECT_THROW(d.disconnect(), EditError);
  EXPECT_THROW(d.autoCollapse(3), EditError);  // no target
  d.clearSelection();
  EXPECT_THROW(d.translate({1, 0, 0}), EditError);
  EXPECT_THROW(d.deleteSelected(), EditError);
  EXPECT_THROW(d.select(std::vector<uint32_t>{9}), EditError);
  EXPECT_EQ(d.revision(), rev);
  EXPECT_FALSE(d.canUndo());
  EXPECT_TRUE(sameBits(d.mesh(), canonicalize(small())));
}

TEST(EditorDocument, CollapseEqualsCollapseSpheresWithSummedQuadrics) {
  const SphereMesh m = built(24);
  Document d(m);
  d.setTarget(target());
  ASSERT_FALSE(m.triangles.empty());
  std::vector<Segment> pairs{{m.triangles.front().a, m.triangles.front().b},
                             {m.triangles.back().c, m.triangles.back().a}};
  if (!m.segments.empty()) pairs.push_back(m.segments.back());
  for (const Segment& s : pairs) {
    Document e = d;
    e.select(std::vector<uint32_t>{s.b, s.a});  // order of selection must not matter
    e.collapse();
    const std::vector<Sqem> q = sphereQuadrics(*target(), m);
    const uint32_t lo = std::min(s.a, s.b), hi = std::max(s.a, s.b);
    const SqemMinimum fit = fitCollapse(*target(), m.spheres[lo], q[lo], m.spheres[hi], q[hi]);
    const SphereMesh want = collapseSpheres(m, lo, hi, {glm::vec3(fit.center), float(fit.radius)});
    EXPECT_TRUE(sameBits(e.mesh(), want));
    EXPECT_EQ(e.selection(), std::vector<uint32_t>{lo});
  }
}

TEST(EditorDocument, QuadricsPartitionTheTarget) {
  const SphereMesh m = built(16);
  const std::vector<Sqem> q = sphereQuadrics(*target(), m);
  double sum = 0.0;
  for (const Sqem& s : q) sum += s.weight();
  EXPECT_NEAR(sum, target()->area(), 1e-9 * target()->area());
}

TEST(EditorDocument, RadiusBoundKeepsMergedSphereInside) {
  const SphereMesh m = built(24);
  const std::vector<Sqem> q = sphereQuadrics(*target(), m);
  std::vector<Segment> pairs = m.segments;
  for (const Triangle& t : m.triangles) pairs.push_back({t.a, t.b});
  for (const Segment& s : pairs) {
    const SqemMinimum fit = fitCollapse(*target(), m.spheres[s.a], q[s.a], m.spheres[s.b], q[s.b]);
    EXPECT_LE(fit.radius, target()->insideRadius(fit.center) * (1 + 1e-6) + 1e-6);
  }
}

// One automatic step merges the pair of least fitted cost among element-joined and nearby
// pairs (brute force over all pairs here).
TEST(EditorDocument, AutoOneEqualsCheapestCollapse) {
  const SphereMesh m = built(30);
  const std::vector<Sqem> q = sphereQuadrics(*target(), m);
  const FitSettings fs;
  const double reach = fs.eps * target()->diagonal();
  auto joined = [&](uint32_t a, uint32_t b) {
    for (const Segment& s : m.segments)
      if ((s.a == a && s.b == b) || (s.a == b && s.b == a)) return true;
    for (const Triangle& t : m.triangles) {
      int hits = (t.a == a || t.b == a || t.c == a) + (t.a == b || t.b == b || t.c == b);
      if (hits == 2) return true;
    }
    return glm::length(glm::dvec3(m.spheres[a].center) - glm::dvec3(m.spheres[b].center)) < reach;
  };
  double best = std::numeric_limits<double>::infinity();
  SphereMesh want;
  for (uint32_t a = 0; a < m.spheres.size(); ++a)
    for (uint32_t b = a + 1; b < m.spheres.size(); ++b) {
      if (!joined(a, b)) continue;
      const SqemMinimum f = fitCollapse(*target(), m.spheres[a], q[a], m.spheres[b], q[b], fs);
      if (f.error < best) {
        best = f.error;
        want = collapseSpheres(m, a, b, {glm::vec3(f.center), float(f.radius)});
      }
    }
  const AutoCollapseResult r = autoCollapse(*target(), m, 1, fs);
  EXPECT_EQ(r.collapses, 1u);
  EXPECT_TRUE(sameBits(r.mesh, want));
}

TEST(EditorDocument, AutoCollapseCountsDown) {
  Document d(built(40));
  d.setTarget(target());
  EXPECT_EQ(d.autoCollapse(10), 10u);
  EXPECT_EQ(d.mesh().spheres.size(), 30u);
  EXPECT_FALSE(validate(d.mesh()).has_value());
  EXPECT_TRUE(d.undo());
  EXPECT_EQ(d.mesh().spheres.size(), 40u);
  // Deterministic: the same request gives the same mesh.
  Document e(built(40));
  e.setTarget(target());
  e.autoCollapse(10);
  d.redo();
  EXPECT_TRUE(sameBits(d.mesh(), e.mesh()));
}

TEST(EditorDocument, CollapseWithoutTargetUsesMeanSphere) {
  Document d(small());
  sel(d, {0, 1});
  d.collapse();
  EXPECT_EQ(d.mesh().spheres[0].center, glm::vec3(0.5f, 0, 0));
  EXPECT_FLOAT_EQ(d.mesh().spheres[0].radius, 0.25f);
  EXPECT_EQ(countElements(d.mesh()).segments, 2u);  // (0,1,2) became (0,1): then (0,1),(1,2)
}

// The oracle: after any seeded random sequence of operations, undoing step by step restores
// every earlier state bit for bit (selection included), and redoing restores the later ones.
TEST(EditorDocument, RandomSequencesUndoAndRedoExactly) {
  for (uint32_t seed = 1; seed <= 6; ++seed) {
    std::mt19937 rng(seed);
    Document d(built(20));
    d.setTarget(target());
    std::vector<EditState> states{d.state()};
    for (int step = 0; step < 40; ++step) {
      const uint32_t n = uint32_t(d.mesh().spheres.size());
      std::vector<uint32_t> pick;
      const int k = 1 + int(rng() % 3);
      for (int i = 0; i < k && n > 0; ++i) pick.push_back(rng() % n);
      d.select(pick);
      const float x = float(int(rng() % 200) - 100) * 0.002f;
      const EditState before = d.state();
      try {
        switch (rng() % 10) {
          case 0:
            d.translate({x, -x, 0.5f * x});
            break;
          case 1:
            d.scaleRadius(1.0f + x);
            break;
          case 2:
            d.collapse();
            break;
          case 3:
            d.duplicate({x, x, 0});
            break;
          case 4:
            d.addTriangle({0, 0, x});
            break;
          case 5:
            if (n > 6) d.deleteSelected();
            break;
          case 6:
            d.connect();
            break;
          case 7:
            d.disconnect();
            break;
          case 8:
            if (n > 6) d.autoCollapse(1 + rng() % 3);
            break;
          case 9:
            d.addRadius(x);
            break;
        }
      } catch (const EditError&) {
        continue;  // not applicable to this selection: no step
      }
      if (d.undoDepth() == states.size()) {
        // Undo restores the selection the step was made with, so that is the state to expect.
        ASSERT_TRUE(sameBits(before.mesh, states.back().mesh));
        states.back() = before;
        states.push_back(d.state());
      }
      ASSERT_EQ(d.undoDepth() + 1, states.size());
      ASSERT_FALSE(validate(d.mesh()).has_value());
    }
    const size_t steps = d.undoDepth();
    for (size_t i = steps; i-- > 0;) {
      ASSERT_TRUE(d.undo());
      ASSERT_TRUE(sameBits(d.mesh(), states[i].mesh)) << "seed " << seed << " undo to " << i;
      ASSERT_EQ(d.selection(), states[i].selection);
    }
    EXPECT_FALSE(d.undo());
    for (size_t i = 1; i <= steps; ++i) {
      ASSERT_TRUE(d.redo());
      ASSERT_TRUE(sameBits(d.mesh(), states[i].mesh)) << "seed " << seed << " redo to " << i;
    }
    EXPECT_FALSE(d.redo());
  }
}

TEST(EditorDocument, NewOperationClearsRedo) {
  Document d(small());
  sel(d, {0});
  d.translate({1, 0, 0});
  d.undo();
  EXPECT_TRUE(d.canRedo());
  d.translate({0, 1, 0});
  EXPECT_FALSE(d.canRedo());
  EXPECT_EQ(d.undoLabel(), "move");
}

TEST(EditorDocument, GestureIsOneStepAndCancelRestores) {
  Document d(small());
  sel(d, {1});
  d.beginGesture("drag");
  for (int i = 0; i < 10; ++i) d.translate({0.1f, 0, 0});
  d.endGesture();
  EXPECT_EQ(d.undoDepth(), 1u);
  EXPECT_EQ(d.undoLabel(), "drag");
  d.beginGesture("radius drag");
  d.scaleRadius(3.0f);
  d.cancelGesture();
  EXPECT_EQ(d.undoDepth(), 1u);
  EXPECT_EQ(d.mesh().spheres[1].radius, 0.2f);
  d.beginGesture("nothing");
  d.endGesture();
  EXPECT_EQ(d.undoDepth(), 1u);  // no change, no step
  d.undo();
  EXPECT_TRUE(sameBits(d.mesh(), canonicalize(small())));
}

TEST(EditorDocument, ModifiedFollowsSaveAndUndo) {
  Document d(small());
  EXPECT_FALSE(d.modified());
  sel(d, {1});
  d.translate({1, 0, 0});
  EXPECT_TRUE(d.modified());
  d.undo();
  EXPECT_FALSE(d.modified());
  d.redo();
  d.markSaved();
  EXPECT_FALSE(d.modified());
  d.undo();
  EXPECT_TRUE(d.modified());
}

TEST(EditorDocument, SaveEveryFormatRoundTrips) {
  Document d(built(12));
  const std::string dir = ::testing::TempDir();
  for (const char* ext : {".sphere-mesh", ".ply", ".gltf", ".glb"}) {
    const std::string path = dir + "/editor_save" + ext;
    d.save(path);
    EXPECT_TRUE(sameBits(canonicalize(readSphereMesh(path)), d.mesh())) << ext;
  }
  EXPECT_THROW(d.save(dir + "/editor_save.txt"), Error);
}
