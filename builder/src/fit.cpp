// The continuous fit of the optimiser: centres and radii move to lower a p-mean of the exact
// distances both ways, the smooth surrogate of the two-sided Hausdorff distance. In the spirit
// of Tkach et al. 2016 ("Sphere-meshes for real-time hand modeling and tracking"), which fits
// sphere-mesh parameters to data by minimising point-to-model distances with exact closest
// points; here both directions enter, so the model is pulled onto the mesh (mesh -> solid, with
// engulfed points counted by their depth) and kept from bulging out of it (boundary -> mesh).
//
// Gradients: for a mesh point p with nearest interpolated sphere at weights w and direction n,
// d(d)/d(c_k) = -w_k n and d(d)/d(r_k) = -w_k (envelope theorem: the minimiser's own change does
// not matter to first order). A boundary sample x = c(w) + r(w) n moves with its element at fixed
// (w, n): d(x)/d(c_k) = w_k I, d(x)/d(r_k) = w_k n, and its distance D to the mesh has
// d(D)/d(x) = unit(x - q) with q the nearest mesh point. The minimiser is L-BFGS (Nocedal and
// Wright, "Numerical Optimization", algorithm 7.4) with Armijo backtracking and radii projected
// onto r >= 0.
#include <algorithm>
#include <cmath>
#include <deque>

#include <glm/geometric.hpp>

#include "optimize_internal.h"

namespace spheremesh::detail {
namespace {

using dvec3 = glm::dvec3;

class Objective {
 public:
  Objective(const Target& target, const Model& model, const std::vector<BoundarySample>& boundary,
            const FitOptions& options, double power)
      : target_(target), model_(model), boundary_(boundary), options_(options), power_(power) {
    const std::vector<ElemGeom> geoms = buildGeoms(model.spheres);
    // Candidate elements per mesh point: those within a margin of the nearest, so the inner
    // iterations need not scan every element (rebuilt every outer iteration).
    const double margin = 0.05 * target.diagonal;
    candidates_.resize(target.points.size());
    double scale = 0.0;
    for (size_t i = 0; i < target.points.size(); ++i) {
      const dvec3& p = target.points[i];
      const double best = nearestAll(geoms, p, nullptr);
      scale = std::max(scale, std::abs(best));
      for (uint32_t e = 0; e < geoms.size(); ++e) {
        const ElemGeom& g = geoms[e];
        if (glm::length(p - g.bc) - g.br > best + margin) continue;
        if (elemDistance(g, p) <= best + margin) candidates_[i].push_back(e);
      }
    }
    hints_.resize(boundary.size());
    for (size_t i = 0; i < boundary.size(); ++i) {
      const TriangleHit hit =
          target.distance.nearest(glm::vec3(boundaryPosition(geoms, boundary[i])));
      hints_[i] = hit.triangle;
      scale = std::max(scale, double(hit.distance));
    }
    scale_ = std::max(scale, 1e-9 * target.diagonal);
    max_ = scale;
  }

  // The sampled two-sided max at construction (mesh points and these boundary samples).
  double initialMax() const { return max_; }

  std::vector<ElemGeom> buildGeoms(const std::vector<glm::dvec4>& spheres) const {
    std::vector<ElemGeom> g;
    g.reserve(model_.elems.size());
    for (const Elem& e : model_.elems) g.push_back(makeGeom(spheres, e));
    return g;
  }

  // Value and gradient at x (4 doubles per sphere).
  double operator()(const std::vector<double>& x, std::vector<double>& grad) const {
    const size_t k = model_.spheres.size();
    std::vector<glm::dvec4> spheres(k);
    for (size_t i = 0; i < k; ++i)
      spheres[i] = {x[4 * i], x[4 * i + 1], x[4 * i + 2], x[4 * i + 3]};
    const std::vector<ElemGeom> geoms = buildGeoms(spheres);
    grad.assign(x.size(), 0.0);
    const double p = power_;
    double f = 0.0;
    const double wa = 1.0 / double(std::max<size_t>(1, target_.points.size()));
    for (size_t i = 0; i < target_.points.size(); ++i) {
      const dvec3& q = target_.points[i];
      ElemHit best;
      best.d = INFINITY;
      uint32_t arg = 0;
      for (uint32_t e : candidates_[i]) {
        const ElemHit h = closestOnElem(geoms[e], q);
        if (h.d < best.d) best = h, arg = e;
      }
      if (!std::isfinite(best.d)) continue;
      const double t = std::abs(best.d) / scale_;
      const double tp = std::pow(t, p - 1.0);
      f += wa * tp * t;
      const double coef = wa * p * tp / scale_ * (best.d >= 0.0 ? 1.0 : -1.0);
      const ElemGeom& g = geoms[arg];
      for (int c = 0; c < g.n; ++c) {
        double* gr = &grad[4 * g.v[c]];
        const double w = best.w[c];
        gr[0] -= coef * w * best.n.x;
        gr[1] -= coef * w * best.n.y;
        gr[2] -= coef * w * best.n.z;
        gr[3] -= coef * w;
      }
    }
    const double wb = options_.boundaryWeight / double(std::max<size_t>(1, boundary_.size()));
    for (size_t i = 0; i < boundary_.size(); ++i) {
      const BoundarySample& b = boundary_[i];
      const dvec3 pos = boundaryPosition(geoms, b);
      // Each sample's last nearest triangle bounds its search: the samples move little between
      // evaluations (the same answers, about 10% sooner).
      const TriangleHit hit = target_.distance.nearest(glm::vec3(pos), hints_[i]);
      hints_[i] = hit.triangle;
      if (!std::isfinite(hit.distance)) continue;
      const dvec3 diff = pos - dvec3(hit.point);
      const double dist = glm::length(diff);
      if (!(dist > 0.0)) continue;
      const dvec3 u = diff / dist;
      const double t = dist / scale_;
      const double tp = std::pow(t, p - 1.0);
      f += wb * tp * t;
      const double coef = wb * p * tp / scale_;
      const ElemGeom& g = geoms[b.elem];
      const double un = glm::dot(u, b.n);
      for (int c = 0; c < g.n; ++c) {
        double* gr = &grad[4 * g.v[c]];
        const double w = b.w[c];
        gr[0] += coef * w * u.x;
        gr[1] += coef * w * u.y;
        gr[2] += coef * w * u.z;
        gr[3] += coef * w * un;
      }
    }
    return f;
  }

 private:
  const Target& target_;
  const Model& model_;
  const std::vector<BoundarySample>& boundary_;
  const FitOptions& options_;
  double power_;
  std::vector<std::vector<uint32_t>> candidates_;
  // Per boundary sample, its nearest mesh triangle at the last evaluation (a search hint only).
  mutable std::vector<uint32_t> hints_;
  double scale_ = 1.0;
  double max_ = 0.0;
};

double dot(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0.0;
  for (size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

// L-BFGS with Armijo backtracking; radii (every fourth coordinate) are kept >= 0.
void lbfgs(const Objective& f, std::vector<double>& x, int iterations, double maxStep) {
  const size_t memory = 7;
  std::deque<std::vector<double>> ss, ys;
  std::vector<double> g, gNew, xNew(x.size()), d(x.size());
  double fx = f(x, g);
  for (int it = 0; it < iterations; ++it) {
    // Two-loop recursion: d = -H g.
    d = g;
    std::vector<double> alpha(ss.size());
    for (size_t m = ss.size(); m-- > 0;) {
      alpha[m] = dot(ss[m], d) / dot(ys[m], ss[m]);
      for (size_t i = 0; i < d.size(); ++i) d[i] -= alpha[m] * ys[m][i];
    }
    if (!ss.empty()) {
      const double gamma = dot(ss.back(), ys.back()) / dot(ys.back(), ys.back());
      for (double& v : d) v *= gamma;
    }
    for (size_t m = 0; m < ss.size(); ++m) {
      const double beta = dot(ys[m], d) / dot(ys[m], ss[m]);
      for (size_t i = 0; i < d.size(); ++i) d[i] += (alpha[m] - beta) * ss[m][i];
    }
    for (double& v : d) v = -v;
    double slope = dot(g, d);
    if (!(slope < 0.0)) {
      ss.clear(), ys.clear();
      for (size_t i = 0; i < d.size(); ++i) d[i] = -g[i];
      slope = dot(g, d);
      if (!(slope < 0.0)) break;
    }
    // Cap the largest move per step: the candidate lists and boundary parameters are only
    // valid near the current spheres.
    double big = 0.0;
    for (double v : d) big = std::max(big, std::abs(v));
    double step = big > maxStep ? maxStep / big : 1.0;
    if (ss.empty()) step = std::min(step, maxStep * 0.25 / std::max(big, 1e-300));
    bool accepted = false;
    double fNew = fx;
    for (int tries = 0; tries < 20; ++tries) {
      for (size_t i = 0; i < x.size(); ++i) {
        xNew[i] = x[i] + step * d[i];
        if (i % 4 == 3) xNew[i] = std::max(0.0, xNew[i]);
      }
      fNew = f(xNew, gNew);
      if (fNew <= fx + 1e-4 * step * slope) {
        accepted = true;
        break;
      }
      step *= 0.5;
    }
    if (!accepted) break;
    std::vector<double> s(x.size()), y(x.size());
    for (size_t i = 0; i < x.size(); ++i) s[i] = xNew[i] - x[i], y[i] = gNew[i] - g[i];
    if (dot(s, y) > 1e-12 * std::sqrt(dot(s, s) * dot(y, y))) {
      ss.push_back(std::move(s));
      ys.push_back(std::move(y));
      if (ss.size() > memory) ss.pop_front(), ys.pop_front();
    }
    const double decrease = fx - fNew;
    x = xNew;
    g = gNew;
    fx = fNew;
    if (decrease < 1e-7 * std::abs(fx)) break;
  }
}

}  // namespace

void fitModel(const Target& target, Model& model, const FitOptions& options) {
  model = canonicalModel(model);
  if (model.spheres.empty()) return;
  // The p-mean approaches the max as p grows but gets stiffer: start smooth, then sharpen
  // (doubling p each outer iteration up to 8x). A fit can still raise the max while it lowers
  // the p-mean, so the best model seen at the start of an outer iteration (fresh boundary
  // samples) is what is kept.
  Model best = model;
  double bestMax = INFINITY;
  double power = options.power;
  for (int outer = 0; outer <= options.outerIterations; ++outer) {
    const std::vector<BoundarySample> boundary =
        sampleModelBoundary(model, target.boundarySamples, target.seed + 17 * uint64_t(outer + 1));
    const Objective objective(target, model, boundary, options, power);
    if (objective.initialMax() < bestMax) {
      bestMax = objective.initialMax();
      best = model;
    }
    if (outer == options.outerIterations) break;
    std::vector<double> x(4 * model.spheres.size());
    for (size_t i = 0; i < model.spheres.size(); ++i)
      for (int c = 0; c < 4; ++c) x[4 * i + c] = model.spheres[i][c];
    lbfgs(objective, x, options.innerIterations, 0.01 * target.diagonal);
    for (size_t i = 0; i < model.spheres.size(); ++i)
      model.spheres[i] = {x[4 * i], x[4 * i + 1], x[4 * i + 2], std::max(0.0, x[4 * i + 3])};
    model = canonicalModel(model);
    if (options.sharpen) power = std::min(2.0 * power, 8.0 * options.power);
  }
  model = best;
}

SampledError sampledError(const Target& target, const Model& input) {
  SampledError e;
  const Model model = canonicalModel(input);
  if (model.spheres.empty()) return e;
  std::vector<ElemGeom> geoms;
  for (const Elem& el : model.elems) geoms.push_back(makeGeom(model.spheres, el));
  for (const dvec3& p : target.points)
    e.ab = std::max(e.ab, std::abs(nearestAll(geoms, p, nullptr)));
  for (const BoundarySample& b :
       sampleModelBoundary(model, target.boundarySamples, target.seed + 1000))
    e.ba = std::max(e.ba, double(target.distance.distance(glm::vec3(boundaryPosition(geoms, b)))));
  return e;
}

}  // namespace spheremesh::detail
