// The optimiser's pipeline (optimize.h): SQEM at a finer resolution, a collapse to the target
// with the measured two-sided distance as its cost (connectivity_search.cpp), a topology search
// at the target count (optimize_search.cpp: split-merge, plate and element moves), final
// continuous fits from two starting powers (fit.cpp), and a check measure that picks the best of
// the stages' results and the plain SQEM result, so that the optimiser never returns something
// worse than what it was given.
#include "spheremesh/optimize.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iterator>

#include "optimize_internal.h"

namespace spheremesh {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// SPHEREMESH_OPTIMIZE_TRACE=1 prints phase timings to stderr (for tuning); =2 also measures
// each phase's result (sampled inside, and with the check measure). Null when unset.
const char* traceLevel() {
  static const char* env = std::getenv("SPHEREMESH_OPTIMIZE_TRACE");
  return env;
}

void trace(const char* what, Clock::time_point t0, const detail::Target* target = nullptr,
           const detail::Model* model = nullptr, const TriangleMesh* mesh = nullptr) {
  const char* env = traceLevel();
  if (!env) return;
  std::fprintf(stderr, "optimize: %-24s %9.1f ms", what, msSince(t0));
  if (env[0] == '2' && target && model && mesh) {
    const detail::SampledError e = detail::sampledError(*target, *model);
    const AssessmentResult q = measure(*mesh, detail::toSphereMesh(*model), 20000, 1);
    std::fprintf(stderr, "  sampled %.2f%% / %.2f%%  check %.2f%% / %.2f%%",
                 100 * e.ab / target->diagonal, 100 * e.ba / target->diagonal,
                 q.meshToSphereMesh.maxPercent, q.sphereMeshToMesh.maxPercent);
  }
  std::fprintf(stderr, "\n");
}

double worst(const AssessmentResult& r) {
  return std::max(r.meshToSphereMesh.maxPercent, r.sphereMeshToMesh.maxPercent);
}

// The final fit, starting at p-mean power @p power (sharpened up to 8x).
detail::FitOptions finalFit(double power) {
  detail::FitOptions f;
  f.outerIterations = 4;
  f.innerIterations = 25;
  f.power = power;
  f.sharpen = true;
  return f;
}

// Starting powers of the final fits, each run from the search's result: the p-mean is not
// convex and a sharper start lands in another local minimum, better on some meshes (Foot
// 1.23% -> 1.02%) and worse on others (Bunny 2.76% -> 3.07%, its inner samples overfitted),
// so both run and the check measure picks.
constexpr double kFinalPowers[] = {8.0, 16.0};

}  // namespace

AssessmentResult measure(const TriangleMesh& mesh, const SphereMesh& model, size_t samples,
                         uint64_t seed) {
  AssessmentSettings as;
  as.meshSamples = as.boundarySamples = samples;
  as.seed = seed;
  as.threads = 1;
  return assess(mesh, model, as);
}

SphereMesh optimizeSphereMesh(const TriangleMesh& mesh, const SphereMesh& model,
                              const OptimizeSettings& settings, OptimizeReport* report) {
  const auto t0 = Clock::now();
  OptimizeReport local;
  OptimizeReport& rep = report ? *report : local;
  const AssessmentResult before = measure(mesh, model, settings.checkSamples, settings.seed);
  rep.sqemAbPercent = before.meshToSphereMesh.maxPercent;
  rep.sqemBaPercent = before.sphereMeshToMesh.maxPercent;
  const detail::Target target =
      detail::makeTarget(mesh, settings.meshSamples, settings.boundarySamples, settings.seed);
  detail::Model m = detail::toModel(model);
  detail::TopologyOptions to;
  to.timeBudgetMs = settings.timeBudgetMs;
  rep.connectivityMoves = size_t(detail::refineTopology(target, m, to));
  SphereMesh out = canonicalize(model);
  AssessmentResult outQ = before;
  rep.keptSqem = true;
  // As in buildOptimized: the check measure picks the topology search's result, the final fit's,
  // or the input.
  for (int stage = 0; stage < 2; ++stage) {
    if (stage == 1) detail::fitModel(target, m, finalFit(kFinalPowers[0]));
    const SphereMesh candidate = detail::toSphereMesh(m);
    const AssessmentResult q = measure(mesh, candidate, settings.checkSamples, settings.seed);
    if (worst(q) < worst(outQ)) out = candidate, outQ = q, rep.keptSqem = false;
  }
  rep.abPercent = outQ.meshToSphereMesh.maxPercent;
  rep.baPercent = outQ.sphereMeshToMesh.maxPercent;
  rep.optimizeMs = msSince(t0);
  return out;
}

namespace {

// A candidate and its check measure, whose sphere-mesh -> mesh side is raised to the partwise
// maximum on the boundary (the check's random samples can miss a thin bulge).
struct Checked {
  SphereMesh mesh;
  AssessmentResult q;
  size_t moves = 0;  // topology moves that made it
};

// @p measured (measure() of @p model) with its sphere-mesh -> mesh side raised to the partwise
// maximum.
AssessmentResult withPartwise(AssessmentResult measured, const detail::Target& target,
                              const detail::Model& model, const OptimizeSettings& settings) {
  measured.sphereMeshToMesh.maxPercent =
      std::max(measured.sphereMeshToMesh.maxPercent,
               float(100.0 * detail::partwiseMaxDistance(target, model, 16, settings.seed + 5) /
                     target.diagonal));
  return measured;
}

Checked check(const TriangleMesh& mesh, const detail::Target& target, const detail::Model& model,
              const OptimizeSettings& settings) {
  Checked c;
  c.mesh = detail::toSphereMesh(model);
  c.q = withPartwise(measure(mesh, c.mesh, settings.checkSamples, settings.seed), target, model,
                     settings);
  return c;
}

// The stages after the collapse, at the model's sphere count: the topology search on the coarse
// target, then the final fits from each starting power on the full one. Returns the best of the
// model as given and each stage's result on the check measure (a stage can lower the sampled
// error that it optimises and still raise the densely measured one: a fit that overfits the
// boundary samples, a move kept on a lucky draw). The targets are copies: the worst dense
// samples join them. Without @p search, the final fits alone.
Checked polish(const TriangleMesh& mesh, detail::Target target, detail::Target coarse,
               detail::Model m, const OptimizeSettings& settings, Clock::time_point t0,
               size_t* moves, bool search = true) {
  Checked best = check(mesh, target, m, settings);
  size_t stageMoves = 0;
  auto consider = [&](const detail::Model& model) {
    Checked c = check(mesh, target, model, settings);
    c.moves = stageMoves;
    if (worst(c.q) < worst(best.q)) best = std::move(c);
  };
  // The collapse's sparse samples miss spots that a dense measure finds; add the worst of
  // those (an active set for the max), and again before each final fit.
  const size_t dense = 10 * settings.meshSamples, keep = settings.meshSamples / 10;
  detail::addWorstPoints(target, m, dense, keep, settings.seed + 7777);
  if (search) detail::addWorstPoints(coarse, m, dense, keep, settings.seed + 7777);
  detail::TopologyOptions to;
  if (settings.timeBudgetMs > 0.0)
    to.timeBudgetMs = std::max(1.0, settings.timeBudgetMs * 0.85 - msSince(t0));
  *moves = 0;
  if (search) {
    stageMoves = *moves = size_t(detail::refineTopology(coarse, m, to));
    trace("topology search", t0, &target, &m, &mesh);
    consider(m);
  }
  const detail::Model searched = m;
  // The final fits see more of the boundary than the search's steps (1.6x): their sampled
  // max is what they minimise, and a bulge between samples is what the check then finds (Foot
  // B->A 1.11% -> 1.04%); one outer iteration fewer pays for it.
  target.boundarySamples = settings.boundarySamples * 8 / 5;
  for (size_t k = 0; k < std::size(kFinalPowers); ++k) {
    m = searched;
    detail::addWorstPoints(target, m, dense, keep, settings.seed + 7778 + k);
    detail::fitModel(target, m, finalFit(kFinalPowers[k]));
    trace("final fit", t0, &target, &m, &mesh);
    consider(m);
  }
  return best;
}

}  // namespace

OptimizeResult buildOptimized(const TriangleMesh& mesh, const BuildSettings& build,
                              const OptimizeSettings& settings) {
  const auto t0 = Clock::now();
  OptimizeResult result;
  OptimizeReport& rep = result.optimize;
  const bool inverse = settings.maxHausdorffPercent > 0.0;
  BuildSettings b = build;
  b.maxError = -1.0;
  if (b.targetSpheres == 0) b.targetSpheres = 64;
  detail::Target target =
      detail::makeTarget(mesh, settings.meshSamples, settings.boundarySamples, settings.seed);
  // The topology search tries many moves, each refitted: it runs on half the samples and at
  // most as many of the vertices (its verdicts are checked on the dense check measure, and the
  // worst dense samples join it); the collapse, whose ranking of pairs decides the structure,
  // and the final fit use them all.
  const detail::Target coarse =
      detail::makeTarget(mesh, settings.meshSamples / 2, settings.boundarySamples / 2,
                         settings.seed, settings.meshSamples / 2);
  detail::SearchOptions so;
  so.targetSpheres = b.targetSpheres;
  so.timeBudgetMs = settings.timeBudgetMs * 0.7;

  if (inverse) {
    // Start fine, collapse with the measured cost past the bound (each count's model is kept
    // with its sampled error), then search the counts: the smallest whose collapsed model
    // passes the check is the fallback; below it, two counts at most are polished (topology
    // search and final fits, as in the forward mode, which take a collapsed model to 0.5-0.95
    // of its error): first the smallest within kPolishReach of the bound, then, if that fails,
    // the smallest whose error the first polish's ratio would take under the bound. When none
    // would, the bound looks out of reach and that second polish is a best effort: the count of
    // lowest error, final fits only (its topology search took the camel under 1.5% past 10 s, for
    // a result that missed the bound all the same). A count of polishes, not a clock, so the
    // result does not depend on the machine.
    constexpr double kCollapseReach = 2.0, kPolishReach = 1.3;
    const double bound = settings.maxHausdorffPercent;
    BuildSettings fine = b;
    fine.targetSpheres = 64;
    result.build = buildSphereMesh(mesh, fine);
    rep.startSpheres = result.build.mesh.spheres.size();
    const AssessmentResult start =
        measure(mesh, result.build.mesh, settings.checkSamples, settings.seed);
    rep.sqemAbPercent = start.meshToSphereMesh.maxPercent;
    rep.sqemBaPercent = start.sphereMeshToMesh.maxPercent;
    detail::Model m = detail::toModel(result.build.mesh);
    // The chosen result: the fewest spheres that pass the check (3% under the bound: its 20000
    // samples can miss a slightly worse spot that a denser assessment finds); else the best seen.
    // It starts as the SQEM start, on the same check as every candidate.
    Checked chosen;
    chosen.mesh = result.build.mesh;
    chosen.q = withPartwise(start, target, m, settings);
    auto passes = [&](const AssessmentResult& q) { return worst(q) <= 0.97 * bound; };
    bool met = passes(chosen.q);
    so.maxHausdorff = kCollapseReach * bound / 100.0 * target.diagonal;
    std::vector<detail::Snapshot> snapshots;  // largest first
    detail::collapseMeasured(target, m, so, &snapshots);
    trace("measured collapse", t0);
    rep.keptSqem = true;
    auto offer = [&](Checked c) {
      const bool pass = passes(c.q);
      const bool better = pass ? !met || c.mesh.spheres.size() < chosen.mesh.spheres.size() ||
                                     (c.mesh.spheres.size() == chosen.mesh.spheres.size() &&
                                      worst(c.q) < worst(chosen.q))
                               : !met && worst(c.q) < worst(chosen.q);
      if (better) chosen = std::move(c), rep.keptSqem = false;
      met = met || pass;
    };
    const double diagonalPercent = 100.0 / target.diagonal;
    // The fallback: the smallest collapsed model under the bound that the check confirms.
    for (size_t k = snapshots.size(); k-- > 0;) {
      if (snapshots[k].error * diagonalPercent > bound) continue;
      Checked c = check(mesh, target, snapshots[k].model, settings);
      const bool pass = passes(c.q);
      if (traceLevel())
        std::fprintf(stderr, "optimize: collapsed %zu spheres: sampled %.2f%%, check %.2f%%\n",
                     snapshots[k].model.spheres.size(), snapshots[k].error * diagonalPercent,
                     worst(c.q));
      offer(std::move(c));
      if (pass) break;
    }
    // Polishes the smallest count above @p above whose collapsed model is within @p reach of
    // the bound, or failing that the one of lowest error (without the topology search when
    // @p last), below the fewest spheres that passed; returns polished / collapsed error, 0 when
    // it passed or nothing was left to try.
    auto polishWithin = [&](double reach, size_t above, bool last) {
      size_t pick = SIZE_MAX, lowest = SIZE_MAX;
      for (size_t k = snapshots.size(); k-- > 0;) {
        const size_t count = snapshots[k].model.spheres.size();
        if (count <= above) continue;
        if (met && count >= chosen.mesh.spheres.size()) break;
        if (lowest == SIZE_MAX || snapshots[k].error < snapshots[lowest].error) lowest = k;
        if (pick == SIZE_MAX && snapshots[k].error * diagonalPercent <= reach * bound) pick = k;
      }
      const bool hopeful = pick != SIZE_MAX;
      if (!hopeful) pick = lowest;
      if (pick == SIZE_MAX) return std::pair<double, size_t>(0.0, 0);
      size_t moves = 0;
      Checked c = polish(mesh, target, coarse, snapshots[pick].model, settings, t0, &moves,
                         !last || hopeful);
      const bool pass = passes(c.q);
      const size_t count = snapshots[pick].model.spheres.size();
      const double collapsed = snapshots[pick].error * diagonalPercent;
      const double ratio = collapsed > 0.0 ? worst(c.q) / collapsed : 1.0;
      if (traceLevel())
        std::fprintf(stderr, "optimize: polished %zu spheres: sampled %.2f%% -> check %.2f%%\n",
                     count, collapsed, worst(c.q));
      offer(std::move(c));
      return std::pair<double, size_t>(pass ? 0.0 : ratio, count);
    };
    const auto [ratio, failedAt] = polishWithin(kPolishReach, 0, false);
    if (ratio > 0.0) polishWithin(0.9 / ratio, failedAt, true);
    rep.boundMet = met;
    rep.connectivityMoves = chosen.moves;
    rep.collapses = rep.startSpheres - chosen.mesh.spheres.size();
    rep.abPercent = chosen.q.meshToSphereMesh.maxPercent;
    rep.baPercent = chosen.q.sphereMeshToMesh.maxPercent;
    result.build.mesh = chosen.mesh;
  } else {
    result.build = buildSphereMesh(mesh, b);
    const AssessmentResult sqem =
        measure(mesh, result.build.mesh, settings.checkSamples, settings.seed);
    rep.sqemAbPercent = sqem.meshToSphereMesh.maxPercent;
    rep.sqemBaPercent = sqem.sphereMeshToMesh.maxPercent;
    BuildSettings fine = b;
    fine.targetSpheres = size_t(std::ceil(settings.startFactor * double(b.targetSpheres)));
    detail::Model m;
    if (fine.targetSpheres > b.targetSpheres &&
        result.build.report.preparedVertices > b.targetSpheres) {
      const BuildResult start = buildSphereMesh(mesh, fine);
      m = detail::toModel(start.mesh);
    } else {
      m = detail::toModel(result.build.mesh);
    }
    rep.startSpheres = m.spheres.size();
    trace("sqem builds and checks", t0);
    detail::collapseMeasured(target, m, so, nullptr);
    trace("measured collapse", t0, &target, &m, &mesh);
    rep.collapses = rep.startSpheres - m.spheres.size();
    // The check picks between the polished result and SQEM alone.
    Checked best = polish(mesh, target, coarse, m, settings, t0, &rep.connectivityMoves);
    rep.keptSqem = !(worst(best.q) < worst(sqem));
    if (!rep.keptSqem) {
      result.build.mesh = best.mesh;
    } else {
      best.q = sqem;
    }
    rep.abPercent = best.q.meshToSphereMesh.maxPercent;
    rep.baPercent = best.q.sphereMeshToMesh.maxPercent;
  }
  result.build.report.counts = countElements(result.build.mesh);
  rep.optimizeMs = msSince(t0);
  result.build.report.totalMs = rep.optimizeMs;
  return result;
}

}  // namespace spheremesh
