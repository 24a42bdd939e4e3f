// The automatic builder: Thiery, Guy, Boubekeur 2013, "Sphere-Meshes: Shape Approximation using
// Spherical Quadric Error Metrics", sections 3.1 (connectivity), 4.1 (per-vertex quadrics, eq. 4,
// area/3 weights) and 4.2 (collapse queue, candidate pairs within eps, radius bound).
#include "spheremesh/builder.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <glm/geometric.hpp>

#include "spatial.h"
#include "spheremesh/collapse.h"
#include "spheremesh/error.h"
#include "spheremesh/mesh_input.h"
#include "spheremesh/sqem.h"

namespace spheremesh {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

struct SphereState {
  glm::dvec3 center{0.0};
  double radius = 0.0;
  double maxRadius = std::numeric_limits<double>::infinity();
  double error = 0.0;  // unregularised quadric error at the current sphere
  Sqem quadric;
};

// The spheres under collapse; the queue of candidate pairs (CollapseQueue, shared with the
// editor) asks evaluate() for their costs.
class Collapser {
 public:
  Collapser(const BuildSettings& settings, uint32_t n)
      : settings_(settings),
        spheres_(n),
        queue_(n, [this](uint32_t i, uint32_t j) { return evaluate(i, j).error; }) {}

  SqemMinimum evaluate(uint32_t i, uint32_t j) const {
    const SphereState& a = spheres_[i];
    const SphereState& b = spheres_[j];
    SqemMinimizeOptions o;
    o.maxRadius = settings_.radiusBound ? std::min(a.maxRadius, b.maxRadius)
                                        : std::numeric_limits<double>::infinity();
    o.regularization = settings_.regularization;
    double wa = a.quadric.weight(), wb = b.quadric.weight();
    if (!(wa + wb > 0.0)) wa = wb = 1.0;
    // The regulariser pulls toward the area-weighted mean of the two spheres (DESIGN.md: toward
    // the initial spheres, which this mean is for two vertex spheres of equal area).
    o.referenceCenter = (wa * a.center + wb * b.center) / (wa + wb);
    o.referenceRadius = (wa * a.radius + wb * b.radius) / (wa + wb);
    o.haveSegment = true;
    o.segmentA = a.center;
    o.segmentB = b.center;
    return sqemMinimize(a.quadric + b.quadric, o);
  }

  // Merges sphere j into sphere i (i < j): quadrics add, the sphere becomes the minimiser,
  // connectivity and candidates follow.
  void collapse(uint32_t i, uint32_t j) {
    const SqemMinimum m = evaluate(i, j);
    SphereState& a = spheres_[i];
    SphereState& b = spheres_[j];
    a.quadric += b.quadric;
    a.center = m.center;
    a.radius = m.radius;
    a.error = m.error;
    a.maxRadius = std::min(a.maxRadius, b.maxRadius);
    graph_.merge(i, j);
    queue_.merged(i, j);
  }

  const BuildSettings& settings_;
  std::vector<SphereState> spheres_;
  ElementGraph graph_;
  CollapseQueue queue_;
};

// Progress in [0, 1], reported about every 1% and never backwards.
class Progress {
 public:
  explicit Progress(const BuildCallbacks& cb) : cb_(cb) {}
  void report(double f) {
    if (!cb_.progress) return;
    f = std::clamp(f, 0.0, 1.0);
    if (f < last_ + 0.01 && f < 1.0 && last_ >= 0.0) return;
    if (f <= last_) return;
    last_ = f;
    cb_.progress(static_cast<float>(f));
  }

 private:
  const BuildCallbacks& cb_;
  double last_ = -1.0;
};

bool isCancelled(const BuildCallbacks& cb) {
  if (cb.cancelFlag && cb.cancelFlag->load(std::memory_order_relaxed)) return true;
  return cb.cancelled && cb.cancelled();
}

}  // namespace

const char* toString(StopReason reason) {
  switch (reason) {
    case StopReason::TargetReached:
      return "target reached";
    case StopReason::MaxErrorReached:
      return "maximum error reached";
    case StopReason::NoCandidates:
      return "no candidates left";
    case StopReason::Cancelled:
      return "cancelled";
  }
  return "unknown";
}

BuildResult buildSphereMesh(const TriangleMesh& input, const BuildSettings& settings,
                            const BuildCallbacks& callbacks) {
  const auto tStart = Clock::now();
  BuildResult result;
  BuildReport& report = result.report;
  report.inputVertices = input.positions.size();
  report.inputFaces = input.triangles.size();
  Progress progress(callbacks);
  progress.report(0.0);

  // Preparation (phase 1).
  validateOrThrow(input);
  TriangleMesh prepared;
  const TriangleMesh* meshPtr = &input;
  if (settings.prepare || settings.predecimateFaces > 0) {
    PrepareOptions po;
    po.predecimateFaces = settings.predecimateFaces;
    if (!settings.prepare) {
      po.weldTolerance = 0.0;
      po.dropUnusedVertices = false;
      po.orientOutward = false;
    }
    PrepareReport pr;
    prepared = prepareMesh(input, po, &pr);
    report.note = pr.note;
    meshPtr = &prepared;
  }
  const TriangleMesh& mesh = *meshPtr;
  if (mesh.triangles.empty()) throw Error("mesh has no faces left after dropping degenerate ones");
  report.preparedVertices = mesh.positions.size();
  report.preparedFaces = mesh.triangles.size();
  report.prepareMs = msSince(tStart);
  progress.report(0.05);

  // Set-up (phase 2): quadrics, radius bounds, candidate pairs, queue.
  const auto tSetup = Clock::now();
  const uint32_t n = static_cast<uint32_t>(mesh.positions.size());
  std::vector<glm::dvec3> p(n);
  for (uint32_t v = 0; v < n; ++v) p[v] = glm::dvec3(mesh.positions[v]);
  const double diag = boundingBoxDiagonal(mesh);

  Collapser c(settings, n);
  std::vector<glm::dvec3> vertexNormal(n, glm::dvec3(0.0));
  double totalArea = 0.0;
  for (const glm::uvec3& t : mesh.triangles) {
    const glm::dvec3 cr = glm::cross(p[t[1]] - p[t[0]], p[t[2]] - p[t[0]]);
    const double len = glm::length(cr);
    if (!(len > 0.0)) continue;  // zero area: no plane, no weight
    const double area = 0.5 * len;
    totalArea += area;
    // TGB13 4.1: each vertex carries the plane quadrics of its faces, weighted by area/3.
    const Sqem q = Sqem::fromPlane(p[t[0]], cr / len, area / 3.0);
    for (int k = 0; k < 3; ++k) {
      c.spheres_[t[k]].quadric += q;
      vertexNormal[t[k]] += cr;  // area-weighted
    }
  }
  for (uint32_t v = 0; v < n; ++v) c.spheres_[v].center = p[v];

  // Radius bound (TGB13 4.2 bounds each sphere by a per-vertex maximal radius). Ours: half the
  // distance to the first surface hit along the inward normal, i.e. the sphere tangent at the
  // vertex that touches the opposite side; no hit (open mesh) leaves the vertex unbounded.
  if (settings.radiusBound) {
    const detail::TriangleBvh bvh(p, mesh.triangles);
    for (uint32_t v = 0; v < n; ++v) {
      const double len = glm::length(vertexNormal[v]);
      if (!(len > 0.0)) continue;
      const double hit = bvh.firstHit(p[v], -vertexNormal[v] / len, 1e-9 * diag, v);
      if (std::isfinite(hit)) c.spheres_[v].maxRadius = settings.radiusBoundScale * hit;
    }
  }
  progress.report(0.1);

  c.graph_ = ElementGraph(n, {}, [&] {
    std::vector<Triangle> tris;
    tris.reserve(mesh.triangles.size());
    for (const glm::uvec3& t : mesh.triangles) tris.push_back({t[0], t[1], t[2]});
    return tris;
  }());

  std::vector<std::pair<uint32_t, uint32_t>> edges;
  edges.reserve(3 * mesh.triangles.size());
  for (const glm::uvec3& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) edges.push_back(std::minmax(t[k], t[(k + 1) % 3]));
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  for (const auto& [a, b] : edges) c.queue_.addPartners(a, b);
  if (settings.eps > 0.0) {
    const detail::KdTree tree(p);
    std::vector<uint32_t> near;
    for (uint32_t v = 0; v < n; ++v) {
      near.clear();
      tree.nearest(p[v], settings.eps * diag, settings.maxProximityPartners, v, near);
      for (uint32_t w : near) c.queue_.addPartners(v, w);
    }
  }
  progress.report(0.15);
  report.candidatePairs = c.queue_.start();
  report.proximityPairs = report.candidatePairs - edges.size();
  report.setupMs = msSince(tSetup);
  progress.report(0.2);

  // Collapse loop (phase 3).
  const auto tCollapse = Clock::now();
  const double maxCost = settings.maxError >= 0.0 ? settings.maxError * diag * diag * totalArea
                                                  : std::numeric_limits<double>::infinity();
  size_t alive = n;
  const size_t floorCount = std::max<size_t>(settings.targetSpheres, 1);
  const double plannedCollapses = n > floorCount ? double(n - floorCount) : 1.0;
  for (;;) {
    if (settings.targetSpheres > 0 && alive <= settings.targetSpheres) {
      report.stopReason = StopReason::TargetReached;
      break;
    }
    if ((report.collapses & 63) == 0 && isCancelled(callbacks)) {
      report.stopReason = StopReason::Cancelled;
      break;
    }
    uint32_t bi = 0, bj = 0;
    double cost = 0.0;
    if (!c.queue_.peek(bi, bj, cost)) {
      report.stopReason = StopReason::NoCandidates;
      break;
    }
    if (cost > maxCost) {
      report.stopReason = StopReason::MaxErrorReached;
      break;
    }
    c.queue_.drop();
    c.collapse(bi, bj);
    --alive;
    ++report.collapses;
    progress.report(0.2 + 0.78 * double(report.collapses) / plannedCollapses);
  }
  report.collapseMs = msSince(tCollapse);

  // Output (phase 4): live spheres in index order, elements remapped, canonical form.
  const auto tOutput = Clock::now();
  std::vector<Sphere> spheres(n);
  std::vector<char> live(n);
  for (uint32_t v = 0; v < n; ++v) {
    const SphereState& s = c.spheres_[v];
    spheres[v] = {glm::vec3(s.center), static_cast<float>(s.radius)};
    live[v] = c.queue_.alive(v);
    if (live[v]) report.finalError += s.error;
  }
  SphereMesh& out = result.mesh;
  out = collapsedSphereMesh(spheres, live, c.graph_);
  report.counts = countElements(out);
  const double unit = diag * diag * totalArea;
  report.finalErrorRelative = unit > 0.0 ? report.finalError / unit : 0.0;
  report.outputMs = msSince(tOutput);
  report.totalMs = msSince(tStart);
  progress.report(1.0);
  return result;
}

}  // namespace spheremesh
