// Primitive-pair and shape-pair queries (see pair_query.h for the method and its sources).
//
// The candidate enumeration runs in double: the three-term candidates solve a 2x2 Gram system
// that is ill-conditioned for thin configurations, and F is compared across candidates whose
// values may differ by little.

#include "spheremesh/pair_query.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>

#include <glm/geometric.hpp>

namespace spheremesh {
namespace {

using dvec3 = glm::dvec3;

constexpr float kInf = std::numeric_limits<float>::infinity();

// A unit vector perpendicular to unit @p u.
dvec3 perpendicular(dvec3 u) {
  dvec3 other = std::abs(u.x) <= std::abs(u.y) && std::abs(u.x) <= std::abs(u.z) ? dvec3(1, 0, 0)
                : std::abs(u.y) <= std::abs(u.z)                                 ? dvec3(0, 1, 0)
                                                                                 : dvec3(0, 0, 1);
  return glm::normalize(glm::cross(u, other));
}

// The candidate search of pair_query.h on the Minkowski-difference spheres (c_k, r_k).
constexpr int kMaxTerms = 24;  // 3 corners x 8 (a box as eight points)

struct Minimax {
  std::array<dvec3, kMaxTerms> c;
  std::array<double, kMaxTerms> r;
  std::array<uint8_t, kMaxTerms> ia, ib;
  int count = 0;
  double best = INFINITY;
  dvec3 bestN{0, 0, 1};

  double F(dvec3 n) const {
    double m = -INFINITY;
    for (int k = 0; k < count; ++k) m = std::max(m, glm::dot(c[k], n) + r[k]);
    return m;
  }
  void consider(dvec3 n) {
    double v = F(n);
    if (v < best) best = v, bestN = n;
  }
  void run() {
    double scale = 0.0;
    for (int k = 0; k < count; ++k) scale = std::max(scale, glm::length(c[k]) + std::abs(r[k]));
    const double tiny = 1e-12 * std::max(scale, 1e-30);
    for (int k = 0; k < count; ++k) {
      double len = glm::length(c[k]);
      if (len > tiny) consider(-c[k] / len);
    }
    // Two active terms: on the circle e . n = delta (e = c_k - c_l, delta = r_l - r_k), the
    // minimiser of c_k . n is alpha e^ - sqrt(1 - alpha^2) (c_k's part normal to e)^.
    for (int k = 0; k < count; ++k)
      for (int l = k + 1; l < count; ++l) {
        dvec3 e = c[k] - c[l];
        double le = glm::length(e), delta = r[l] - r[k];
        if (!(le > std::abs(delta) + tiny)) continue;
        dvec3 eh = e / le;
        double alpha = delta / le;
        dvec3 pc = c[k] - glm::dot(c[k], eh) * eh;
        double lp = glm::length(pc);
        dvec3 w = lp > tiny ? -pc / lp : perpendicular(eh);
        consider(alpha * eh + std::sqrt(std::max(0.0, 1.0 - alpha * alpha)) * w);
      }
    // Three active terms: n . e1 = d1, n . e2 = d2, |n| = 1: n = n_par +- sqrt(1 - |n_par|^2) m.
    for (int k = 0; k < count; ++k)
      for (int l = k + 1; l < count; ++l)
        for (int m = l + 1; m < count; ++m) {
          dvec3 e1 = c[k] - c[l], e2 = c[k] - c[m];
          double d1 = r[l] - r[k], d2 = r[m] - r[k];
          dvec3 cr = glm::cross(e1, e2);
          double det = glm::dot(cr, cr);
          double g11 = glm::dot(e1, e1), g12 = glm::dot(e1, e2), g22 = glm::dot(e2, e2);
          if (!(det > 1e-14 * g11 * g22) || det == 0.0) continue;
          double a = (g22 * d1 - g12 * d2) / det, b = (g11 * d2 - g12 * d1) / det;
          dvec3 npar = a * e1 + b * e2;
          double s2 = 1.0 - glm::dot(npar, npar);
          if (s2 < 0.0) continue;
          dvec3 mh = cr / std::sqrt(det);
          double s = std::sqrt(s2);
          consider(npar + s * mh);
          consider(npar - s * mh);
        }
    if (!std::isfinite(best)) consider(dvec3(0, 0, 1));  // concentric spheres
  }

  // Witness weights (KKT: at the minimiser, sum lambda_k c_k = -mu n over the active terms,
  // lambda in the simplex). The candidate that won may not name the whole active set (ties
  // between candidates at the same n), so the active set is recomputed at n, and lambda is the
  // barycentric position of the origin in the convex hull of the active centres projected along
  // n: a point, a segment or a triangle of at most nine projected points, whichever holds it.
  struct Weights {
    std::array<int, 3> k{0, 0, 0};
    std::array<double, 3> w{1, 0, 0};
    int size = 1;
  };
  Weights weights() const {
    const dvec3 n = bestN, e1 = perpendicular(n), e2 = glm::cross(n, e1);
    double scale = 0.0;
    for (int k = 0; k < count; ++k) scale = std::max(scale, glm::length(c[k]) + std::abs(r[k]));
    const double tol = 1e-9 * std::max(scale, 1e-30);
    std::array<int, kMaxTerms> act;
    std::array<glm::dvec2, kMaxTerms> q;
    int m = 0;
    for (int k = 0; k < count; ++k)
      if (glm::dot(c[k], n) + r[k] >= best - tol) {
        act[m] = k;
        q[m] = {glm::dot(c[k], e1), glm::dot(c[k], e2)};
        ++m;
      }
    Weights out;
    double residual = INFINITY;
    auto offer = [&](double res, Weights w) {
      if (res < residual - tol) residual = res, out = w;
    };
    for (int i = 0; i < m; ++i) offer(glm::length(q[i]), {{act[i], 0, 0}, {1, 0, 0}, 1});
    for (int i = 0; i < m; ++i)
      for (int j = i + 1; j < m; ++j) {
        glm::dvec2 d = q[j] - q[i];
        double den = glm::dot(d, d);
        if (!(den > 0)) continue;
        double t = std::clamp(-glm::dot(q[i], d) / den, 0.0, 1.0);
        offer(glm::length(q[i] + t * d), {{act[i], act[j], 0}, {1 - t, t, 0}, 2});
      }
    for (int i = 0; i < m; ++i)
      for (int j = i + 1; j < m; ++j)
        for (int l = j + 1; l < m; ++l) {
          glm::dvec2 a = q[j] - q[i], b = q[l] - q[i];
          double det = a.x * b.y - a.y * b.x;
          if (!(std::abs(det) > 0)) continue;
          double u = (-q[i].x * b.y + q[i].y * b.x) / det, v = (-a.x * q[i].y + a.y * q[i].x) / det;
          if (u < 0 || v < 0 || u + v > 1) continue;
          offer(0.0, {{act[i], act[j], act[l]}, {1 - u - v, u, v}, 3});
        }
    return out;
  }
};

PairDistance minimaxDistance(std::span<const Sphere> a, std::span<const Sphere> b) {
  Minimax mm;
  for (size_t i = 0; i < a.size(); ++i)
    for (size_t j = 0; j < b.size(); ++j) {
      mm.c[mm.count] = dvec3(a[i].center) - dvec3(b[j].center);
      mm.r[mm.count] = double(a[i].radius) + double(b[j].radius);
      mm.ia[mm.count] = uint8_t(i);
      mm.ib[mm.count] = uint8_t(j);
      ++mm.count;
    }
  mm.run();
  const Minimax::Weights w = mm.weights();
  dvec3 pa(0.0), pb(0.0);
  const dvec3 n = mm.bestN;
  for (int s = 0; s < w.size; ++s) {
    const Sphere& sa = a[mm.ia[w.k[s]]];
    const Sphere& sb = b[mm.ib[w.k[s]]];
    pa += w.w[s] * (dvec3(sa.center) + double(sa.radius) * n);
    pb += w.w[s] * (dvec3(sb.center) - double(sb.radius) * n);
  }
  PairDistance out;
  out.distance = float(-mm.best);
  out.normal = glm::vec3(n);
  out.pointA = glm::vec3(pa);
  out.pointB = glm::vec3(pb);
  return out;
}

// Sphere (c, r) as B against primitive A: the exact point distance.
PairDistance sphereAsB(const Primitive& a, const Sphere& s) {
  ClosestPoint cp = closest(a, s.center);
  PairDistance out;
  out.distance = cp.distance - s.radius;
  out.normal = cp.normal;
  out.pointA = cp.point;
  out.pointB = s.center - s.radius * cp.normal;
  return out;
}

PairDistance flip(PairDistance d) {
  std::swap(d.pointA, d.pointB);
  d.normal = -d.normal;
  return d;
}

// Primitive b as seen from A's frame (bToA maps b's frame to A's).
struct Placed {
  const Primitive* prim;
  Transform bToA;
  std::array<Sphere, 3> corners;  // in A's frame
  int count;
};

Placed place(const Primitive& b, const Transform& bToA) {
  return {&b, bToA, transformCorners(b, bToA), b.cornerCount};
}

// Signed distance of a (A's frame) and placed b, in A's frame.
PairDistance pairInA(const Primitive& a, const Placed& b) {
  if (b.count == 1) return sphereAsB(a, b.corners[0]);
  if (a.cornerCount == 1) {
    // A's sphere in b's own frame, where b's exact point distance applies.
    const Transform aToB = inverse(b.bToA);
    const Sphere sa{toWorld(aToB, a.corners[0].center), a.corners[0].radius * aToB.scale};
    PairDistance d = flip(sphereAsB(*b.prim, sa));
    d.distance *= b.bToA.scale;
    d.pointA = toWorld(b.bToA, d.pointA);
    d.pointB = toWorld(b.bToA, d.pointB);
    d.normal = b.bToA.rotation * d.normal;
    return d;
  }
  return minimaxDistance(cornerSpheres(a), {b.corners.data(), size_t(b.count)});
}

// Contacts of a and placed b in A's frame (see primitiveContacts()).
size_t contactsInA(const Primitive& a, const Placed& b, float margin, uint32_t ia, uint32_t ib,
                   std::vector<Contact>& out) {
  PairDistance main = pairInA(a, b);
  if (!(main.distance < margin)) return 0;
  const size_t before = out.size();
  out.push_back({main.pointA, main.pointB, main.normal, -main.distance, ia, ib});
  constexpr float kCos30 = 0.8660254f;
  const float size = std::max(a.boundingSphere.radius, 1e-30f);
  auto addIfNew = [&](const PairDistance& d) {
    if (!(d.distance < margin) || glm::dot(d.normal, main.normal) < kCos30) return;
    for (size_t i = before; i < out.size(); ++i)
      if (glm::length(out[i].pointA - d.pointA) < 1e-3f * size) return;
    out.push_back({d.pointA, d.pointB, d.normal, -d.distance, ia, ib});
  };
  if (b.count > 1)
    for (int j = 0; j < b.count; ++j) addIfNew(sphereAsB(a, b.corners[j]));
  if (a.cornerCount > 1) {
    const Transform aToB = inverse(b.bToA);
    for (int i = 0; i < a.cornerCount; ++i) {
      const Sphere s{toWorld(aToB, a.corners[i].center), a.corners[i].radius * aToB.scale};
      PairDistance d = flip(sphereAsB(*b.prim, s));
      d.distance *= b.bToA.scale;
      d.pointA = toWorld(b.bToA, d.pointA);
      d.pointB = toWorld(b.bToA, d.pointB);
      d.normal = b.bToA.rotation * d.normal;
      addIfNew(d);
    }
  }
  return out.size() - before;
}

// A lower bound of the signed distance between anything in box a and anything in box b: the gap
// when apart, minus the smallest overlap extent (the boxes' translation distance) otherwise.
inline float boxLowerBound(const Aabb& a, const Aabb& b) {
  const glm::vec3 gap = glm::max(a.min - b.max, b.min - a.max);
  const float most = std::max(gap.x, std::max(gap.y, gap.z));
  if (most <= 0.0f) return most;
  const glm::vec3 g = glm::max(gap, glm::vec3(0.0f));
  return std::sqrt(glm::dot(g, g));
}

// Calls visit(itemA, itemB) for every pair of items whose boxes (B's mapped by bToA) have a
// lower bound not above @p bound (which visit may lower); stops when visit returns false.
template <class Visit>
bool dualTraverse(const Bvh& A, const Bvh& B, const Transform& bToA, const float& bound,
                  Visit&& visit) {
  if (A.empty() || B.empty()) return true;
  struct Pair {
    uint32_t a, b;
  };
  Pair stack[4 * Bvh::kMaxDepth + 8];
  int top = 0;
  stack[top++] = {0, 0};
  while (top > 0) {
    const Pair p = stack[--top];
    const Bvh::Node& na = A.nodes()[p.a];
    const Bvh::Node& nb = B.nodes()[p.b];
    if (boxLowerBound(na.box, transformBox(bToA, nb.box)) > bound) continue;
    if (na.leaf() && nb.leaf()) {
      for (uint32_t j = nb.offset; j < nb.offset + nb.count; ++j) {
        const Aabb boxB = transformBox(bToA, B.itemBoxes()[j]);
        for (uint32_t i = na.offset; i < na.offset + na.count; ++i)
          if (boxLowerBound(A.itemBoxes()[i], boxB) <= bound && !visit(A.items()[i], B.items()[j]))
            return false;
      }
      continue;
    }
    // Split the larger node (or the one that is not a leaf).
    const bool splitA =
        !na.leaf() &&
        (nb.leaf() || na.box.surfaceArea() >= nb.box.surfaceArea() * bToA.scale * bToA.scale);
    if (splitA) {
      stack[top++] = {na.offset, p.b};
      stack[top++] = {p.a + 1, p.b};
    } else {
      stack[top++] = {p.a, nb.offset};
      stack[top++] = {p.a, p.b + 1};
    }
  }
  return true;
}

// Calls visit(item) for every item of A whose box has a lower bound against @p box not above
// @p bound; stops when visit returns false.
template <class Visit>
bool singleTraverse(const Bvh& A, const Aabb& box, const float& bound, Visit&& visit) {
  if (A.empty()) return true;
  uint32_t stack[Bvh::kMaxDepth + 2];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Bvh::Node& n = A.nodes()[stack[--top]];
    if (boxLowerBound(n.box, box) > bound) continue;
    if (n.leaf()) {
      for (uint32_t i = n.offset; i < n.offset + n.count; ++i)
        if (boxLowerBound(A.itemBoxes()[i], box) <= bound && !visit(A.items()[i])) return false;
      continue;
    }
    stack[top++] = n.offset;
    stack[top++] = uint32_t(&n - A.nodes().data()) + 1;
  }
  return true;
}

PairDistance toWorld(const Transform& t, PairDistance d) {
  d.distance *= t.scale;
  d.pointA = spheremesh::toWorld(t, d.pointA);
  d.pointB = spheremesh::toWorld(t, d.pointB);
  d.normal = t.rotation * d.normal;
  return d;
}

void toWorld(const Transform& t, std::vector<Contact>& out, size_t from) {
  for (size_t i = from; i < out.size(); ++i) {
    Contact& c = out[i];
    c.depth *= t.scale;
    c.pointA = spheremesh::toWorld(t, c.pointA);
    c.pointB = spheremesh::toWorld(t, c.pointB);
    c.normal = t.rotation * c.normal;
  }
}

Aabb cornerBox(const std::array<Sphere, 3>& corners, int count) {
  Aabb box;
  for (int i = 0; i < count; ++i) box.grow(sphereBox(corners[i].center, corners[i].radius));
  return box;
}

}  // namespace

std::array<Sphere, 3> transformCorners(const Primitive& prim, const Transform& t) {
  std::array<Sphere, 3> out{};
  for (int i = 0; i < prim.cornerCount; ++i)
    out[i] = {spheremesh::toWorld(t, prim.corners[i].center), prim.corners[i].radius * t.scale};
  return out;
}

PairDistance hullDistance(std::span<const Sphere> a, std::span<const Sphere> b) {
  assert(!a.empty() && !b.empty() && a.size() * b.size() <= size_t(kMaxTerms));
  return minimaxDistance(a, b);
}

PairDistance pairDistance(const Primitive& a, const Primitive& b) {
  if (b.cornerCount == 1) return sphereAsB(a, b.corners[0]);
  if (a.cornerCount == 1) return flip(sphereAsB(b, a.corners[0]));
  return minimaxDistance(cornerSpheres(a), cornerSpheres(b));
}

size_t primitiveContacts(const Primitive& a, const Primitive& b, float margin,
                         std::vector<Contact>& out) {
  return contactsInA(a, place(b, Transform{}), margin, 0, 0, out);
}

bool overlaps(const ShapeInstance& shape, const Primitive& query) {
  const Shape& s = *shape.shape;
  const Placed q = place(query, inverse(shape.transform));
  const float bound = 0.0f;
  return !singleTraverse(s.bvh(), cornerBox(q.corners, q.count), bound, [&](uint32_t i) {
    return !(pairInA(s.primitives()[i], q).distance < 0.0f);
  });
}

std::optional<ShapeDistance> distance(const ShapeInstance& shape, const Primitive& query,
                                      float maxDistance) {
  const Shape& s = *shape.shape;
  const Placed q = place(query, inverse(shape.transform));
  float bound = maxDistance / shape.transform.scale;
  ShapeDistance best;
  best.pair.distance = kInf;
  singleTraverse(s.bvh(), cornerBox(q.corners, q.count), bound, [&](uint32_t i) {
    PairDistance d = pairInA(s.primitives()[i], q);
    if (d.distance <= bound && d.distance < best.pair.distance) {
      best.pair = d;
      best.primitiveA = i;
      best.primitiveB = 0;
      bound = d.distance;
    }
    return true;
  });
  if (best.primitiveA == UINT32_MAX) return std::nullopt;
  best.pair = toWorld(shape.transform, best.pair);
  return best;
}

size_t contacts(const ShapeInstance& shape, const Primitive& query, float margin,
                std::vector<Contact>& out) {
  const Shape& s = *shape.shape;
  const Placed q = place(query, inverse(shape.transform));
  const float bound = margin / shape.transform.scale;
  const size_t before = out.size();
  singleTraverse(s.bvh(), cornerBox(q.corners, q.count), bound, [&](uint32_t i) {
    contactsInA(s.primitives()[i], q, bound, i, 0, out);
    return true;
  });
  toWorld(shape.transform, out, before);
  return out.size() - before;
}

bool overlaps(const ShapeInstance& a, const ShapeInstance& b) {
  const Transform bToA = inverse(a.transform) * b.transform;
  const auto& pa = a.shape->primitives();
  const auto& pb = b.shape->primitives();
  const float bound = 0.0f;
  return !dualTraverse(a.shape->bvh(), b.shape->bvh(), bToA, bound, [&](uint32_t i, uint32_t j) {
    return !(pairInA(pa[i], place(pb[j], bToA)).distance < 0.0f);
  });
}

std::optional<ShapeDistance> distance(const ShapeInstance& a, const ShapeInstance& b,
                                      float maxDistance) {
  const Transform bToA = inverse(a.transform) * b.transform;
  const auto& pa = a.shape->primitives();
  const auto& pb = b.shape->primitives();
  float bound = maxDistance / a.transform.scale;
  ShapeDistance best;
  best.pair.distance = kInf;
  dualTraverse(a.shape->bvh(), b.shape->bvh(), bToA, bound, [&](uint32_t i, uint32_t j) {
    PairDistance d = pairInA(pa[i], place(pb[j], bToA));
    if (d.distance <= bound && d.distance < best.pair.distance) {
      best = {d, i, j};
      bound = d.distance;
    }
    return true;
  });
  if (best.primitiveA == UINT32_MAX) return std::nullopt;
  best.pair = toWorld(a.transform, best.pair);
  return best;
}

size_t contacts(const ShapeInstance& a, const ShapeInstance& b, float margin,
                std::vector<Contact>& out) {
  const Transform bToA = inverse(a.transform) * b.transform;
  const auto& pa = a.shape->primitives();
  const auto& pb = b.shape->primitives();
  const float bound = margin / a.transform.scale;
  const size_t before = out.size();
  dualTraverse(a.shape->bvh(), b.shape->bvh(), bToA, bound, [&](uint32_t i, uint32_t j) {
    contactsInA(pa[i], place(pb[j], bToA), bound, i, j, out);
    return true;
  });
  toWorld(a.transform, out, before);
  return out.size() - before;
}

void reduceContacts(std::vector<Contact>& contacts, size_t maxPoints) {
  if (contacts.size() <= maxPoints) return;
  if (maxPoints == 0) {
    contacts.clear();
    return;
  }
  // Deepest first, then farthest-point selection (the spread keeps a solver's lever arms).
  auto deepest =
      std::max_element(contacts.begin(), contacts.end(),
                       [](const Contact& x, const Contact& y) { return x.depth < y.depth; });
  std::iter_swap(contacts.begin(), deepest);
  std::vector<float> gap(contacts.size(), kInf);
  for (size_t kept = 1; kept < maxPoints; ++kept) {
    size_t pick = kept;
    float far = -1.0f;
    for (size_t i = kept; i < contacts.size(); ++i) {
      const glm::vec3 d = contacts[i].pointA - contacts[kept - 1].pointA;
      gap[i] = std::min(gap[i], glm::dot(d, d));
      if (gap[i] > far) far = gap[i], pick = i;
    }
    std::swap(contacts[kept], contacts[pick]);
    std::swap(gap[kept], gap[pick]);
  }
  contacts.resize(maxPoints);
}

}  // namespace spheremesh
