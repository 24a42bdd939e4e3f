// Connectivity update of an edge collapse: Thiery, Guy, Boubekeur 2013, section 3.1.
#include "spheremesh/collapse.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <string>

#include "spheremesh/error.h"

namespace spheremesh {
namespace {

std::array<uint32_t, 3> sortedCorners(const Triangle& t) {
  std::array<uint32_t, 3> k{t.a, t.b, t.c};
  std::sort(k.begin(), k.end());
  return k;
}

// The live ids of two per-sphere lists, sorted and without repeats (an element at both
// spheres is listed twice).
template <class Alive>
std::vector<uint32_t> liveUnion(const std::vector<uint32_t>& x, const std::vector<uint32_t>& y,
                                const Alive& alive) {
  std::vector<uint32_t> ids;
  ids.reserve(x.size() + y.size());
  for (uint32_t id : x)
    if (alive[id]) ids.push_back(id);
  for (uint32_t id : y)
    if (alive[id]) ids.push_back(id);
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  return ids;
}

}  // namespace

ElementGraph::ElementGraph(size_t sphereCount, const std::vector<Segment>& segments,
                           const std::vector<Triangle>& triangles) {
  SphereMesh m;
  m.spheres.resize(sphereCount);
  m.segments = segments;
  m.triangles = triangles;
  const SphereMesh c = canonicalize(m);
  segments_ = c.segments;
  triangles_ = c.triangles;
  segmentAlive_.assign(segments_.size(), 1);
  triangleAlive_.assign(triangles_.size(), 1);
  liveSegments_ = segments_.size();
  liveTriangles_ = triangles_.size();
  segmentsOf_.resize(sphereCount);
  trianglesOf_.resize(sphereCount);
  for (uint32_t id = 0; id < segments_.size(); ++id) {
    segmentsOf_[segments_[id].a].push_back(id);
    segmentsOf_[segments_[id].b].push_back(id);
  }
  for (uint32_t id = 0; id < triangles_.size(); ++id) {
    trianglesOf_[triangles_[id].a].push_back(id);
    trianglesOf_[triangles_[id].b].push_back(id);
    trianglesOf_[triangles_[id].c].push_back(id);
  }
}

void ElementGraph::merge(uint32_t kept, uint32_t removed) {
  assert(kept != removed && kept < sphereCount() && removed < sphereCount());
  auto relabel = [&](uint32_t& v) {
    if (v == removed) v = kept;
  };

  // Triangles: relabel; one with two equal corners becomes a segment to its third corner.
  std::vector<uint32_t> partnersFromTriangles;
  std::vector<std::pair<std::array<uint32_t, 3>, uint32_t>> keyed;
  for (uint32_t id : liveUnion(trianglesOf_[kept], trianglesOf_[removed], triangleAlive_)) {
    Triangle& t = triangles_[id];
    relabel(t.a), relabel(t.b), relabel(t.c);
    if (t.a == t.b || t.b == t.c || t.a == t.c) {
      // Only kept can be repeated: the triangle had both spheres and a distinct third one.
      partnersFromTriangles.push_back(t.a != kept ? t.a : (t.b != kept ? t.b : t.c));
      triangleAlive_[id] = 0;
      --liveTriangles_;
    } else {
      keyed.push_back({sortedCorners(t), id});
    }
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<uint32_t> keptTriangles;
  for (size_t i = 0; i < keyed.size(); ++i) {
    if (i > 0 && keyed[i].first == keyed[i - 1].first) {
      triangleAlive_[keyed[i].second] = 0;  // a later duplicate of the one just kept
      --liveTriangles_;
    } else {
      keptTriangles.push_back(keyed[i].second);
    }
  }
  std::sort(keptTriangles.begin(), keptTriangles.end());

  // The spheres that share a triangle side with kept: segments to them are redundant.
  std::vector<uint32_t> sides;
  for (uint32_t id : keptTriangles) {
    const Triangle& t = triangles_[id];
    for (uint32_t v : {t.a, t.b, t.c})
      if (v != kept) sides.push_back(v);
  }
  std::sort(sides.begin(), sides.end());
  auto isSide = [&](uint32_t v) { return std::binary_search(sides.begin(), sides.end(), v); };

  // Segments: relabel; (kept, kept) is the collapsed segment itself; duplicates and sides go.
  std::vector<std::pair<uint32_t, uint32_t>> byPartner;  // (other end, id)
  for (uint32_t id : liveUnion(segmentsOf_[kept], segmentsOf_[removed], segmentAlive_)) {
    Segment& s = segments_[id];
    relabel(s.a), relabel(s.b);
    const uint32_t other = s.a == kept ? s.b : s.a;
    if (s.a == s.b || isSide(other)) {
      segmentAlive_[id] = 0;
      --liveSegments_;
    } else {
      byPartner.push_back({other, id});
    }
  }
  std::sort(byPartner.begin(), byPartner.end());
  std::vector<uint32_t> keptSegments;
  std::vector<uint32_t> partners;
  for (size_t i = 0; i < byPartner.size(); ++i) {
    if (i > 0 && byPartner[i].first == byPartner[i - 1].first) {
      segmentAlive_[byPartner[i].second] = 0;
      --liveSegments_;
    } else {
      keptSegments.push_back(byPartner[i].second);
      partners.push_back(byPartner[i].first);
    }
  }
  std::sort(partnersFromTriangles.begin(), partnersFromTriangles.end());
  partnersFromTriangles.erase(
      std::unique(partnersFromTriangles.begin(), partnersFromTriangles.end()),
      partnersFromTriangles.end());
  for (uint32_t p : partnersFromTriangles) {
    if (isSide(p) || std::binary_search(partners.begin(), partners.end(), p)) continue;
    const uint32_t id = static_cast<uint32_t>(segments_.size());
    segments_.push_back({std::min(kept, p), std::max(kept, p)});
    segmentAlive_.push_back(1);
    ++liveSegments_;
    keptSegments.push_back(id);
    segmentsOf_[p].push_back(id);
  }
  std::sort(keptSegments.begin(), keptSegments.end());

  trianglesOf_[kept] = std::move(keptTriangles);
  segmentsOf_[kept] = std::move(keptSegments);
  std::vector<uint32_t>().swap(trianglesOf_[removed]);
  std::vector<uint32_t>().swap(segmentsOf_[removed]);
}

std::vector<Segment> ElementGraph::segments() const {
  std::vector<Segment> out;
  out.reserve(liveSegments_);
  for (size_t id = 0; id < segments_.size(); ++id)
    if (segmentAlive_[id]) out.push_back(segments_[id]);
  return out;
}

std::vector<Triangle> ElementGraph::triangles() const {
  std::vector<Triangle> out;
  out.reserve(liveTriangles_);
  for (size_t id = 0; id < triangles_.size(); ++id)
    if (triangleAlive_[id]) out.push_back(triangles_[id]);
  return out;
}

SphereMesh collapseSpheres(const SphereMesh& mesh, uint32_t kept, uint32_t removed,
                           const Sphere& merged) {
  const size_t n = mesh.spheres.size();
  if (kept >= n || removed >= n || kept == removed)
    throw Error("collapseSpheres: cannot merge sphere " + std::to_string(removed) +
                " into sphere " + std::to_string(kept) + " (" + std::to_string(n) + " spheres)");
  ElementGraph graph(n, mesh.segments, mesh.triangles);
  graph.merge(kept, removed);
  auto remap = [&](uint32_t v) { return v > removed ? v - 1 : v; };
  SphereMesh out;
  for (uint32_t i = 0; i < n; ++i)
    if (i != removed) out.spheres.push_back(i == kept ? merged : mesh.spheres[i]);
  for (const Segment& s : graph.segments()) out.segments.push_back({remap(s.a), remap(s.b)});
  for (const Triangle& t : graph.triangles())
    out.triangles.push_back({remap(t.a), remap(t.b), remap(t.c)});
  return canonicalize(out);
}

}  // namespace spheremesh
