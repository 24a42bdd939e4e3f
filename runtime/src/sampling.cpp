// Area-uniform sampling of triangle meshes and of sphere-mesh boundaries. The boundary method
// replaces the seed paper's (section 5, after Tkach et al. 2016) element-then-sphere-then-
// project heuristic, whose density depends on how elements overlap, by rejection sampling of
// the part surfaces, whose density is uniform by area by construction.
#include "spheremesh/sampling.h"
#include "parallel.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <thread>
#include <tuple>

#include <glm/geometric.hpp>

namespace spheremesh {

namespace {

uint64_t splitmix64(uint64_t& x) {
  uint64_t z = (x += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

uint64_t rotl(uint64_t x, int k) {
  return (x << k) | (x >> (64 - k));
}

using dvec3 = glm::dvec3;

using detail::parallelFor;

// Index of the entry of a cumulative table (strictly increasing where the weight is > 0) that
// u in [0, total) falls into; zero-weight entries are never returned.
size_t pick(const std::vector<double>& cumulative, double u) {
  const size_t i =
      size_t(std::upper_bound(cumulative.begin(), cumulative.end(), u) - cumulative.begin());
  // u < total, so i < size; the clamp guards the u == total rounding case.
  return std::min(i, cumulative.size() - 1);
}

// Uniform barycentric point (Osada et al. 2002, "Shape distributions", section 4.2).
dvec3 uniformInTriangle(const dvec3& a, const dvec3& b, const dvec3& c, double u1, double u2) {
  const double s = std::sqrt(u1);
  return (1.0 - s) * a + (s * (1.0 - u2)) * b + (s * u2) * c;
}

// Uniform direction on the unit sphere (Archimedes: z is uniform on [-1, 1]).
dvec3 uniformDirection(double u1, double u2) {
  const double z = 1.0 - 2.0 * u1;
  const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
  const double phi = 2.0 * std::numbers::pi * u2;
  return {rho * std::cos(phi), rho * std::sin(phi), z};
}

// Two unit vectors completing unit @p u to a right-handed orthonormal basis (Duff et al. 2017,
// "Building an orthonormal basis, revisited": continuous except at one sign flip).
void basis(const dvec3& u, dvec3& e1, dvec3& e2) {
  const double sign = std::copysign(1.0, u.z);
  const double a = -1.0 / (sign + u.z);
  const double b = u.x * u.y * a;
  e1 = {1.0 + sign * u.x * u.x * a, sign * b, -sign * u.x};
  e2 = {b, sign + u.y * u.y * a, -u.y};
}

// A part of the boundary cover: a sphere, the lateral surface of a round cone between its
// tangent circles, or a flat triangle.
struct Part {
  enum class Kind { Sphere, ConeSide, Triangle } kind;
  uint32_t primitive;  // A primitive whose boundary holds the part (SurfacePoint::element).
  double area;
  // Sphere: a = centre, r0 = radius. ConeSide: a = c0, b = c1, r0, r1, e1/e2/u frame, sinA,
  // cosA. Triangle: a, b, c corners, normal.
  dvec3 a, b, c, normal, u, e1, e2;
  double r0 = 0.0, r1 = 0.0, sinA = 0.0, cosA = 0.0;
};

Part spherePart(const Sphere& s, uint32_t primitive) {
  Part p{};
  p.kind = Part::Kind::Sphere;
  p.primitive = primitive;
  p.a = dvec3(s.center);
  p.r0 = s.radius;
  p.area = 4.0 * std::numbers::pi * p.r0 * p.r0;
  return p;
}

// The lateral surface of the round cone over two spheres. Its outward normal makes a constant
// angle with the axis: n = -sinA u + cosA w, sinA = dr / L; it touches sphere i along the
// circle c_i + r_i n of radius r_i cosA, and the slant between the circles is sqrt(L^2 - dr^2)
// long, so the area is pi (r0 + r1) cosA sqrt(L^2 - dr^2). None when one sphere contains the
// other (|dr| >= L).
bool conePart(const Sphere& s0, const Sphere& s1, uint32_t primitive, Part& p) {
  p = Part{};
  p.kind = Part::Kind::ConeSide;
  p.primitive = primitive;
  p.a = dvec3(s0.center);
  p.b = dvec3(s1.center);
  p.r0 = s0.radius;
  p.r1 = s1.radius;
  const dvec3 d = p.b - p.a;
  const double len = glm::length(d);
  const double dr = p.r1 - p.r0;
  if (!(len > std::abs(dr))) return false;
  p.u = d / len;
  basis(p.u, p.e1, p.e2);
  p.sinA = dr / len;
  p.cosA = std::sqrt(std::max(0.0, 1.0 - p.sinA * p.sinA));
  const double slant = std::sqrt(std::max(0.0, (len - dr) * (len + dr)));
  p.area = std::numbers::pi * (p.r0 + p.r1) * p.cosA * slant;
  return p.area > 0.0;
}

Part trianglePart(const std::array<glm::vec3, 3>& t, const glm::vec3& normal, uint32_t primitive) {
  Part p{};
  p.kind = Part::Kind::Triangle;
  p.primitive = primitive;
  p.a = dvec3(t[0]);
  p.b = dvec3(t[1]);
  p.c = dvec3(t[2]);
  p.normal = dvec3(normal);
  p.area = 0.5 * glm::length(glm::cross(p.b - p.a, p.c - p.a));
  return p;
}

// A uniform point (by area) on a part and its outward normal.
void samplePart(const Part& p, Rng& rng, dvec3& x, dvec3& n) {
  const double u1 = rng.uniform(), u2 = rng.uniform();
  switch (p.kind) {
    case Part::Kind::Sphere:
      n = uniformDirection(u1, u2);
      x = p.a + p.r0 * n;
      return;
    case Part::Kind::ConeSide: {
      // Around the axis the density is uniform; along the slant it is proportional to the
      // circle radius, which is linear, r0 (1 - t) + r1 t. Inverting its CDF gives
      // t = (r0 + r1) u / (r0 + sqrt(r0^2 + (r1^2 - r0^2) u)), free of the 0/0 at r0 == r1.
      const double phi = 2.0 * std::numbers::pi * u1;
      const double root = std::sqrt(std::max(0.0, p.r0 * p.r0 + (p.r1 * p.r1 - p.r0 * p.r0) * u2));
      const double den = p.r0 + root;
      const double t = den > 0.0 ? std::clamp((p.r0 + p.r1) * u2 / den, 0.0, 1.0) : u2;
      n = -p.sinA * p.u + p.cosA * (std::cos(phi) * p.e1 + std::sin(phi) * p.e2);
      x = (1.0 - t) * (p.a + p.r0 * n) + t * (p.b + p.r1 * n);
      return;
    }
    case Part::Kind::Triangle:
      n = p.normal;
      x = uniformInTriangle(p.a, p.b, p.c, u1, u2);
      return;
  }
}

using SphereKey = std::tuple<float, float, float, float>;
SphereKey key(const Sphere& s) {
  return {s.center.x, s.center.y, s.center.z, s.radius};
}

// The parts of @p shape's boundary cover, each distinct one once: spheres equal by value, and
// cones and wedges over spheres equal by value, are the same part (a duplicate would double the
// density on it).
std::vector<Part> collectParts(const Shape& shape) {
  const SphereMesh& mesh = shape.mesh();
  // Each sphere index -> the lowest index of a sphere with the same value, so that parts over
  // duplicated spheres share keys.
  std::vector<uint32_t> rep(mesh.spheres.size());
  {
    std::map<SphereKey, uint32_t> first;
    for (uint32_t i = 0; i < mesh.spheres.size(); ++i)
      rep[i] = first.try_emplace(key(mesh.spheres[i]), i).first->second;
  }
  std::vector<Part> parts;
  std::set<uint32_t> spheres;
  std::set<std::pair<uint32_t, uint32_t>> edges;
  std::set<std::array<uint32_t, 3>> wedges;
  auto addSphere = [&](uint32_t s, uint32_t prim) {
    if (!spheres.insert(rep[s]).second) return;
    if (mesh.spheres[s].radius > 0.0f) parts.push_back(spherePart(mesh.spheres[s], prim));
  };
  auto addEdge = [&](uint32_t s0, uint32_t s1, uint32_t prim) {
    uint32_t a = rep[s0], b = rep[s1];
    if (a == b) return;  // Equal spheres: the part is the sphere.
    if (!edges.insert({std::min(a, b), std::max(a, b)}).second) return;
    Part p;
    if (conePart(mesh.spheres[s0], mesh.spheres[s1], prim, p)) parts.push_back(p);
  };
  const std::vector<Primitive>& prims = shape.primitives();
  for (uint32_t i = 0; i < prims.size(); ++i) {
    const PrimitiveSource src = shape.source(i);
    if (src.element == PrimitiveKind::Sphere) {
      addSphere(src.index, i);
    } else if (src.element == PrimitiveKind::RoundCone) {
      const Segment& s = mesh.segments[src.index];
      addSphere(s.a, i);
      addSphere(s.b, i);
      addEdge(s.a, s.b, i);
    } else {
      const Triangle& t = mesh.triangles[src.index];
      addSphere(t.a, i);
      addSphere(t.b, i);
      addSphere(t.c, i);
      addEdge(t.a, t.b, i);
      addEdge(t.b, t.c, i);
      addEdge(t.c, t.a, i);
      std::array<uint32_t, 3> k{rep[t.a], rep[t.b], rep[t.c]};
      std::sort(k.begin(), k.end());
      if (!wedges.insert(k).second) continue;
      // A wedge that reduced to a sphere or cone, or has no tangent planes, has no flat part:
      // its boundary is on its corner spheres and edge cones, added above.
      if (const std::optional<TangentTriangles> tri = tangentTriangles(prims[i])) {
        Part plus = trianglePart(tri->plus, prims[i].nPlus, i);
        Part minus = trianglePart(tri->minus, prims[i].nMinus, i);
        if (plus.area > 0.0) parts.push_back(plus);
        if (minus.area > 0.0) parts.push_back(minus);
      }
    }
  }
  return parts;
}

}  // namespace

Rng::Rng(uint64_t seed) {
  for (uint64_t& s : s_) s = splitmix64(seed);
}

uint64_t Rng::next() {
  const uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

std::vector<SurfacePoint> sampleTriangleMesh(const TriangleMesh& mesh, size_t count,
                                             uint64_t seed) {
  std::vector<SurfacePoint> out;
  const size_t n = mesh.triangles.size();
  if (n == 0 || count == 0) return out;
  std::vector<double> cumulative(n);
  std::vector<glm::vec3> normals(n);
  double total = 0.0;
  for (size_t f = 0; f < n; ++f) {
    const glm::uvec3& t = mesh.triangles[f];
    const dvec3 a(mesh.positions[t.x]), b(mesh.positions[t.y]), c(mesh.positions[t.z]);
    const dvec3 cr = glm::cross(b - a, c - a);
    const double len = glm::length(cr);
    normals[f] = len > 0.0 ? glm::vec3(cr / len) : glm::vec3(0.0f, 0.0f, 1.0f);
    total += 0.5 * len;
    cumulative[f] = total;
  }
  if (!(total > 0.0)) return out;
  out.reserve(count);
  Rng rng(seed);
  for (size_t i = 0; i < count; ++i) {
    const size_t f = pick(cumulative, rng.uniform() * total);
    const glm::uvec3& t = mesh.triangles[f];
    const double u1 = rng.uniform(), u2 = rng.uniform();
    const dvec3 x = uniformInTriangle(dvec3(mesh.positions[t.x]), dvec3(mesh.positions[t.y]),
                                      dvec3(mesh.positions[t.z]), u1, u2);
    out.push_back({glm::vec3(x), normals[f], uint32_t(f)});
  }
  return out;
}

BoundarySamples sampleBoundary(const Shape& shape, const BoundarySampleSettings& settings) {
  BoundarySamples result;
  const std::vector<Part> parts = collectParts(shape);
  std::vector<double> cumulative(parts.size());
  double total = 0.0;
  for (size_t i = 0; i < parts.size(); ++i) cumulative[i] = (total += parts[i].area);
  result.partArea = total;
  if (settings.count == 0) {
    result.complete = true;
    return result;
  }
  if (!(total > 0.0)) return result;

  const Aabb box = shape.bounds();
  const float diagonal = glm::length(box.extent());
  const float tolerance =
      std::max(shape.boundaryTolerance(), settings.relativeTolerance * diagonal);
  const size_t maxCandidates = std::max<size_t>(
      settings.count, settings.count * std::max<size_t>(1, settings.maxCandidatesPerPoint));
  result.points.reserve(settings.count);
  const std::vector<Primitive>& prims = shape.primitives();
  Rng rng(settings.seed);
  // Candidates are drawn serially in fixed-size batches (one stream, whatever the thread
  // count), tested in parallel, then kept in draw order up to the count: the result is the
  // serial one for every thread count.
  constexpr size_t kBatch = 8192;
  std::vector<SurfacePoint> batch;
  std::vector<char> keep;
  while (result.points.size() < settings.count && result.candidates < maxCandidates) {
    const size_t size = std::min(kBatch, maxCandidates - result.candidates);
    batch.resize(size);
    keep.assign(size, 0);
    for (SurfacePoint& c : batch) {
      const Part& part = parts[pick(cumulative, rng.uniform() * total)];
      dvec3 x(0.0), n(0.0, 0.0, 1.0);
      samplePart(part, rng, x, n);
      c = {glm::vec3(x), glm::vec3(glm::normalize(n)), part.primitive};
    }
    // The point is on its own part, hence in the closed solid; it is on the union's boundary
    // unless some primitive holds it strictly inside. Only primitives whose box holds the point
    // can, and the first one that does ends the search.
    parallelFor(size, settings.threads, [&](size_t i) {
      const glm::vec3 p = batch[i].position;
      keep[i] = shape.bvh().queryPoint(
          p, [&](uint32_t k) { return !(signedDistance(prims[k], p) < -tolerance); });
    });
    for (size_t i = 0; i < size && result.points.size() < settings.count; ++i) {
      ++result.candidates;
      if (keep[i]) result.points.push_back(batch[i]);
    }
  }
  result.complete = result.points.size() == settings.count;
  result.boundaryArea = total * double(result.points.size()) / double(result.candidates);
  return result;
}

std::vector<SurfacePoint> sampleBoundary(const Shape& shape, size_t count, uint64_t seed) {
  BoundarySampleSettings settings;
  settings.count = count;
  settings.seed = seed;
  return sampleBoundary(shape, settings).points;
}

}  // namespace spheremesh
