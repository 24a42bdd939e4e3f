// Tapered-capsule pair closest points: our exact pair distance (pair_query.h) beside Bullet's
// btGjkPairDetector (+ btGjkEpaPenetrationDepthSolver for overlapping pairs) on two-sphere
// btMultiSphereShapes, the same solids, in the same binary. 4096 seeded pairs, about half
// overlapping. Counters: our max error against a direction-sampling oracle of the exact support
// functions (on 256 pairs), and Bullet's max error against ours with the number of pairs off by
// more than 1% of the capsules' size (radii 0.1-0.5, lengths up to 2).
// Target (issue 5): >= 5x Bullet's pairs per second.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include <glm/geometric.hpp>

#include "collision_fixtures.h"
#include "spheremesh/pair_query.h"

#if SPHEREMESH_HAVE_BULLET
#include <BulletCollision/NarrowPhaseCollision/btGjkEpaPenetrationDepthSolver.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkPairDetector.h>
#include <BulletCollision/NarrowPhaseCollision/btPointCollector.h>
#include <BulletCollision/NarrowPhaseCollision/btVoronoiSimplexSolver.h>
#endif

namespace {

using namespace spheremesh;

constexpr size_t kPairs = 4096;

struct Pairs {
  std::vector<Primitive> a, b;
  double oracleError = 0.0;
  double overlappingFraction = 0.0;
};

// -min over unit n of h_A(n) + h_B(-n): Fibonacci directions, then shrinking random steps.
double oracle(const Primitive& a, const Primitive& b, std::mt19937& rng) {
  auto h = [](const Primitive& p, glm::dvec3 n) {
    double m = -INFINITY;
    for (const Sphere& s : cornerSpheres(p))
      m = std::max(m, glm::dot(glm::dvec3(s.center), n) + double(s.radius));
    return m;
  };
  auto F = [&](glm::dvec3 n) { return h(a, n) + h(b, -n); };
  // Several starts: F restricted to the sphere can have more than one local minimum.
  const int count = 4000;
  std::vector<std::pair<double, glm::dvec3>> samples;
  for (int i = 0; i < count; ++i) {
    double z = 1.0 - 2.0 * (i + 0.5) / count, r = std::sqrt(1 - z * z), phi = i * 2.399963229728653;
    glm::dvec3 n(r * std::cos(phi), r * std::sin(phi), z);
    samples.push_back({F(n), n});
  }
  std::partial_sort(samples.begin(), samples.begin() + 8, samples.end(),
                    [](const auto& x, const auto& y) { return x.first < y.first; });
  std::normal_distribution<double> g(0.0, 1.0);
  double best = INFINITY;
  for (int start = 0; start < 8; ++start) {
    auto [v, bn] = samples[start];
    double step = 0.05;
    int fails = 0;
    while (step > 1e-9) {
      glm::dvec3 m = glm::normalize(bn + step * glm::dvec3(g(rng), g(rng), g(rng)));
      double w = F(m);
      if (w < v)
        v = w, bn = m, fails = 0;
      else if (++fails > 150)
        step *= 0.5, fails = 0;
    }
    best = std::min(best, v);
  }
  return -best;
}

const Pairs& pairs() {
  static const Pairs p = [] {
    Pairs p;
    std::mt19937 rng(42);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f), r(0.1f, 0.5f), len(0.2f, 2.0f);
    auto capsule = [&](glm::vec3 centre) {
      glm::vec3 axis = glm::normalize(glm::vec3(u(rng), u(rng), u(rng)) + glm::vec3(1e-3f));
      float half = 0.5f * len(rng);
      return makeRoundCone({centre - half * axis, r(rng)}, {centre + half * axis, r(rng)});
    };
    size_t overlapping = 0;
    while (p.a.size() < kPairs) {
      Primitive a = capsule(glm::vec3(0.0f)), b = capsule(1.2f * glm::vec3(u(rng), u(rng), u(rng)));
      if (a.kind != PrimitiveKind::RoundCone || b.kind != PrimitiveKind::RoundCone) continue;
      overlapping += pairDistance(a, b).distance < 0.0f;
      p.a.push_back(a);
      p.b.push_back(b);
    }
    p.overlappingFraction = double(overlapping) / double(kPairs);
    for (size_t i = 0; i < 256; ++i) {
      double ours = pairDistance(p.a[i], p.b[i]).distance, want = oracle(p.a[i], p.b[i], rng);
      if (std::getenv("PAIR_DEBUG") && std::abs(ours - want) > 1e-4)
        std::fprintf(stderr, "pair %zu ours %.7f oracle %.7f\n", i, ours, want);
      p.oracleError = std::max(p.oracleError, std::abs(ours - want));
    }
    return p;
  }();
  return p;
}

void BM_TaperedCapsulePair_Ours(benchmark::State& state) {
  const Pairs& p = pairs();
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(pairDistance(p.a[i], p.b[i]));
    i = (i + 1) & (kPairs - 1);
  }
  state.SetItemsProcessed(int64_t(state.iterations()));
  state.counters["err_vs_oracle"] = p.oracleError;
  state.counters["overlapping"] = p.overlappingFraction;
}
BENCHMARK(BM_TaperedCapsulePair_Ours);

#if SPHEREMESH_HAVE_BULLET

struct BulletPairs {
  std::vector<std::unique_ptr<btMultiSphereShape>> a, b;
  BulletPairs() {
    for (size_t i = 0; i < kPairs; ++i) {
      a.push_back(fixtures::multiSphere(pairs().a[i]));
      b.push_back(fixtures::multiSphere(pairs().b[i]));
    }
  }
};

float bulletDistance(const btConvexShape* a, const btConvexShape* b) {
  btVoronoiSimplexSolver simplex;
  btGjkEpaPenetrationDepthSolver epa;
  btGjkPairDetector gjk(a, b, &simplex, &epa);
  btDiscreteCollisionDetectorInterface::ClosestPointInput input;
  input.m_transformA.setIdentity();
  input.m_transformB.setIdentity();
  btPointCollector out;
  gjk.getClosestPoints(input, out, nullptr);
  return out.m_hasResult ? float(out.m_distance) : INFINITY;
}

void BM_TaperedCapsulePair_BulletGjk(benchmark::State& state) {
  static BulletPairs bp;
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(bulletDistance(bp.a[i].get(), bp.b[i].get()));
    i = (i + 1) & (kPairs - 1);
  }
  state.SetItemsProcessed(int64_t(state.iterations()));
  double worst = 0.0;
  size_t off = 0;
  for (size_t k = 0; k < kPairs; ++k) {
    double err = std::abs(double(bulletDistance(bp.a[k].get(), bp.b[k].get())) -
                          double(pairDistance(pairs().a[k], pairs().b[k]).distance));
    worst = std::max(worst, err);
    off += err > 0.01;
  }
  state.counters["err_vs_exact"] = worst;
  state.counters["pairs_off_by_1cm"] = double(off);
}
BENCHMARK(BM_TaperedCapsulePair_BulletGjk);

#endif

}  // namespace

BENCHMARK_MAIN();
