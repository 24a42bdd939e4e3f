// The topology search of the optimiser (issue 9): at a fixed sphere count, which spheres go where
// and how they are joined. The seed paper (Thiery, Guy, Boubekeur 2013, section 3.2 and its hand
// tweaked rows of Table 1) reaches its coarse results by hand with many more elements than a
// collapse leaves (e.g. 17 segments and 17 triangles over the foot's 14 spheres) and by moving
// spheres to where the shape needs them; the quadric collapse and a continuous fit of centres and
// radii (fit.cpp, after Tkach et al. 2016) cannot change either. Two kinds of moves, each kept
// only when the two-sided distance measured on samples drops:
//
// - element moves, evaluated locally (only the mesh points whose nearest element changes are
//   re-measured, only the new elements' boundary is sampled afresh): add a segment or a triangle
//   between nearby spheres (it fills the gaps that mesh -> sphere-mesh sees), drop an element or
//   turn a triangle into its sides (it removes bulges that sphere-mesh -> mesh sees);
// - split-merge moves: the sphere carrying the worst error is split in two along the principal
//   axis of the mesh points it serves (or toward its worst point), or into a plate of three
//   spheres in the plane of the two largest axes, the parts joined to its former neighbours, and
//   the sphere count is restored by the cheapest measured collapses elsewhere
//   (collapseMeasured); the result is refitted and kept only if its sampled maximum is lower.
//
// Every accepted move is followed by a short continuous fit. Work is bounded by counts, not by
// the clock, so the result is the same on every machine.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <glm/geometric.hpp>

#include "optimize_internal.h"

namespace spheremesh::detail {
namespace {

using dvec3 = glm::dvec3;

// An element move over the measured model's spheres: `removed` flags its elements that go,
// `added` come in.
struct ElemMove {
  std::vector<char> removed;
  std::vector<Elem> added;
};

// The score @p mv would leave (evaluateMove() over the measured model's spheres).
Score evaluate(const Target& target, const Measured& s, const ElemMove& mv, size_t newSamples,
               uint64_t seed) {
  return evaluateMove(target, s, s.model.spheres, mv.removed, mv.added, newSamples, seed);
}

// Sorted corner set of an element, for duplicate and containment tests.
std::array<uint32_t, 3> cornerKey(const Elem& e) {
  std::array<uint32_t, 3> k{UINT32_MAX, UINT32_MAX, UINT32_MAX};
  for (int a = 0; a < e.n; ++a) k[a] = e.v[a];
  for (int a = 1; a < e.n; ++a)
    for (int b = a; b > 0 && k[b - 1] > k[b]; --b) std::swap(k[b - 1], k[b]);
  return k;
}

// Element moves at the current sphere positions: every candidate evaluated locally; the best few
// are applied and refitted in turn, and the first whose full measure (boundary samples drawn
// with the same seed every time, so that a move is not kept for a lucky draw) is lower is kept.
// At most `rounds` accepted moves.
int elementMoves(const Target& target, Model& model, const TopologyOptions& options, int rounds,
                 uint64_t seed) {
  int accepted = 0;
  const uint64_t verifySeed = target.seed + 4099;
  Measured s = measureModel(target, model, verifySeed);
  for (int round = 0; round < rounds; ++round) {
    const size_t ns = s.model.spheres.size(), ne = s.model.elems.size();
    const double now = scoreOf(s).value();
    std::vector<std::pair<double, ElemMove>> candidates;
    const size_t newSamples = size_t(options.newBoundarySamples);
    auto consider = [&](ElemMove&& mv) {
      const double v = evaluate(target, s, mv, newSamples, seed + 5 + round).value();
      if (v < now * (1.0 - options.minGain)) candidates.push_back({v, std::move(mv)});
    };
    std::vector<int> uses(ns, 0);
    std::vector<std::vector<char>> joined(ns, std::vector<char>(ns, 0));
    std::vector<std::array<uint32_t, 3>> keys;
    for (const Elem& e : s.model.elems) {
      keys.push_back(cornerKey(e));
      for (int a = 0; a < e.n; ++a) {
        ++uses[e.v[a]];
        for (int b = 0; b < e.n; ++b) joined[e.v[a]][e.v[b]] = 1;
      }
    }
    // Drop an element (its corners stay as spheres where nothing else uses them), or turn a
    // triangle into its sides.
    for (size_t e = 0; e < ne; ++e) {
      const Elem& el = s.model.elems[e];
      if (el.n == 1) continue;
      ElemMove drop;
      drop.removed.assign(ne, 0);
      drop.removed[e] = 1;
      for (int k = 0; k < el.n; ++k)
        if (uses[el.v[k]] == 1) drop.added.push_back({1, {el.v[k], el.v[k], el.v[k]}});
      consider(std::move(drop));
      if (el.n == 3) {
        ElemMove sides;
        sides.removed.assign(ne, 0);
        sides.removed[e] = 1;
        for (int k = 0; k < 3; ++k)
          sides.added.push_back({2, {el.v[k], el.v[(k + 1) % 3], el.v[k]}});
        consider(std::move(sides));
      }
    }
    // Nearby spheres by the gap between their surfaces, in units of the larger radius.
    std::vector<std::vector<uint32_t>> near(ns);
    for (uint32_t i = 0; i < ns; ++i) {
      std::vector<std::pair<double, uint32_t>> gaps;
      for (uint32_t j = 0; j < ns; ++j) {
        if (j == i) continue;
        const double gap = glm::length(dvec3(s.model.spheres[i]) - dvec3(s.model.spheres[j])) -
                           s.model.spheres[i].w - s.model.spheres[j].w;
        gaps.push_back({gap / std::max({s.model.spheres[i].w, s.model.spheres[j].w, 1e-12}), j});
      }
      std::sort(gaps.begin(), gaps.end());
      for (size_t k = 0; k < gaps.size() && k < size_t(options.neighbours); ++k)
        if (gaps[k].first < options.maxGap) near[i].push_back(gaps[k].second);
    }
    // A new element removes the elements it contains (as cleanElems would).
    auto addMove = [&](const Elem& el) {
      ElemMove mv;
      mv.removed.assign(ne, 0);
      const auto k = cornerKey(el);
      for (size_t e = 0; e < ne; ++e) {
        int found = 0;
        for (int a = 0; a < s.model.elems[e].n; ++a)
          for (int b = 0; b < el.n; ++b) found += keys[e][a] == k[b];
        if (found == s.model.elems[e].n) mv.removed[e] = 1;
      }
      mv.added.push_back(el);
      return mv;
    };
    for (uint32_t i = 0; i < ns; ++i)
      for (uint32_t j : near[i])
        if (i < j && !joined[i][j]) consider(addMove({2, {i, j, i}}));
    // Triangles over a sphere and two of its neighbours that are near each other or joined.
    std::vector<std::array<uint32_t, 3>> tris;
    for (uint32_t i = 0; i < ns; ++i) {
      std::vector<uint32_t> around = near[i];
      for (uint32_t j = 0; j < ns; ++j)
        if (j != i && joined[i][j] && std::find(around.begin(), around.end(), j) == around.end())
          around.push_back(j);
      for (size_t a = 0; a < around.size(); ++a)
        for (size_t b = a + 1; b < around.size(); ++b) {
          const uint32_t j = around[a], k = around[b];
          const bool close = joined[j][k] ||
                             std::find(near[j].begin(), near[j].end(), k) != near[j].end() ||
                             std::find(near[k].begin(), near[k].end(), j) != near[k].end();
          if (!close) continue;
          std::array<uint32_t, 3> t{i, j, k};
          std::sort(t.begin(), t.end());
          tris.push_back(t);
        }
    }
    std::sort(tris.begin(), tris.end());
    tris.erase(std::unique(tris.begin(), tris.end()), tris.end());
    for (const auto& t : tris) {
      if (std::find(keys.begin(), keys.end(), t) != keys.end()) continue;
      consider(addMove({3, {t[0], t[1], t[2]}}));
    }
    std::stable_sort(candidates.begin(), candidates.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    bool improved = false;
    for (size_t c = 0; c < candidates.size() && c < size_t(options.movesTried); ++c) {
      const ElemMove& mv = candidates[c].second;
      std::vector<Elem> elems;
      for (size_t e = 0; e < ne; ++e)
        if (!mv.removed[e]) elems.push_back(s.model.elems[e]);
      for (const Elem& e : mv.added) elems.push_back(e);
      cleanElems(elems);
      Model m{s.model.spheres, elems};
      fitModel(target, m, options.stepFit);
      Measured next = measureModel(target, m, verifySeed);
      const double after = scoreOf(next).value();
      if (std::getenv("SPHEREMESH_OPTIMIZE_TRACE"))
        std::fprintf(stderr, "  move +%zu -%zu: %.4f -> %.4f (local %.4f)\n", mv.added.size(),
                     size_t(std::count(mv.removed.begin(), mv.removed.end(), 1)),
                     100 * now / target.diagonal, 100 * after / target.diagonal,
                     100 * candidates[c].first / target.diagonal);
      if (after < now * (1.0 - options.minGain)) {
        s = std::move(next);
        improved = true;
        ++accepted;
        break;
      }
    }
    if (!improved) break;
  }
  model = s.model;
  return accepted;
}

// The mean of @p pts and their scatter matrix, each term divided by @p divisor (1: the sum).
struct Scatter {
  dvec3 mean{0.0};
  double c[3][3] = {};
};
Scatter scatterOf(const std::vector<dvec3>& pts, double divisor) {
  Scatter s;
  for (const dvec3& p : pts) s.mean += p;
  s.mean /= double(pts.size());
  for (const dvec3& p : pts) {
    const dvec3 d = p - s.mean;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) s.c[a][b] += d[a] * d[b] / divisor;
  }
  return s;
}

// The largest eigenpair of the symmetric @p c by @p iterations of power iteration, from @p start
// with its component on c's axis of largest variance set to 1 (so that it cannot start
// orthogonal to the answer).
dvec3 dominantEigenvector(const double (&c)[3][3], dvec3 start, int iterations, double* lambda) {
  int big = 0;
  for (int a = 1; a < 3; ++a)
    if (c[a][a] > c[big][big]) big = a;
  dvec3 v = start;
  v[big] = 1.0;
  *lambda = 0.0;
  for (int it = 0; it < iterations; ++it) {
    dvec3 w(0.0);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) w[a] += c[a][b] * v[b];
    *lambda = glm::length(w);
    if (!(*lambda > 0.0)) break;
    v = w / *lambda;
  }
  return v;
}

// Principal axis (largest eigenvector) of the covariance of @p pts, by power iteration.
dvec3 principalAxis(const std::vector<dvec3>& pts, dvec3* mean, double* spread) {
  const Scatter s = scatterOf(pts, 1.0);
  double lambda = 0.0;
  const dvec3 v = dominantEigenvector(s.c, dvec3(0.0), 50, &lambda);
  *mean = s.mean;
  *spread = std::sqrt(std::max(0.0, lambda / double(pts.size())));
  return v;
}

// The worst sampled error a sphere carries (a sample belongs to the corner of its nearest
// interpolated sphere with the largest weight), where it is, and which way it goes.
struct Blame {
  double error = 0.0;
  uint32_t sphere = 0;
  dvec3 where{0.0};
  bool meshSide = true;  // a mesh point outside (or engulfed by) the solid; else a bulge
};

// Spheres ranked by the worst error they carry, worst first.
std::vector<Blame> worstSpheres(const Measured& s, const std::vector<dvec3>& points) {
  std::vector<Blame> worst(s.model.spheres.size());
  for (uint32_t i = 0; i < worst.size(); ++i) worst[i].sphere = i;
  auto owner = [](const ElemGeom& g, const std::array<double, 3>& w) {
    int k = 0;
    for (int a = 1; a < g.n; ++a)
      if (w[a] > w[k]) k = a;
    return g.v[k];
  };
  for (size_t i = 0; i < points.size(); ++i) {
    const ElemGeom& g = s.geoms[s.pointElem[i]];
    Blame& b = worst[owner(g, closestOnElem(g, points[i]).w)];
    if (std::abs(s.pointD[i]) > b.error) b.error = std::abs(s.pointD[i]), b.where = points[i];
    b.meshSide = true;
  }
  for (size_t i = 0; i < s.bSample.size(); ++i) {
    Blame& b = worst[owner(s.geoms[s.bElem[i]], s.bSample[i].w)];
    if (s.bD[i] > b.error) b.error = s.bD[i], b.where = s.bPos[i], b.meshSide = false;
  }
  std::stable_sort(worst.begin(), worst.end(),
                   [](const Blame& a, const Blame& b) { return a.error > b.error; });
  return worst;
}

// The mesh points that sphere @p v serves: those whose nearest interpolated sphere weighs v most.
std::vector<dvec3> ownedPoints(const Target& target, const Measured& s, uint32_t v) {
  std::vector<dvec3> owned;
  for (size_t i = 0; i < target.points.size(); ++i) {
    const ElemGeom& g = s.geoms[s.pointElem[i]];
    const ElemHit h = closestOnElem(g, target.points[i]);
    int k = 0;
    for (int a = 1; a < g.n; ++a)
      if (h.w[a] > h.w[k]) k = a;
    if (g.v[k] == v) owned.push_back(target.points[i]);
  }
  return owned;
}

}  // namespace

// A flat part (the foot's toes) is a thin slab that one round sphere bulges out of or leaves
// gaps in; the seed paper's hand-made results (Thiery, Guy, Boubekeur 2013, Table 1) model it
// with triangles of small spheres.
Model plateSphere(const Target& target, const Measured& s, uint32_t v) {
  const std::vector<dvec3> owned = ownedPoints(target, s, v);
  if (owned.size() < 6) return {};
  // The two largest eigenpairs of the covariance, the second after deflating the first.
  Scatter cov = scatterOf(owned, double(owned.size()));
  double l1 = 0.0, l2 = 0.0;
  const dvec3 a1 = dominantEigenvector(cov.c, dvec3(0.3, 0.2, 0.1), 60, &l1);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) cov.c[a][b] -= l1 * a1[a] * a1[b];
  dvec3 a2 = dominantEigenvector(cov.c, dvec3(0.3, 0.2, 0.1), 60, &l2);
  a2 = a2 - glm::dot(a2, a1) * a1;
  if (!(glm::length(a2) > 1e-9)) return {};
  a2 = glm::normalize(a2);
  const glm::dvec4 sphere = s.model.spheres[v];
  const double s1 = std::clamp(std::sqrt(l1), 0.1 * sphere.w, 1.0 * sphere.w);
  const double s2 = std::clamp(std::sqrt(l2), 0.1 * sphere.w, 1.0 * sphere.w);
  const double r = std::max(0.25 * sphere.w, sphere.w - 0.5 * std::max(s1, s2));
  Model m = s.model;
  const std::array<uint32_t, 3> p{v, uint32_t(m.spheres.size()), uint32_t(m.spheres.size() + 1)};
  for (int k = 0; k < 3; ++k) {
    const double t = 2.0 * M_PI * k / 3.0;
    const glm::dvec4 at(dvec3(sphere) + s1 * std::cos(t) * a1 + s2 * std::sin(t) * a2, r);
    if (k == 0)
      m.spheres[v] = at;
    else
      m.spheres.push_back(at);
  }
  const size_t ne = m.elems.size();
  for (size_t e = 0; e < ne; ++e) {
    const Elem el = m.elems[e];
    int at = -1;
    for (int k = 0; k < el.n; ++k)
      if (el.v[k] == v) at = k;
    if (at < 0 || el.n == 1) continue;
    for (int k = 1; k < 3; ++k) {
      Elem copy = el;
      if (el.n == 2) {
        copy = {3, {p[k], p[(k + 1) % 3], el.v[1 - at]}};
      } else {
        copy.v[at] = p[k];
      }
      m.elems.push_back(copy);
    }
    if (el.n == 2) m.elems[e] = {3, {p[0], p[1], el.v[1 - at]}};
  }
  m.elems.push_back({3, {p[0], p[1], p[2]}});
  cleanElems(m.elems);
  return m;
}

namespace {

// Sphere @p v split into two, each taking over every element of v (a segment (v, a) becomes the
// triangle (v1, v2, a), a triangle (v, a, b) the two triangles (v1, a, b) and (v2, a, b)), the
// halves joined by a segment. Variant 0 splits along the principal axis of the mesh points v
// serves; variant 1 keeps v and puts the new sphere at the worst point of v's mesh side, inside
// it (the gap a person fills with a new sphere).
Model splitSphere(const Target& target, const Measured& s, const Blame& blame, int variant) {
  const uint32_t v = blame.sphere;
  const glm::dvec4 sphere = s.model.spheres[v];
  Model m = s.model;
  const uint32_t w = uint32_t(m.spheres.size());
  if (variant == 1) {
    const dvec3 c(sphere);
    const dvec3 toward = blame.where - c;
    const double len = glm::length(toward);
    const double r = 0.5 * sphere.w;
    m.spheres.push_back(glm::dvec4(len > r ? c + toward * ((len - r) / len) : c, r));
  } else {
    const std::vector<dvec3> owned = ownedPoints(target, s, v);
    dvec3 axis(1.0, 0.0, 0.0), mean(sphere);
    double spread = 0.5 * sphere.w;
    if (owned.size() >= 4) axis = principalAxis(owned, &mean, &spread);
    const double offset = std::clamp(spread, 0.1 * sphere.w, 1.0 * sphere.w);
    const double r = std::max(0.0, sphere.w - 0.5 * offset);
    m.spheres[v] = glm::dvec4(dvec3(sphere) + offset * axis, r);
    m.spheres.push_back(glm::dvec4(dvec3(sphere) - offset * axis, r));
  }
  const size_t ne = m.elems.size();
  for (size_t e = 0; e < ne; ++e) {
    Elem el = m.elems[e];
    int at = -1;
    for (int k = 0; k < el.n; ++k)
      if (el.v[k] == v) at = k;
    if (at < 0) continue;
    if (el.n == 1) {
      m.elems[e] = {2, {v, w, v}};
    } else if (el.n == 2) {
      m.elems[e] = {3, {v, w, el.v[1 - at]}};
    } else {
      el.v[at] = w;
      m.elems.push_back(el);
    }
  }
  m.elems.push_back({2, {v, w, v}});
  cleanElems(m.elems);
  return m;
}

}  // namespace

int refineTopology(const Target& target, Model& model, const TopologyOptions& options) {
  model = canonicalModel(model);
  if (model.spheres.size() < 3) return elementMoves(target, model, options, options.moveRounds, 11);
  int accepted = elementMoves(target, model, options, options.moveRounds, target.seed + 101);
  const uint64_t verifySeed = target.seed + 4099;
  const auto t0 = std::chrono::steady_clock::now();
  auto spent = [&] {
    return options.timeBudgetMs > 0.0 &&
           std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                   .count() > options.timeBudgetMs;
  };
  int trials = 0;
  for (int round = 0; round < options.splitRounds && trials < options.splitTrials; ++round) {
    const Measured s = measureModel(target, model, verifySeed);
    const double current = scoreOf(s).value();
    const auto ranked = worstSpheres(s, target.points);
    bool improved = false;
    // Variants: split in two along the axis, toward the gap, into a plate. The last two serve a
    // mesh point that the model misses; for a bulge (a sphere-mesh side worst) only the first
    // runs (no plate was ever kept there in the paper meshes' traces, and plates cost the most).
    const size_t nv = 3;
    for (size_t t = 0; t < nv * ranked.size() && t < nv * size_t(options.splitCandidates); ++t) {
      const size_t r = t / nv;
      const int variant = int(t % nv);
      if (variant >= 1 && !ranked[r].meshSide) continue;
      Model m = variant == 2 ? plateSphere(target, s, ranked[r].sphere)
                             : splitSphere(target, s, ranked[r], variant);
      if (m.spheres.empty()) continue;
      if (trials++ >= options.splitTrials || spent()) break;
      // The sphere count is restored by the measured collapse (ranked after a fit of the split
      // model), which picks the pair whose merge does the least damage where it acts.
      SearchOptions so;
      so.targetSpheres = s.model.spheres.size();
      so.stepFit = options.stepFit;
      so.newBoundarySamples = options.newBoundarySamples;
      so.refinePairs = options.refinePairs;
      collapseMeasured(target, m, so, nullptr);
      if (options.splitMoveRounds > 0)
        elementMoves(target, m, options, options.splitMoveRounds, target.seed + 31 * trials);
      const double e = scoreOf(measureModel(target, m, verifySeed)).value();
      if (std::getenv("SPHEREMESH_OPTIMIZE_TRACE"))
        std::fprintf(stderr, "  split %u/%d (worst %.3f%% %c): %.3f%% -> %.3f%%\n",
                     ranked[r].sphere, variant, 100 * ranked[r].error / target.diagonal,
                     ranked[r].meshSide ? 'A' : 'B', 100 * current / target.diagonal,
                     100 * e / target.diagonal);
      if (e < current * (1.0 - options.splitMinGain)) {
        model = m;
        ++accepted;
        improved = true;
        break;
      }
    }
    if (!improved) break;
  }
  accepted += elementMoves(target, model, options, options.moveRounds, target.seed + 211);
  return accepted;
}

}  // namespace spheremesh::detail
