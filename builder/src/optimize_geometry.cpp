// Geometry of the optimiser: the mutable sphere/element model, exact element distances in double
// with the weights of the nearest interpolated sphere, and the sample sets both ways.
//
// For an element with corners (c_k, r_k), the signed distance of a point p is
// d(p) = min_w |p - c(w)| - r(w) over the weights w of the element (DESIGN.md, "Exact geometry";
// the formulas of the runtime's primitive.cpp, here in double). By the envelope theorem the
// derivative of d with respect to c_k is -w_k n and with respect to r_k is -w_k, where w is the
// minimiser and n = unit(p - c(w)): the fit needs nothing else.
#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "optimize_internal.h"
#include "spheremesh/sampling.h"

namespace spheremesh::detail {
namespace {

using dvec3 = glm::dvec3;

dvec3 perpendicular(dvec3 u) {
  dvec3 other = std::abs(u.x) <= std::abs(u.y) && std::abs(u.x) <= std::abs(u.z) ? dvec3(1, 0, 0)
                : std::abs(u.y) <= std::abs(u.z)                                 ? dvec3(0, 1, 0)
                                                                                 : dvec3(0, 0, 1);
  return glm::normalize(glm::cross(u, other));
}

// Round cone of edge `k` (corners a, b) of g; the weights land on a and b.
ElemHit coneHit(const ElemGeom& g, int k, int a, int b, const dvec3& p) {
  ElemHit h;
  h.w = {0.0, 0.0, 0.0};
  const double L = g.length[k];
  if (L == 0.0) {
    // One end sphere holds the other: the primitive is that sphere.
    const int e = g.big[k];
    const dvec3 diff = p - g.c[e];
    const double len = glm::length(diff);
    h.n = len > 0.0 ? diff / len : dvec3(0, 0, 1);
    h.d = len - g.r[e];
    h.w[e] = 1.0;
    return h;
  }
  const dvec3 q = p - g.c[a];
  const dvec3& u = g.axis[k];
  const double x = glm::dot(q, u);
  const dvec3 radial = q - x * u;
  const double y = glm::length(radial);
  const double t = std::clamp((x + y * g.slope[k]) / L, 0.0, 1.0);
  const double dr = g.r[b] - g.r[a];
  const dvec3 diff = q - (t * L) * u;
  const double len = glm::length(diff);
  h.n = len > 0.0 ? diff / len : perpendicular(u);
  h.d = len - (g.r[a] + t * dr);
  h.w[a] = 1.0 - t;
  h.w[b] = t;
  return h;
}

constexpr int kEnds[3][2] = {{0, 1}, {1, 2}, {2, 0}};

// coneHit's distance alone: |p - c(t)| from |q|^2, x and t without forming the vectors.
double coneDistance(const ElemGeom& g, int k, int a, int b, const dvec3& p) {
  const double L = g.length[k];
  if (L == 0.0) return glm::length(p - g.c[g.big[k]]) - g.r[g.big[k]];
  const dvec3 q = p - g.c[a];
  const double x = glm::dot(q, g.axis[k]), qq = glm::dot(q, q);
  const double y = std::sqrt(std::max(0.0, qq - x * x));
  const double t = std::clamp((x + y * g.slope[k]) / L, 0.0, 1.0);
  const double tl = t * L;
  return std::sqrt(std::max(0.0, qq - 2.0 * tl * x + tl * tl)) - (g.r[a] + t * (g.r[b] - g.r[a]));
}

}  // namespace

double elemDistance(const ElemGeom& g, const dvec3& p) {
  if (g.n == 1) return glm::length(p - g.c[0]) - g.r[0];
  if (g.n == 2) return coneDistance(g, 0, 0, 1, p);
  bool use[3] = {true, true, true};
  if (g.plane) {
    const dvec3 q = p - g.c[0];
    const double h = glm::dot(g.m, q);
    const dvec3& n = h >= 0.0 ? g.nPlus : g.nMinus;
    const double lambda = std::abs(h) / g.sinPlane;
    const dvec3 x = q - lambda * n;
    const double w1 = glm::dot(g.dual1, x), w2 = glm::dot(g.dual2, x), w0 = 1.0 - w1 - w2;
    if (w0 >= 0.0 && w1 >= 0.0 && w2 >= 0.0)
      return lambda - (w0 * g.r[0] + w1 * g.r[1] + w2 * g.r[2]);
    use[0] = w2 < 0.0, use[1] = w0 < 0.0, use[2] = w1 < 0.0;
  }
  double best = INFINITY;
  for (int k = 0; k < 3; ++k)
    if (use[k]) best = std::min(best, coneDistance(g, k, kEnds[k][0], kEnds[k][1], p));
  return best;
}

void cleanElems(std::vector<Elem>& elems) {
  for (Elem& e : elems) {
    // Drop repeated corners, keeping the order of first appearance (orientation).
    std::array<uint32_t, 3> v{};
    uint8_t n = 0;
    for (int k = 0; k < e.n; ++k)
      if (std::find(v.begin(), v.begin() + n, e.v[k]) == v.begin() + n) v[n++] = e.v[k];
    e.n = n;
    e.v = v;
    for (int k = n; k < 3; ++k) e.v[k] = e.v[0];
  }
  auto key = [](const Elem& e) {
    std::array<uint32_t, 3> s{UINT32_MAX, UINT32_MAX, UINT32_MAX};
    for (int k = 0; k < e.n; ++k) s[k] = e.v[k];
    // Insertion sort of at most three (std::sort here trips GCC 12's -Warray-bounds).
    for (int a = 1; a < e.n; ++a)
      for (int b = a; b > 0 && s[b - 1] > s[b]; --b) std::swap(s[b - 1], s[b]);
    return s;
  };
  std::vector<Elem> out;
  std::vector<std::array<uint32_t, 3>> keys;
  // Larger elements first so a smaller one contained in a kept one is recognised.
  for (int size = 3; size >= 1; --size)
    for (const Elem& e : elems) {
      if (e.n != size) continue;
      const auto k = key(e);
      bool covered = false;
      for (size_t i = 0; i < out.size() && !covered; ++i) {
        const auto& o = keys[i];
        int found = 0;
        for (int a = 0; a < e.n; ++a)
          for (int b = 0; b < out[i].n; ++b)
            if (k[a] == o[b]) ++found;
        covered = found == e.n;
      }
      if (covered) continue;
      out.push_back(e);
      keys.push_back(k);
    }
  elems = std::move(out);
}

Model toModel(const SphereMesh& input) {
  const SphereMesh mesh = canonicalize(input);
  Model m;
  for (const Sphere& s : mesh.spheres)
    m.spheres.push_back(glm::dvec4(glm::dvec3(s.center), s.radius));
  std::vector<char> used(mesh.spheres.size(), 0);
  for (const Segment& s : mesh.segments) used[s.a] = used[s.b] = 1;
  for (const Triangle& t : mesh.triangles) used[t.a] = used[t.b] = used[t.c] = 1;
  for (uint32_t i = 0; i < mesh.spheres.size(); ++i)
    if (!used[i]) m.elems.push_back({1, {i, i, i}});
  for (const Segment& s : mesh.segments) m.elems.push_back({2, {s.a, s.b, s.a}});
  for (const Triangle& t : mesh.triangles) m.elems.push_back({3, {t.a, t.b, t.c}});
  return m;
}

SphereMesh toSphereMesh(const Model& model) {
  std::vector<uint32_t> index(model.spheres.size(), UINT32_MAX);
  SphereMesh raw;
  for (const Elem& e : model.elems)
    for (int k = 0; k < e.n; ++k)
      if (index[e.v[k]] == UINT32_MAX) index[e.v[k]] = 0;
  for (uint32_t i = 0; i < model.spheres.size(); ++i) {
    if (index[i] == UINT32_MAX) continue;
    index[i] = uint32_t(raw.spheres.size());
    const glm::dvec4& s = model.spheres[i];
    raw.spheres.push_back({glm::vec3(s), float(std::max(0.0, s.w))});
  }
  for (const Elem& e : model.elems) {
    if (e.n == 2) raw.segments.push_back({index[e.v[0]], index[e.v[1]]});
    if (e.n == 3) raw.triangles.push_back({index[e.v[0]], index[e.v[1]], index[e.v[2]]});
  }
  return canonicalize(raw);
}

Model collapseModel(const Model& model, uint32_t kept, uint32_t removed, const glm::dvec4& merged) {
  Model m = model;
  m.spheres[kept] = merged;
  for (Elem& e : m.elems)
    for (int k = 0; k < e.n; ++k)
      if (e.v[k] == removed) e.v[k] = kept;
  cleanElems(m.elems);
  m.spheres.erase(m.spheres.begin() + removed);
  for (Elem& e : m.elems)
    for (int k = 0; k < 3; ++k)
      if (e.v[k] > removed) --e.v[k];
  return m;
}

ElemGeom makeGeom(const std::vector<glm::dvec4>& spheres, const Elem& e) {
  ElemGeom g;
  g.n = e.n;
  g.v = e.v;
  for (int k = 0; k < 3; ++k) {
    const glm::dvec4& s = spheres[e.v[k < e.n ? k : 0]];
    g.c[k] = dvec3(s);
    g.r[k] = std::max(0.0, s.w);
  }
  dvec3 mean(0.0);
  for (int k = 0; k < e.n; ++k) mean += g.c[k];
  g.bc = mean / double(e.n);
  for (int k = 0; k < e.n; ++k) g.br = std::max(g.br, glm::length(g.c[k] - g.bc) + g.r[k]);
  for (int k = 0; k < (e.n == 3 ? 3 : e.n == 2 ? 1 : 0); ++k) {
    const int a = kEnds[k][0], b = kEnds[k][1];
    const dvec3 d = g.c[b] - g.c[a];
    const double L = glm::length(d), dr = g.r[b] - g.r[a];
    if (std::abs(dr) >= L) {
      g.big[k] = dr >= 0.0 ? b : a;
      continue;
    }
    g.length[k] = L;
    g.axis[k] = d / L;
    g.slope[k] = dr / std::sqrt((L - dr) * (L + dr));
  }
  if (e.n == 3) {
    const dvec3 e1 = g.c[1] - g.c[0], e2 = g.c[2] - g.c[0];
    const double g11 = glm::dot(e1, e1), g12 = glm::dot(e1, e2), g22 = glm::dot(e2, e2);
    const double det = g11 * g22 - g12 * g12;
    if (det > 1e-12 * g11 * g22 && det > 0.0) {
      const double i11 = g22 / det, i12 = -g12 / det, i22 = g11 / det;
      const double a = i11 * (g.r[0] - g.r[1]) + i12 * (g.r[0] - g.r[2]);
      const double b = i12 * (g.r[0] - g.r[1]) + i22 * (g.r[0] - g.r[2]);
      const dvec3 npar = a * e1 + b * e2;
      const double s2 = 1.0 - glm::dot(npar, npar);
      if (s2 > 1e-12) {
        g.plane = true;
        g.m = glm::normalize(glm::cross(e1, e2));
        g.sinPlane = std::sqrt(s2);
        g.nPlus = npar + g.sinPlane * g.m;
        g.nMinus = npar - g.sinPlane * g.m;
        g.dual1 = i11 * e1 + i12 * e2;
        g.dual2 = i12 * e1 + i22 * e2;
      }
    }
  }
  return g;
}

ElemHit closestOnElem(const ElemGeom& g, const dvec3& p) {
  if (g.n == 1) {
    ElemHit h;
    const dvec3 diff = p - g.c[0];
    const double len = glm::length(diff);
    h.n = len > 0.0 ? diff / len : dvec3(0, 0, 1);
    h.d = len - g.r[0];
    return h;
  }
  if (g.n == 2) return coneHit(g, 0, 0, 1, p);
  bool use[3] = {true, true, true};
  if (g.plane) {
    // Oblique projection along n+ (above the centre plane) or n- (below) onto the plane.
    const dvec3 q = p - g.c[0];
    const double h = glm::dot(g.m, q);
    const dvec3& n = h >= 0.0 ? g.nPlus : g.nMinus;
    const double lambda = std::abs(h) / g.sinPlane;
    const dvec3 x = q - lambda * n;
    const double w1 = glm::dot(g.dual1, x), w2 = glm::dot(g.dual2, x), w0 = 1.0 - w1 - w2;
    if (w0 >= 0.0 && w1 >= 0.0 && w2 >= 0.0) {
      ElemHit hit;
      hit.w = {w0, w1, w2};
      hit.n = n;
      hit.d = lambda - (w0 * g.r[0] + w1 * g.r[1] + w2 * g.r[2]);
      return hit;
    }
    // Convexity: only edges opposite a negative weight can hold the minimum.
    use[0] = w2 < 0.0, use[1] = w0 < 0.0, use[2] = w1 < 0.0;
  }
  ElemHit best;
  best.d = INFINITY;
  for (int k = 0; k < 3; ++k) {
    if (!use[k]) continue;
    const ElemHit h = coneHit(g, k, kEnds[k][0], kEnds[k][1], p);
    if (h.d < best.d) best = h;
  }
  return best;
}

dvec3 boundaryPosition(const std::vector<ElemGeom>& geoms, const BoundarySample& s) {
  const ElemGeom& g = geoms[s.elem];
  dvec3 c(0.0);
  double r = 0.0;
  for (int k = 0; k < g.n; ++k) {
    c += s.w[k] * g.c[k];
    r += s.w[k] * g.r[k];
  }
  return c + r * s.n;
}

Target makeTarget(const TriangleMesh& mesh, size_t samples, size_t boundarySamples, uint64_t seed,
                  size_t maxVertices) {
  Target t;
  t.mesh = &mesh;
  t.distance = TriangleMeshDistance(mesh);
  t.diagonal = std::max(1e-30, double(boundingBoxDiagonal(mesh)));
  t.boundarySamples = boundarySamples;
  t.seed = seed;
  std::vector<char> used(mesh.positions.size(), 0);
  for (const glm::uvec3& f : mesh.triangles) used[f[0]] = used[f[1]] = used[f[2]] = 1;
  const size_t usedCount = size_t(std::count(used.begin(), used.end(), 1));
  // Above the cap, an even stride through the vertices (deterministic, spread over the mesh).
  size_t taken = 0, seen = 0;
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    if (!used[i]) continue;
    if (usedCount <= maxVertices || (seen++ * maxVertices) / usedCount >= taken) {
      t.points.push_back(dvec3(mesh.positions[i]));
      ++taken;
    }
  }
  for (const SurfacePoint& s : sampleTriangleMesh(mesh, samples, seed))
    t.points.push_back(dvec3(s.position));
  return t;
}

size_t addWorstPoints(Target& target, const Model& input, size_t dense, size_t keep,
                      uint64_t seed) {
  const Model model = canonicalModel(input);
  std::vector<ElemGeom> geoms;
  for (const Elem& e : model.elems) geoms.push_back(makeGeom(model.spheres, e));
  if (geoms.empty() || keep == 0) return 0;
  std::vector<std::pair<double, size_t>> worst;  // |signed distance|, sample index
  const std::vector<SurfacePoint> samples = sampleTriangleMesh(*target.mesh, dense, seed);
  for (size_t i = 0; i < samples.size(); ++i) {
    const dvec3 p(samples[i].position);
    double best = INFINITY;
    for (const ElemGeom& g : geoms) {
      if (glm::length(p - g.bc) - g.br >= best) continue;
      best = std::min(best, elemDistance(g, p));
    }
    worst.push_back({std::abs(best), i});
  }
  const size_t n = std::min(keep, worst.size());
  std::partial_sort(worst.begin(), worst.begin() + n, worst.end(),
                    [](const auto& a, const auto& b) { return a.first > b.first; });
  for (size_t k = 0; k < n; ++k) target.points.push_back(dvec3(samples[worst[k].second].position));
  return n;
}

std::vector<BoundarySample> sampleParts(const std::vector<ElemGeom>& geoms,
                                        const std::vector<ElemGeom>& others, size_t count,
                                        uint64_t seed, double tolerance, int perPart) {
  // The boundary of the union is covered by the surfaces of its parts: the distinct corner
  // spheres, the lateral surfaces of the distinct edge cones and the tangent triangles of the
  // wedges (the decomposition of the runtime's sampleBoundary, done here on the optimiser's
  // double-precision elements so that each sample keeps its element, weights and normal).
  struct Part {
    uint32_t elem;
    uint8_t kind;  // 0 corner sphere, 1 edge cone, 2 tangent triangle n+, 3 tangent triangle n-
    uint8_t k;
    double area;
  };
  std::vector<Part> parts;
  std::vector<uint32_t> seenSpheres;
  std::vector<std::pair<uint32_t, uint32_t>> seenEdges;
  const int ends[3][2] = {{0, 1}, {1, 2}, {2, 0}};
  for (uint32_t e = 0; e < geoms.size(); ++e) {
    const ElemGeom& g = geoms[e];
    for (uint8_t k = 0; k < g.n; ++k) {
      if (std::find(seenSpheres.begin(), seenSpheres.end(), g.v[k]) != seenSpheres.end()) continue;
      seenSpheres.push_back(g.v[k]);
      if (g.r[k] > 0.0) parts.push_back({e, 0, k, 4.0 * M_PI * g.r[k] * g.r[k]});
    }
    for (uint8_t k = 0; k < (g.n == 3 ? 3 : g.n == 2 ? 1 : 0); ++k) {
      const int a = ends[k][0], b = ends[k][1];
      const std::pair<uint32_t, uint32_t> edge = std::minmax(g.v[a], g.v[b]);
      if (std::find(seenEdges.begin(), seenEdges.end(), edge) != seenEdges.end()) continue;
      seenEdges.push_back(edge);
      if (g.length[k] == 0.0) continue;
      const double c = (g.r[b] - g.r[a]) / g.length[k], sn = std::sqrt(std::max(0.0, 1 - c * c));
      parts.push_back({e, 1, k, M_PI * (g.r[a] + g.r[b]) * sn * g.length[k] * sn});
    }
    if (g.plane)
      for (uint8_t side = 0; side < 2; ++side) {
        const dvec3& n = side == 0 ? g.nPlus : g.nMinus;
        const dvec3 p0 = g.c[0] + g.r[0] * n, p1 = g.c[1] + g.r[1] * n, p2 = g.c[2] + g.r[2] * n;
        parts.push_back({e, uint8_t(2 + side), 0, 0.5 * glm::length(glm::cross(p1 - p0, p2 - p0))});
      }
  }
  std::vector<BoundarySample> out;
  double total = 0.0;
  std::vector<double> cumulative;
  for (const Part& p : parts) cumulative.push_back(total += p.area);
  if (!(total > 0.0)) return out;
  Rng rng(seed);
  auto hidden = [&](const dvec3& x, const std::vector<ElemGeom>& set) {
    for (const ElemGeom& g : set) {
      if (glm::length(x - g.bc) - g.br >= -tolerance) continue;
      if (elemDistance(g, x) < -tolerance) return true;
    }
    return false;
  };
  auto draw = [&](const Part& part) {
    const ElemGeom& g = geoms[part.elem];
    BoundarySample b;
    b.elem = part.elem;
    b.w = {0.0, 0.0, 0.0};
    if (part.kind == 0) {
      const double z = 2.0 * rng.uniform() - 1.0, phi = 2.0 * M_PI * rng.uniform();
      const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
      b.w[part.k] = 1.0;
      b.n = dvec3(rho * std::cos(phi), rho * std::sin(phi), z);
    } else if (part.kind == 1) {
      const int a = ends[part.k][0], bb = ends[part.k][1];
      const double r0 = g.r[a], r1 = g.r[bb], u = rng.uniform();
      // Density proportional to the radius of the tangent circle, r(t), by inverse CDF.
      double t = u;
      if (std::abs(r1 - r0) > 1e-12 * (r0 + r1))
        t = (std::sqrt(r0 * r0 + u * (r1 * r1 - r0 * r0)) - r0) / (r1 - r0);
      const double c = (r1 - r0) / g.length[part.k], sn = std::sqrt(std::max(0.0, 1 - c * c));
      const dvec3 axis = g.axis[part.k], e1 = perpendicular(axis), e2 = glm::cross(axis, e1);
      const double phi = 2.0 * M_PI * rng.uniform();
      b.w[a] = 1.0 - t;
      b.w[bb] = t;
      b.n = -c * axis + sn * (std::cos(phi) * e1 + std::sin(phi) * e2);
    } else {
      double u = rng.uniform(), v = rng.uniform();
      if (u + v > 1.0) u = 1.0 - u, v = 1.0 - v;
      b.w = {1.0 - u - v, u, v};
      b.n = part.kind == 2 ? g.nPlus : g.nMinus;
    }
    const dvec3 x = boundaryPosition(geoms, b);
    if (!hidden(x, geoms) && !hidden(x, others)) out.push_back(b);
  };
  for (const Part& part : parts)
    for (int k = 0; k < perPart; ++k) draw(part);
  for (size_t tries = 0; tries < 20 * count && out.size() < count; ++tries) {
    const double pick = rng.uniform() * total;
    const size_t i = std::min(
        parts.size() - 1,
        size_t(std::upper_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin()));
    draw(parts[i]);
  }
  return out;
}

std::vector<BoundarySample> sampleModelBoundary(const Model& model, size_t count, uint64_t seed) {
  std::vector<ElemGeom> geoms;
  geoms.reserve(model.elems.size());
  for (const Elem& e : model.elems) geoms.push_back(makeGeom(model.spheres, e));
  dvec3 lo(INFINITY), hi(-INFINITY);
  for (const ElemGeom& g : geoms) lo = glm::min(lo, g.bc - g.br), hi = glm::max(hi, g.bc + g.br);
  // The runtime's boundary sampler (and so the assessment) calls a point hidden only when it is
  // deeper than 1e-5 of the diagonal; a stricter test here leaves near-tangent surfaces that the
  // assessment counts unsampled, and the search then grows spikes there that it cannot see.
  const double tol = geoms.empty() ? 0.0 : 1e-5 * glm::length(hi - lo);
  return sampleParts(geoms, {}, count, seed, tol);
}

double partwiseMaxDistance(const Target& target, const Model& input, int perPart, uint64_t seed) {
  const Model model = canonicalModel(input);
  std::vector<ElemGeom> geoms;
  for (const Elem& e : model.elems) geoms.push_back(makeGeom(model.spheres, e));
  if (geoms.empty()) return 0.0;
  dvec3 lo(INFINITY), hi(-INFINITY);
  for (const ElemGeom& g : geoms) lo = glm::min(lo, g.bc - g.br), hi = glm::max(hi, g.bc + g.br);
  double worst = 0.0;
  for (const BoundarySample& b :
       sampleParts(geoms, {}, 0, seed, 1e-5 * glm::length(hi - lo), perPart))
    worst =
        std::max(worst, double(target.distance.distance(glm::vec3(boundaryPosition(geoms, b)))));
  return worst;
}

Model canonicalModel(const Model& model) {
  return toModel(toSphereMesh(model));
}

double nearestAll(const std::vector<ElemGeom>& geoms, const glm::dvec3& p, uint32_t* which,
                  const std::vector<char>* skip, double bound) {
  double best = bound;
  uint32_t arg = UINT32_MAX;
  for (uint32_t e = 0; e < geoms.size(); ++e) {
    if (skip && (*skip)[e]) continue;
    const ElemGeom& g = geoms[e];
    if (glm::length(p - g.bc) - g.br >= best) continue;
    const double d = elemDistance(g, p);
    if (d < best) best = d, arg = e;
  }
  if (which) *which = arg;
  return best;
}

Measured measureModel(const Target& target, const Model& model, uint64_t seed) {
  Measured s;
  s.model = canonicalModel(model);
  for (const Elem& e : s.model.elems) s.geoms.push_back(makeGeom(s.model.spheres, e));
  s.pointD.resize(target.points.size());
  s.pointElem.resize(target.points.size());
  for (size_t i = 0; i < target.points.size(); ++i)
    s.pointD[i] = nearestAll(s.geoms, target.points[i], &s.pointElem[i]);
  s.bSample = sampleModelBoundary(s.model, target.boundarySamples, seed);
  for (const BoundarySample& b : s.bSample) {
    const glm::dvec3 pos = boundaryPosition(s.geoms, b);
    s.bPos.push_back(pos);
    s.bD.push_back(target.distance.distance(glm::vec3(pos)));
    s.bElem.push_back(b.elem);
  }
  return s;
}

Score scoreOf(const Measured& s) {
  Score sc;
  for (double d : s.pointD) sc.addA(d);
  for (double d : s.bD) sc.addB(d);
  return sc;
}

Score evaluateMove(const Target& target, const Measured& s, const std::vector<glm::dvec4>& spheres,
                   const std::vector<char>& removed, const std::vector<Elem>& addedElems,
                   size_t newSamples, uint64_t seed) {
  std::vector<ElemGeom> added;
  for (const Elem& e : addedElems) added.push_back(makeGeom(spheres, e));
  // One sphere around every added element: most points are farther from it than from the
  // solid, and skip the added elements at once. (No elements added, no sphere: the box would be
  // empty and its centre inf - inf.)
  dvec3 allC(0.0);
  double allR = -INFINITY;
  if (!added.empty()) {
    dvec3 lo(INFINITY), hi(-INFINITY);
    for (const ElemGeom& g : added) lo = glm::min(lo, g.bc - g.br), hi = glm::max(hi, g.bc + g.br);
    allC = 0.5 * (lo + hi);
    allR = 0.0;
    for (const ElemGeom& g : added) allR = std::max(allR, glm::length(g.bc - allC) + g.br);
  }
  Score sc;
  for (size_t i = 0; i < target.points.size(); ++i) {
    const dvec3& p = target.points[i];
    const bool lost = removed[s.pointElem[i]];
    double d = lost ? INFINITY : s.pointD[i];
    if (!added.empty() && glm::length(p - allC) - allR < d)
      for (const ElemGeom& g : added) {
        if (glm::length(p - g.bc) - g.br >= d) continue;
        d = std::min(d, elemDistance(g, p));
      }
    if (lost) d = std::min(d, nearestAll(s.geoms, p, nullptr, &removed, d));
    if (lost || d != s.pointD[i]) sc.local = std::max(sc.local, std::abs(d));
    sc.addA(d);
  }
  const double tol = 1e-5 * target.diagonal;
  for (size_t i = 0; i < s.bPos.size(); ++i) {
    if (removed[s.bElem[i]]) continue;
    bool hidden = false;
    if (!added.empty() && glm::length(s.bPos[i] - allC) - allR < -tol)
      for (const ElemGeom& g : added) {
        if (glm::length(s.bPos[i] - g.bc) - g.br >= -tol) continue;
        if (elemDistance(g, s.bPos[i]) < -tol) {
          hidden = true;
          break;
        }
      }
    if (!hidden) sc.addB(s.bD[i]);
  }
  if (!added.empty()) {
    // The new elements' boundary, minus what the kept elements hold.
    std::vector<ElemGeom> kept;
    kept.reserve(s.geoms.size());
    for (size_t e = 0; e < s.geoms.size(); ++e)
      if (!removed[e]) kept.push_back(s.geoms[e]);
    for (const BoundarySample& b : sampleParts(added, kept, newSamples, seed, tol)) {
      const double d = target.distance.distance(glm::vec3(boundaryPosition(added, b)));
      sc.local = std::max(sc.local, d);
      sc.addB(d);
    }
  }
  return sc;
}

}  // namespace spheremesh::detail
