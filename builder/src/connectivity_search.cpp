// The connectivity search of the optimiser: which spheres, joined how. The SQEM (Thiery, Guy,
// Boubekeur 2013) ranks collapses by a quadric that ignores the surface between spheres; here a
// move (a collapse, an element dropped, a triangle turned into segments, two segments closed into
// a triangle) is ranked by the two-sided distance measured on samples, evaluated locally: only
// the mesh samples whose nearest element changes are re-measured, and only the boundary of the
// new elements is sampled afresh (the old boundary samples are dropped where a new element now
// covers them). A collapse is followed by a short continuous fit (fit.cpp).
#include <algorithm>
#include <chrono>
#include <cmath>

#include <glm/geometric.hpp>

#include "optimize_internal.h"

namespace spheremesh::detail {
namespace {

using dvec3 = glm::dvec3;
using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// A move: the elements in `removed` go, `added` (over `spheres`, which may differ from the
// state's spheres only at spheres no kept element uses) come in.
struct Move {
  std::vector<glm::dvec4> spheres;
  std::vector<char> removed;
  std::vector<Elem> added;
};

// The score @p mv would leave (evaluateMove() over the move's own spheres).
Score evaluate(const Target& target, const Measured& s, const Move& mv, size_t newSamples,
               uint64_t seed) {
  return evaluateMove(target, s, mv.spheres, mv.removed, mv.added, newSamples, seed);
}

// The collapse of sphere j into sphere i as a move; the merged sphere replaces i.
Move collapseMove(const Measured& s, uint32_t i, uint32_t j, const glm::dvec4& merged) {
  Move mv;
  mv.spheres = s.model.spheres;
  mv.spheres[i] = merged;
  mv.removed.assign(s.model.elems.size(), 0);
  for (size_t e = 0; e < s.model.elems.size(); ++e) {
    const Elem& el = s.model.elems[e];
    bool touches = false;
    for (int k = 0; k < el.n; ++k) touches |= el.v[k] == i || el.v[k] == j;
    if (!touches) continue;
    mv.removed[e] = 1;
    Elem n = el;
    for (int k = 0; k < n.n; ++k)
      if (n.v[k] == j) n.v[k] = i;
    mv.added.push_back(n);
  }
  cleanElems(mv.added);
  return mv;
}

// Candidate pairs: joined by an element, or overlapping spheres.
std::vector<std::pair<uint32_t, uint32_t>> candidatePairs(const Model& m) {
  std::vector<std::pair<uint32_t, uint32_t>> pairs;
  for (const Elem& e : m.elems)
    for (int a = 0; a < e.n; ++a)
      for (int b = a + 1; b < e.n; ++b) pairs.push_back(std::minmax(e.v[a], e.v[b]));
  // Overlapping spheres not joined by an element: each sphere's four nearest overlapping ones
  // (all of them would be quadratic on a fine start where everything overlaps).
  for (uint32_t a = 0; a < m.spheres.size(); ++a) {
    std::vector<std::pair<double, uint32_t>> near;
    for (uint32_t b = 0; b < m.spheres.size(); ++b) {
      const double d = glm::length(dvec3(m.spheres[a]) - dvec3(m.spheres[b]));
      if (b != a && d < m.spheres[a].w + m.spheres[b].w) near.push_back({d, b});
    }
    std::sort(near.begin(), near.end());
    for (size_t k = 0; k < std::min<size_t>(4, near.size()); ++k)
      pairs.push_back(std::minmax(a, near[k].second));
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  return pairs;
}

}  // namespace

void collapseMeasured(const Target& target, Model& model, const SearchOptions& options,
                      std::vector<Snapshot>* snapshots) {
  const auto t0 = Clock::now();
  model = canonicalModel(model);
  fitModel(target, model, options.stepFit);
  uint64_t step = 0;
  bool underBound = false;
  int overInARow = 0;
  for (;;) {
    const size_t count = model.spheres.size();
    const bool inverse = options.maxHausdorff > 0.0;
    if (!inverse && count <= std::max<size_t>(1, options.targetSpheres)) break;
    if (count == 0) break;
    const Measured s = measureModel(target, model, target.seed + 31 * (++step));
    if (inverse) {
      // The error grows as spheres go, but not strictly (each step refits): once under the
      // bound, stop at the second step in a row above it; before that, keep collapsing (a fine
      // SQEM start can be worse than a coarser fitted model, e.g. on a capsule).
      const Score now = scoreOf(s);
      const double error = std::max(now.maxA, now.maxB);
      if (snapshots) snapshots->push_back({s.model, error});
      if (error > options.maxHausdorff) {
        if (underBound && ++overInARow >= 2) break;
      } else {
        underBound = true;
        overInARow = 0;
      }
    }
    if (count <= 1) break;  // the inverse mode keeps the one-sphere model too
    // With a budget that ran out, the steps get cheaper (midpoint merges, no refit); off by
    // default, since a wall-clock test would make the result depend on the machine's load.
    const bool rushed = options.timeBudgetMs > 0.0 && msSince(t0) > options.timeBudgetMs;
    const size_t samples = size_t(options.newBoundarySamples);
    // Every pair with the midpoint merge, then the best few with each end sphere kept.
    std::vector<std::pair<double, size_t>> ranked;
    const auto pairs = candidatePairs(s.model);
    for (size_t k = 0; k < pairs.size(); ++k) {
      const auto [i, j] = pairs[k];
      const glm::dvec4 merged = 0.5 * (s.model.spheres[i] + s.model.spheres[j]);
      ranked.push_back(
          {evaluate(target, s, collapseMove(s, i, j, merged), samples, target.seed + step)
               .collapseCost(),
           k});
    }
    std::sort(ranked.begin(), ranked.end());
    double bestValue = INFINITY;
    uint32_t bi = 0, bj = 0;
    glm::dvec4 bestMerged(0.0);
    for (size_t r = 0; r < ranked.size(); ++r) {
      const auto [i, j] = pairs[ranked[r].second];
      if (ranked[r].first < bestValue) {
        bestValue = ranked[r].first;
        bi = i, bj = j;
        bestMerged = 0.5 * (s.model.spheres[i] + s.model.spheres[j]);
      }
      if (rushed || r >= size_t(options.refinePairs)) continue;
      for (const glm::dvec4& merged : {s.model.spheres[i], s.model.spheres[j]}) {
        const double value =
            evaluate(target, s, collapseMove(s, i, j, merged), samples, target.seed + step)
                .collapseCost();
        if (value < bestValue) bestValue = value, bi = i, bj = j, bestMerged = merged;
      }
    }
    if (!std::isfinite(bestValue)) break;
    // Far above the target (or in the inverse mode), take several disjoint collapses per step,
    // the best-ranked ones with midpoint merges: the step count then grows with the log of the
    // sphere count instead of linearly.
    const size_t goal = inverse ? 1 : std::max<size_t>(1, options.targetSpheres);
    // The inverse mode keeps every count below 24 for its snapshots and every other one up to 32,
    // and takes steps of count / 6 above (the foot's collapse from 64 took 7.5 s in steps of
    // count / 12).
    const size_t perStep = inverse && count > 32 ? 6 : 12;
    const size_t batch = std::max<size_t>(1, std::min((count - goal) / 4, count / perStep));
    Model next = s.model;
    std::vector<char> used(count, 0);
    auto merge = [&](uint32_t i, uint32_t j, const glm::dvec4& merged) {
      next.spheres[i] = merged;
      used[i] = used[j] = 1;
      for (Elem& e : next.elems)
        for (int k = 0; k < e.n; ++k)
          if (e.v[k] == j) e.v[k] = i;
    };
    merge(bi, bj, bestMerged);
    for (size_t r = 0, taken = 1; r < ranked.size() && taken < batch; ++r) {
      const auto [i, j] = pairs[ranked[r].second];
      if (used[i] || used[j]) continue;
      merge(i, j, 0.5 * (s.model.spheres[i] + s.model.spheres[j]));
      ++taken;
    }
    cleanElems(next.elems);
    model = canonicalModel(next);
    if (!rushed) fitModel(target, model, options.stepFit);
  }
}

}  // namespace spheremesh::detail
