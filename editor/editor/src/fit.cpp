// The editor's SQEM fit: Thiery, Guy, Boubekeur 2013, sections 4.1 (per-vertex quadrics, area/3
// weights) and 4.2 (collapse queue). The collapse loop mirrors builder/src/builder.cpp, started
// from an edited sphere-mesh instead of one sphere per vertex.
#include "spheremesh/editor/fit.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <glm/geometric.hpp>

#include "spheremesh/collapse.h"
#include "spheremesh/error.h"

namespace spheremesh::editor {

FitTarget::FitTarget(TriangleMesh mesh) : mesh_(std::move(mesh)) {
  validateOrThrow(mesh_, "target mesh");
  vertexQuadrics_.resize(mesh_.positions.size());
  faceNormals_.resize(mesh_.triangles.size(), glm::vec3(0.0f));
  for (size_t f = 0; f < mesh_.triangles.size(); ++f) {
    const glm::uvec3& t = mesh_.triangles[f];
    const glm::dvec3 p0(mesh_.positions[t[0]]), p1(mesh_.positions[t[1]]),
        p2(mesh_.positions[t[2]]);
    const glm::dvec3 cr = glm::cross(p1 - p0, p2 - p0);
    const double len = glm::length(cr);
    if (!(len > 0.0)) continue;
    const double area = 0.5 * len;
    area_ += area;
    faceNormals_[f] = glm::vec3(cr / len);
    const Sqem q = Sqem::fromPlane(p0, cr / len, area / 3.0);
    for (int k = 0; k < 3; ++k) vertexQuadrics_[t[k]] += q;
  }
  diagonal_ = boundingBoxDiagonal(mesh_);
  distance_ = TriangleMeshDistance(mesh_);
}

double FitTarget::insideRadius(const glm::dvec3& center) const {
  const TriangleHit hit = distance_.nearest(glm::vec3(center));
  if (hit.triangle == UINT32_MAX) return std::numeric_limits<double>::infinity();
  const double side =
      glm::dot(glm::dvec3(faceNormals_[hit.triangle]), center - glm::dvec3(hit.point));
  return side < 0.0 ? double(hit.distance) : std::numeric_limits<double>::infinity();
}

std::vector<uint32_t> vertexOwners(const FitTarget& target, const SphereMesh& mesh) {
  std::vector<uint32_t> owner;
  if (mesh.spheres.empty()) return owner;
  const std::vector<glm::vec3>& p = target.mesh().positions;
  owner.resize(p.size());
  for (size_t v = 0; v < p.size(); ++v) {
    float best = std::numeric_limits<float>::infinity();
    uint32_t who = 0;
    for (uint32_t s = 0; s < mesh.spheres.size(); ++s) {
      const float d = glm::length(p[v] - mesh.spheres[s].center) - mesh.spheres[s].radius;
      if (d < best) best = d, who = s;
    }
    owner[v] = who;
  }
  return owner;
}

std::vector<Sqem> sphereQuadrics(const FitTarget& target, const SphereMesh& mesh) {
  std::vector<Sqem> q(mesh.spheres.size());
  const std::vector<uint32_t> owner = vertexOwners(target, mesh);
  for (size_t v = 0; v < owner.size(); ++v) q[owner[v]] += target.vertexQuadrics()[v];
  return q;
}

namespace {

// The fit of a group given as spheres and quadrics, in order; the segment fallback joins the
// first two (TGB13 4.2: the segment between the two collapsing spheres).
SqemMinimum fitSpheres(const FitTarget& target, const std::vector<const Sphere*>& spheres,
                       const std::vector<const Sqem*>& quadrics, const FitSettings& settings) {
  Sqem sum;
  double total = 0.0;
  for (const Sqem* q : quadrics) {
    sum += *q;
    total += q->weight();
  }
  const bool weighted = total > 0.0;
  glm::dvec3 center(0.0);
  double radius = 0.0, w = 0.0;
  for (size_t k = 0; k < spheres.size(); ++k) {
    const double wk = weighted ? quadrics[k]->weight() : 1.0;
    center += wk * glm::dvec3(spheres[k]->center);
    radius += wk * double(spheres[k]->radius);
    w += wk;
  }
  SqemMinimizeOptions o;
  o.regularization = settings.regularization;
  // As the builder: the regulariser pulls toward the area-weighted mean of the spheres.
  o.referenceCenter = center / w;
  o.referenceRadius = radius / w;
  o.haveSegment = true;
  o.segmentA = glm::dvec3(spheres[0]->center);
  o.segmentB = glm::dvec3(spheres[1]->center);
  SqemMinimum m = sqemMinimize(sum, o);
  if (settings.radiusBound) {
    // The bound moves with the centre it is measured at: re-solve a few times, then clamp the
    // radius at the last centre, so the promise (radius <= inside radius) holds exactly.
    for (int round = 0; round < 3; ++round) {
      const double bound = target.insideRadius(m.center);
      if (!(m.radius > bound)) break;
      o.maxRadius = std::min(o.maxRadius, bound);
      m = sqemMinimize(sum, o);
    }
    const double bound = target.insideRadius(m.center);
    if (m.radius > bound) {
      m.radius = bound;
      m.error = sum.evaluate(m.center, m.radius);
      m.solution = SqemSolution::RadiusAtBound;
    }
  }
  return m;
}

}  // namespace

SqemMinimum fitCollapse(const FitTarget& target, const Sphere& a, const Sqem& qa, const Sphere& b,
                        const Sqem& qb, const FitSettings& settings) {
  return fitSpheres(target, {&a, &b}, {&qa, &qb}, settings);
}

SqemMinimum fitGroup(const FitTarget& target, const SphereMesh& mesh,
                     const std::vector<Sqem>& quadrics, const std::vector<uint32_t>& group,
                     const FitSettings& settings) {
  if (group.size() < 2) throw Error("a collapse needs two or more spheres");
  std::vector<const Sphere*> s;
  std::vector<const Sqem*> q;
  for (uint32_t i : group) {
    if (i >= mesh.spheres.size() || i >= quadrics.size())
      throw Error("sphere " + std::to_string(i) + " out of range");
    s.push_back(&mesh.spheres[i]);
    q.push_back(&quadrics[i]);
  }
  return fitSpheres(target, s, q, settings);
}

AutoCollapseResult autoCollapse(const FitTarget& target, const SphereMesh& input, size_t count,
                                const FitSettings& settings) {
  AutoCollapseResult result;
  const SphereMesh mesh = canonicalize(input);
  const uint32_t n = static_cast<uint32_t>(mesh.spheres.size());
  if (count == 0 || n < 2) {
    result.mesh = mesh;
    return result;
  }
  std::vector<Sphere> spheres = mesh.spheres;
  std::vector<Sqem> quadrics = sphereQuadrics(target, mesh);
  ElementGraph graph(n, mesh.segments, mesh.triangles);
  auto fit = [&](uint32_t i, uint32_t j) {
    return fitCollapse(target, spheres[i], quadrics[i], spheres[j], quadrics[j], settings);
  };
  // The builder's queue (CollapseQueue), with the editor's fit as the cost.
  CollapseQueue queue(n, [&](uint32_t i, uint32_t j) { return fit(i, j).error; });

  // Candidate partners: element-joined pairs, plus pairs within eps x diagonal.
  for (const Segment& s : mesh.segments) queue.addPartners(s.a, s.b);
  for (const Triangle& t : mesh.triangles)
    queue.addPartners(t.a, t.b), queue.addPartners(t.b, t.c), queue.addPartners(t.c, t.a);
  const double reach = settings.eps * double(target.diagonal());
  if (reach > 0.0)
    for (uint32_t a = 0; a < n; ++a)
      for (uint32_t b = a + 1; b < n; ++b)
        if (glm::length(glm::dvec3(spheres[a].center) - glm::dvec3(spheres[b].center)) < reach)
          queue.addPartners(a, b);
  queue.start();

  uint32_t i = 0, j = 0;
  double cost = 0.0;
  while (result.collapses < count && queue.peek(i, j, cost)) {
    queue.drop();
    const SqemMinimum m = fit(i, j);
    spheres[i] = {glm::vec3(m.center), static_cast<float>(m.radius)};
    quadrics[i] += quadrics[j];
    graph.merge(i, j);
    queue.merged(i, j);
    ++result.collapses;
  }

  std::vector<char> alive(n);
  for (uint32_t v = 0; v < n; ++v) alive[v] = queue.alive(v);
  result.mesh = collapsedSphereMesh(spheres, alive, graph);
  return result;
}

}  // namespace spheremesh::editor
