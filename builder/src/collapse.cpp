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

// ---- CollapseQueue ----

CollapseQueue::CollapseQueue(uint32_t sphereCount, Cost cost)
    : cost_(std::move(cost)),
      partners_(sphereCount),
      version_(sphereCount, 0),
      alive_(sphereCount, 1) {}

void CollapseQueue::addPartners(uint32_t a, uint32_t b) {
  if (a == b) return;
  partners_[a].push_back(b);
  partners_[b].push_back(a);
}

size_t CollapseQueue::start() {
  size_t pairs = 0;
  for (std::vector<uint32_t>& list : partners_) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
    pairs += list.size();
  }
  heap_.reserve(pairs / 2 + 16);
  for (uint32_t v = 0; v < partners_.size(); ++v)
    for (uint32_t w : partners_[v])
      if (w > v) heap_.push_back({cost_(v, w), v, w, version_[v], version_[w]});
  std::make_heap(heap_.begin(), heap_.end(), LaterFirst{});
  sizeAfterCompaction_ = heap_.size();
  return pairs / 2;
}

bool CollapseQueue::LaterFirst::operator()(const Candidate& x, const Candidate& y) const {
  if (x.cost != y.cost) return x.cost > y.cost;
  if (x.i != y.i) return x.i > y.i;
  if (x.j != y.j) return x.j > y.j;
  if (x.vi != y.vi) return x.vi > y.vi;
  return x.vj > y.vj;
}

void CollapseQueue::push(uint32_t i, uint32_t j) {
  if (i > j) std::swap(i, j);
  heap_.push_back({cost_(i, j), i, j, version_[i], version_[j]});
  std::push_heap(heap_.begin(), heap_.end(), LaterFirst{});
}

bool CollapseQueue::valid(const Candidate& c) const {
  return alive_[c.i] && alive_[c.j] && version_[c.i] == c.vi && version_[c.j] == c.vj;
}

// Drops stale entries once they dominate, so the heap stays linear in the live pairs.
void CollapseQueue::compactIfStale() {
  if (heap_.size() < 4096 || heap_.size() < 2 * sizeAfterCompaction_) return;
  heap_.erase(
      std::remove_if(heap_.begin(), heap_.end(), [&](const Candidate& c) { return !valid(c); }),
      heap_.end());
  std::make_heap(heap_.begin(), heap_.end(), LaterFirst{});
  sizeAfterCompaction_ = heap_.size();
}

bool CollapseQueue::peek(uint32_t& i, uint32_t& j, double& cost) {
  // The popped candidate waits at the back of the vector (outside the heap) until drop().
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), LaterFirst{});
    const Candidate c = heap_.back();
    if (valid(c)) {
      i = c.i, j = c.j, cost = c.cost;
      std::push_heap(heap_.begin(), heap_.end(), LaterFirst{});
      return true;
    }
    heap_.pop_back();
  }
  return false;
}

void CollapseQueue::drop() {
  std::pop_heap(heap_.begin(), heap_.end(), LaterFirst{});
  heap_.pop_back();
}

void CollapseQueue::merged(uint32_t i, uint32_t j) {
  ++version_[i];
  alive_[j] = 0;
  // Every partner of j now partners i instead (once).
  for (uint32_t k : partners_[j]) {
    if (k == i) continue;
    std::vector<uint32_t>& list = partners_[k];
    const bool hasI = std::find(list.begin(), list.end(), i) != list.end();
    auto it = std::find(list.begin(), list.end(), j);
    if (it == list.end()) continue;
    if (hasI) {
      *it = list.back();
      list.pop_back();
    } else {
      *it = i;
    }
  }
  std::vector<uint32_t>& mine = partners_[i];
  mine.insert(mine.end(), partners_[j].begin(), partners_[j].end());
  std::sort(mine.begin(), mine.end());
  mine.erase(std::unique(mine.begin(), mine.end()), mine.end());
  mine.erase(std::remove_if(mine.begin(), mine.end(), [&](uint32_t k) { return k == i || k == j; }),
             mine.end());
  std::vector<uint32_t>().swap(partners_[j]);
  for (uint32_t k : mine) push(i, k);
  compactIfStale();
}

SphereMesh collapsedSphereMesh(const std::vector<Sphere>& spheres, const std::vector<char>& alive,
                               const ElementGraph& graph) {
  std::vector<uint32_t> newIndex(spheres.size(), UINT32_MAX);
  SphereMesh raw;
  for (uint32_t v = 0; v < spheres.size(); ++v) {
    if (!alive[v]) continue;
    newIndex[v] = static_cast<uint32_t>(raw.spheres.size());
    raw.spheres.push_back(spheres[v]);
  }
  for (const Segment& s : graph.segments()) raw.segments.push_back({newIndex[s.a], newIndex[s.b]});
  for (const Triangle& t : graph.triangles())
    raw.triangles.push_back({newIndex[t.a], newIndex[t.b], newIndex[t.c]});
  return canonicalize(raw);
}

}  // namespace spheremesh
