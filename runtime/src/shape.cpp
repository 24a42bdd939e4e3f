// A compiled sphere-mesh: primitives plus a BVH. The union's signed distance is the minimum of
// the primitives' (DESIGN.md, "What a sphere-mesh is"); the BVH prunes with the signed box
// distance, a lower bound of the signed distance of anything inside a box, negative included.

#include "spheremesh/shape.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <set>

#include <glm/geometric.hpp>

#include "spheremesh/error.h"

namespace spheremesh {
namespace {

// Candidate grid (ShapeSettings::candidateGrid). For a small shape, the bounds grown by kGridMargin
// of their diagonal are cut into about kGridCellsPerPrimitive cubes per primitive; each cube lists
// the primitives that can be the nearest anywhere in it. Signed distances are 1-Lipschitz, so for p
// in a cube of centre c and half diagonal h, d_j(p) >= d_j(c) - h and the union's D(p) <= D(c) + h:
// a primitive with d_j(c) > D(c) + 2h never wins there and is left out. A query evaluates the first
// candidate (the nearest at c, usually the winner), then goes through the rest in order of
// d_j(c), stopping once d_j(c) - |p - c| cannot beat the best, and skipping one whose plane
// bound cannot: a primitive is convex, so its signed distance is convex too and lies above its
// tangent plane at c, d_j(p) >= d_j(c) + n_j . (p - c), n_j the outward normal there. On a
// sphere-mesh this replaces a BVH walk through heavily overlapping boxes by about one exact
// evaluation. Points outside the grid, and shapes with more primitives (where the tree scales
// better and the grid's memory would not), use the BVH.
constexpr size_t kGridMaxPrimitives = 256;  // the entry's 8-bit primitive index
constexpr float kGridCellsPerPrimitive = 32.0f;
constexpr float kGridMaxCells = 4096.0f;
constexpr float kGridMargin = 0.1f;
// Normals are stored as round(127 n): the quantised n' is within kNormalError of n, so
// n' . (p - c) - kNormalError |p - c| stays below n . (p - c).
constexpr float kNormalScale = 127.0f;
constexpr float kNormalError = 0.5f * 1.7320508f / kNormalScale * 1.001f;

// Centre of grid cell (x, y, z); one function for build and query, so both round alike.
inline glm::vec3 cellCenter(glm::vec3 origin, float cell, int x, int y, int z) {
  return origin + cell * (glm::vec3(float(x), float(y), float(z)) + 0.5f);
}

// Steps of repeated nearest-boundary projection before falling back to the march.
constexpr int kProjectionSteps = 32;
// Steps of the inside march (each moves by the union's depth, which never crosses the boundary).
constexpr int kMarchSteps = 256;

// Supporting half-spaces of @p prim for ray casts (see RayBound). A direction n supports the hull
// of the corner spheres at max_i n . c_i + r_i, so each plane touches the primitive; the offsets
// grow by @p slack (a few ulps of the shape's coordinates) plus a little of the primitive's size.
RayBound makeRayBound(const Primitive& prim, float slack) {
  RayBound b;
  for (int i = 0; i < 8; ++i) b.nx[i] = b.ny[i] = b.nz[i] = 0.0f, b.w[i] = 1.0f;
  const glm::vec3 c = prim.boundingSphere.center;
  const float pad = 1e-5f * prim.boundingSphere.radius + slack;
  auto add = [&](glm::vec3 n) {
    float w = -INFINITY;
    for (int i = 0; i < prim.cornerCount; ++i)
      w = std::max(w, glm::dot(n, prim.corners[i].center - c) + prim.corners[i].radius);
    b.nx[b.count] = n.x, b.ny[b.count] = n.y, b.nz[b.count] = n.z, b.w[b.count] = w + pad;
    ++b.count;
  };
  if (prim.kind == PrimitiveKind::RoundCone && prim.cones[0].length > 0.0f) {
    const glm::vec3 u = prim.cones[0].axis, v = prim.cones[0].perp, w = glm::cross(u, v);
    for (glm::vec3 n : {u, -u, v, -v, w, -w}) add(n);
  } else if (prim.kind == PrimitiveKind::Wedge && prim.hasTangentPlanes) {
    add(prim.nPlus);
    add(prim.nMinus);
    // Edge planes: perpendicular to the centre triangle, through its edges, facing away from the
    // opposite corner.
    for (int i = 0; i < 3; ++i) {
      const glm::vec3 a = prim.corners[i].center, e = prim.corners[(i + 1) % 3].center - a;
      glm::vec3 n = glm::cross(e, prim.planeNormal);
      const float len = glm::length(n);
      if (!(len > 0.0f)) continue;
      n /= len;
      if (glm::dot(n, prim.corners[(i + 2) % 3].center - a) > 0.0f) n = -n;
      add(n);
    }
  }
  return b;
}

// The lateral band of round cone @p k as raycast.cpp's coneCrossings() forms it (same operations,
// so the same floats): the slope s, the end radius r1, the band [lo, hi] along the axis between
// the tangent circles and the seam tolerance eps. For the four-wide cones and the ray pieces.
struct LateralBand {
  float s, r1, lo, hi, eps;
};
LateralBand lateralBand(const RoundConeData& k) {
  LateralBand b;
  b.s = k.dr * k.invLength, b.r1 = k.r0 + k.dr;
  b.lo = -b.s * k.r0, b.hi = k.length - b.s * b.r1;
  b.eps = 1e-5f * (k.length + k.r0 + b.r1);
  return b;
}

// The wedge's edge cones lane by lane for ray casts (see WedgeRay), each constant formed as
// raycast.cpp's scalar cone test forms it, so that both give the same crossings bit for bit.
WedgeRay makeWedgeRay(const Primitive& prim) {
  WedgeRay w;
  if (prim.kind != PrimitiveKind::Wedge || !prim.hasTangentPlanes) return w;
  for (int lane = 0; lane < 4; ++lane) {
    const RoundConeData& k = prim.cones[lane % 3];
    if (!(k.length > 0.0f)) return w;
    const auto [s, r1, lo, hi, eps] = lateralBand(k);
    const glm::vec3 c1 = k.c0 + k.length * k.axis;
    w.cx[lane] = k.c0.x, w.cy[lane] = k.c0.y, w.cz[lane] = k.c0.z;
    w.c1x[lane] = c1.x, w.c1y[lane] = c1.y, w.c1z[lane] = c1.z;
    w.ax[lane] = k.axis.x, w.ay[lane] = k.axis.y, w.az[lane] = k.axis.z;
    w.r0[lane] = k.r0, w.r1[lane] = r1;
    w.s[lane] = s;
    w.c2[lane] = 1.0f - s * s;
    w.eps[lane] = eps;
    w.bandLo[lane] = lo - eps, w.bandHi[lane] = hi + eps;
    w.capLo[lane] = lo + eps, w.capHi[lane] = hi - eps;
  }
  for (int f = 0; f < 2; ++f) {
    const glm::vec3 n = f == 0 ? prim.nPlus : prim.nMinus;
    glm::vec3* v = w.tangentCorners[f];
    for (int i = 0; i < 3; ++i) v[i] = prim.corners[i].center + prim.corners[i].radius * n;
    w.tangentEdges[f][0] = v[1] - v[0];
    w.tangentEdges[f][1] = v[2] - v[0];
  }
  w.used = true;
  return w;
}

// The eight-wide BVH that a ray visits fewest nodes of, collapsed from the binary one by dynamic
// programming (the SAH-optimal collapse of Ylitie, Karras and Laine 2017, "Efficient incoherent
// ray traversal on GPUs through compressed wide BVHs"). Every item keeps a lane of its own box,
// so the items' tests do not depend on the collapse; what does is the number of wide nodes a ray
// enters, in proportion to their boxes' surface area. So the collapse minimises the summed area
// of the wide nodes: cost(n, i) is the least for binary subtree n laid out in at most i lanes of
// its parent, either one lane holding a wide node of its own (area(n) plus the best layout of n's
// children in eight lanes) or its children's layouts side by side (a leaf's items, one a lane).
void collapseToWide(const Bvh& bvh, std::vector<WideNode>& wide) {
  const auto& nodes = bvh.nodes();
  wide.clear();
  if (nodes.empty()) return;
  constexpr int kLanes = 8;
  struct Choice {
    float cost = INFINITY;  // least summed wide-node area of the layout
    bool valid = false;     // the layout exists (a leaf's items fit)
    bool own = false;       // the subtree is one lane holding a wide node of its own
    int8_t split = 0;       // spread inner node: lanes given to the left child
  };
  struct Table {
    Choice spread[kLanes + 1];  // the subtree's contents side by side in at most i lanes
    Choice best[kLanes + 1];    // the subtree in at most i lanes: spread, or its own node
  };
  std::vector<Table> table(nodes.size());
  // Children have larger indices than their parent (left = b + 1, right = offset): bottom up.
  for (size_t b = nodes.size(); b-- > 0;) {
    const Bvh::Node& n = nodes[b];
    Table& t = table[b];
    for (int i = 1; i <= kLanes; ++i) {
      Choice& c = t.spread[i];
      if (n.leaf()) {
        if (n.count <= uint32_t(i)) c = {0.0f, true, false, 0};
        continue;
      }
      const Table& l = table[b + 1];
      const Table& r = table[n.offset];
      for (int j = 1; j < i; ++j) {
        const float cost = l.best[j].cost + r.best[i - j].cost;
        if (!c.valid || cost < c.cost) c = {cost, true, false, int8_t(j)};
      }
    }
    // Rays never enter an empty box (a node of items with empty boxes): it costs nothing.
    const bool empty = n.box.min.x > n.box.max.x;
    const Choice own{(empty ? 0.0f : n.box.surfaceArea()) + t.spread[kLanes].cost, true, true, 0};
    for (int i = 1; i <= kLanes; ++i)
      t.best[i] = t.spread[i].valid && !(own.cost < t.spread[i].cost) ? t.spread[i] : own;
  }
  // Leaves hold at most eight items (Shape builds with four or two), so every layout exists.
  assert(table[0].spread[kLanes].valid);
  struct Lane {
    bool item;
    uint32_t index;  // items() slot, or the binary node that becomes a wide node
  };
  std::vector<Lane> lanes;
  // Appends the lanes of subtree @p b laid out in at most @p i lanes (its spread[i] with @p spread,
  // else its best[i]).
  auto layout = [&](auto&& self, uint32_t b, int i, bool spread) -> void {
    const Bvh::Node& n = nodes[b];
    const Choice& c = spread ? table[b].spread[i] : table[b].best[i];
    if (c.own) {
      lanes.push_back({false, b});
    } else if (n.leaf()) {
      for (uint32_t k = n.offset; k < n.offset + n.count; ++k) lanes.push_back({true, k});
    } else {
      self(self, b + 1, c.split, false);
      self(self, n.offset, i - c.split, false);
    }
  };
  struct Pending {
    uint32_t binary;  // binary node whose contents fill the wide node
    uint32_t wide;
  };
  std::vector<Pending> work{{0, 0}};
  wide.emplace_back();
  while (!work.empty()) {
    const Pending p = work.back();
    work.pop_back();
    lanes.clear();
    layout(layout, p.binary, kLanes, true);
    WideNode w;
    for (int a = 0; a < 3; ++a)
      for (int l = 0; l < kLanes; ++l) w.lo[a][l] = INFINITY, w.hi[a][l] = -INFINITY;
    w.count = uint32_t(lanes.size());
    for (size_t l = 0; l < lanes.size(); ++l) {
      const Lane& c = lanes[l];
      const Aabb box = c.item ? bvh.itemBoxes()[c.index] : nodes[c.index].box;
      for (int a = 0; a < 3; ++a) w.lo[a][l] = box.min[a], w.hi[a][l] = box.max[a];
      if (c.item) {
        w.child[l] = kWidePrimitive | bvh.items()[c.index];
      } else {
        w.child[l] = uint32_t(wide.size());
        work.push_back({c.index, uint32_t(wide.size())});
        wide.emplace_back();
      }
    }
    wide[p.wide] = w;
  }
}

}  // namespace

// The hot query paths ask GCC and Clang to inline everything they call (flatten): the primitive
// distance is called from three places here, and left to itself the compiler keeps one shared
// out-of-line copy, which costs a call and the kind dispatch on every evaluation.
#if defined(__GNUC__)
#define SPHEREMESH_FLATTEN __attribute__((flatten))
#else
#define SPHEREMESH_FLATTEN
#endif

SPHEREMESH_FLATTEN float Shape::boundedDistance(uint32_t i, glm::vec3 p, float best) const {
  const Primitive& prim = primitives_[i];
  // Bounding-sphere lower bound |p - c| - R: when it cannot beat best, skip the exact distance
  // (compared squared: |p - c| >= best + R).
  float reach = best + prim.boundingSphere.radius;
  glm::vec3 w = p - prim.boundingSphere.center;
  if (reach <= 0.0f || glm::dot(w, w) >= reach * reach) return INFINITY;
  return spheremesh::signedDistance(prim, p);
}

Shape::Shape(const SphereMesh& input, const ShapeSettings& settings) {
  validateOrThrow(input);
  if (input.empty()) throw Error("sphere-mesh has no spheres: nothing to compile into a shape");
  mesh_ = canonicalize(input);
  std::vector<char> used(mesh_.spheres.size(), 0);
  for (const Segment& s : mesh_.segments) used[s.a] = used[s.b] = 1;
  for (const Triangle& t : mesh_.triangles) used[t.a] = used[t.b] = used[t.c] = 1;
  for (uint32_t i = 0; i < mesh_.spheres.size(); ++i) {
    if (used[i]) continue;
    primitives_.push_back(makeSphere(mesh_.spheres[i]));
    sources_.push_back({PrimitiveKind::Sphere, i});
  }
  for (uint32_t i = 0; i < mesh_.segments.size(); ++i) {
    const Segment& s = mesh_.segments[i];
    primitives_.push_back(makeRoundCone(mesh_.spheres[s.a], mesh_.spheres[s.b]));
    sources_.push_back({PrimitiveKind::RoundCone, i});
  }
  for (uint32_t i = 0; i < mesh_.triangles.size(); ++i) {
    const Triangle& t = mesh_.triangles[i];
    primitives_.push_back(makeWedge(mesh_.spheres[t.a], mesh_.spheres[t.b], mesh_.spheres[t.c]));
    sources_.push_back({PrimitiveKind::Wedge, i});
  }
  std::vector<Aabb> boxes;
  boxes.reserve(primitives_.size());
  for (const Primitive& p : primitives_) {
    boxes.push_back(spheremesh::bounds(p));
    bounds_.grow(boxes.back());
  }
  // Float distances carry errors of a few ulps of the coordinates involved: scale the boundary
  // tolerance by the largest of the shape's size and its distance from the origin.
  float scale = std::max({glm::length(bounds_.extent()), std::abs(bounds_.min.x),
                          std::abs(bounds_.min.y), std::abs(bounds_.min.z), std::abs(bounds_.max.x),
                          std::abs(bounds_.max.y), std::abs(bounds_.max.z), 1e-20f});
  // Pruning boxes grow by a few ulps so that the rounded box distance stays a lower bound of the
  // rounded primitive distance.
  const glm::vec3 pad(4e-7f * scale);
  for (Aabb& b : boxes) b = {b.min - pad, b.max + pad};
  bvh_ = Bvh::build(boxes, {.maxLeafSize = 4});
  rayBounds_.reserve(primitives_.size());
  for (const Primitive& p : primitives_) rayBounds_.push_back(makeRayBound(p, pad.x));
  wedgeRays_.reserve(primitives_.size());
  for (const Primitive& p : primitives_) wedgeRays_.push_back(makeWedgeRay(p));
  if (settings.rayTraversal == RayTraversal::Wide) collapseToWide(bvh_, wideNodes_);
  tolerance_ = 4e-6f * scale;
  if (settings.candidateGrid) buildGrid();
  if (settings.rayPieces) buildRayPieces();
}

// The union's boundary lies on its primitives' boundaries, and each primitive's boundary on its
// corner spheres, its edge cones' lateral surfaces and (a wedge with tangent planes) its two
// tangent triangles (raycast.cpp's header). Primitives sharing a sphere or an edge share those
// pieces: each is listed once, for the lowest-index primitive that has it (same floats, so exact
// keys). A piece strictly inside another primitive (with the boundary tolerance to spare) holds no
// boundary point and is left out: a convex primitive holds a sphere when it holds its centre
// deeper than the radius, an edge cone when it holds both end spheres, and a triangle when it holds
// its corners.
void Shape::buildRayPieces() {
  pieces_.clear();
  // A piece's identity: its kind, then its spheres' exact values (a face, never shared, by its
  // primitive and index).
  struct Key {
    RayPieceKind kind;
    uint32_t primitive, index;
    float v[8];
    bool operator<(const Key& o) const {
      if (kind != o.kind) return kind < o.kind;
      if (primitive != o.primitive) return primitive < o.primitive;
      if (index != o.index) return index < o.index;
      return std::lexicographical_compare(v, v + 8, o.v, o.v + 8);
    }
  };
  auto sphereKey = [](const Sphere& a) {
    return Key{RayPieceKind::Sphere, 0, 0, {a.center.x, a.center.y, a.center.z, a.radius}};
  };
  std::set<Key> seen;
  std::vector<Aabb> boxes;
  const float pad = 0.1f * tolerance_, deep = -tolerance_;
  // (The bounding sphere first: it holds whatever its primitive holds, and rules most out.)
  auto within = [&](glm::vec3 c, float r, uint32_t q) {
    const Sphere& bs = primitives_[q].boundingSphere;
    return glm::length(c - bs.center) + r < bs.radius;
  };
  auto holds = [&](const Sphere& a, uint32_t q) {
    return within(a.center, a.radius, q) &&
           spheremesh::signedDistance(primitives_[q], a.center) + a.radius < deep;
  };
  auto add = [&](uint32_t i, RayPieceKind kind, uint8_t index, const Sphere* a, const Sphere* b,
                 const glm::vec3* tri) {
    Key key{};
    Aabb box;
    if (tri) {
      box = {tri[0], tri[0]};
      box.grow(Aabb{tri[1], tri[1]});
      box.grow(Aabb{tri[2], tri[2]});
      key = {RayPieceKind::Face, i, index, {}};
    } else {
      box = {a->center - glm::vec3(a->radius), a->center + glm::vec3(a->radius)};
      key = sphereKey(*a);
      if (b) {
        // The lateral surface is the frustum between the two tangent circles: its box is the
        // two discs' boxes (a disc of radius rho about axis u reaches rho sqrt(1 - u_i^2) along
        // axis i), much tighter than the spheres' on a slanted cone; grown by the band's seam
        // tolerance, which lets crossings up to eps past the circles along the axis count (eps / c
        // along the slanted surface). A nearly flat cone (c small) keeps the spheres' box.
        const glm::vec3 e = b->center - a->center;
        const float len = glm::length(e), dr = b->radius - a->radius;
        // (len > |dr| in exact arithmetic, or there is no lateral surface; rounding, or a length
        // whose square underflows, may say otherwise: then the spheres' box.)
        const float sl = len > std::abs(dr) ? dr / len : 1.0f;
        const float c = std::sqrt(std::max(0.0f, 1.0f - sl * sl));
        if (c > 1e-2f) {
          const glm::vec3 u = e / len;
          const glm::vec3 reach =
              glm::sqrt(glm::max(glm::vec3(0.0f), glm::vec3(1.0f) - u * u)) + glm::vec3(1e-6f);
          const float eps = 2e-5f * (len + a->radius + b->radius) / c;
          const glm::vec3 m0 = a->center - sl * a->radius * u;
          const glm::vec3 m1 = b->center - sl * b->radius * u;
          box = {m0 - c * a->radius * reach, m0 + c * a->radius * reach};
          box.grow({m1 - c * b->radius * reach, m1 + c * b->radius * reach});
          box = {box.min - glm::vec3(eps), box.max + glm::vec3(eps)};
        } else {
          const float eps = 2e-5f * (len + a->radius + b->radius);
          box.grow({b->center - glm::vec3(b->radius), b->center + glm::vec3(b->radius)});
          box = {box.min - glm::vec3(eps), box.max + glm::vec3(eps)};
        }
        Key kb = sphereKey(*b);
        if (kb < key) std::swap(key, kb);
        std::copy(kb.v, kb.v + 4, key.v + 4);
        key.kind = RayPieceKind::Lateral;
      }
    }
    if (!seen.insert(key).second) return;
    bool inside = false;
    bvh_.queryBox(box, [&](uint32_t q) {
      if (tri)
        inside = std::all_of(tri, tri + 3, [&](glm::vec3 x) {
          return within(x, 0.0f, q) && spheremesh::signedDistance(primitives_[q], x) < deep;
        });
      else
        inside = holds(*a, q) && (!b || holds(*b, q));
      return !inside;
    });
    if (inside) return;
    RayPiece piece{i, kind, index, primitives_[i].boundingSphere.center};
    const Primitive& p = primitives_[i];
    if (kind == RayPieceKind::Sphere) {
      piece.a = a->center, piece.r = a->radius;
    } else if (kind == RayPieceKind::Lateral) {  // as raycast.cpp's coneCrossings() forms them
      const RoundConeData& k = p.cones[index];
      const LateralBand b = lateralBand(k);
      piece.s = b.s, piece.c2 = 1.0f - b.s * b.s;
      piece.a = k.c0, piece.r = k.r0, piece.u = k.axis;
      piece.bandLo = b.lo - b.eps, piece.bandHi = b.hi + b.eps;
    } else {
      piece.a = tri[0], piece.u = tri[1], piece.v = tri[2];
      piece.n = index == 0 ? p.nPlus : p.nMinus;
    }
    pieces_.push_back(piece);
    boxes.push_back({box.min - glm::vec3(pad), box.max + glm::vec3(pad)});
  };
  for (uint32_t i = 0; i < primitives_.size(); ++i) {
    const Primitive& p = primitives_[i];
    for (uint8_t k = 0; k < p.cornerCount; ++k)
      add(i, RayPieceKind::Sphere, k, &p.corners[k], nullptr, nullptr);
    const uint8_t cones = p.kind == PrimitiveKind::Wedge ? 3 : p.kind == PrimitiveKind::RoundCone;
    for (uint8_t k = 0; k < cones; ++k)
      if (p.cones[k].length > 0.0f)
        add(i, RayPieceKind::Lateral, k, &p.corners[k], &p.corners[(k + 1) % p.cornerCount],
            nullptr);
    if (p.kind == PrimitiveKind::Wedge && p.hasTangentPlanes)
      for (uint8_t f = 0; f < 2; ++f) {
        const glm::vec3 n = f == 0 ? p.nPlus : p.nMinus;
        glm::vec3 tri[3];  // formed as raycast.cpp forms the tangent triangle
        for (int k = 0; k < 3; ++k) tri[k] = p.corners[k].center + p.corners[k].radius * n;
        add(i, RayPieceKind::Face, f, nullptr, nullptr, tri);
      }
  }
  collapseToWide(Bvh::build(boxes, {.maxLeafSize = 2}), pieceNodes_);
  for (WideNode& n : pieceNodes_)
    for (uint32_t l = 0; l < n.count; ++l)
      if (n.child[l] & kWidePrimitive)
        n.kinds[int(pieces_[n.child[l] & ~kWidePrimitive].kind)] |= uint8_t(1u << l);
}

namespace {

// One candidate of a box of cells: a primitive and its signed distance at the box centre.
struct Candidate {
  uint32_t primitive;
  float distance;
};

// Recursive construction of the grid's candidate lists: a box of cells keeps those of its
// parent's candidates that pass the 2h cut at its centre, then is halved along its longest side
// down to single cells. Every primitive that wins somewhere in a box wins somewhere in the box
// that holds it, so the parent's list holds the child's, and the nearest at the centre is in it.
struct GridBuilder {
  const std::vector<Primitive>& primitives;
  glm::vec3 origin;
  float cell;
  int size[3];
  // Float distances are off by a few ulps of the shape's scale: the slack (the boundary
  // tolerance, far above that) keeps the cut and the keys conservative, so the grid answer is
  // the brute-force minimum exactly.
  float slack;
  std::vector<Candidate> arena;   // the lists of the boxes on the recursion path, end to end
  std::vector<Candidate> leaves;  // final lists, in visiting order
  std::vector<std::pair<uint32_t, uint32_t>> cellRange;  // per cell: first, count in leaves

  glm::vec3 centre(const int lo[3], const int hi[3]) const {
    if (hi[0] - lo[0] == 1 && hi[1] - lo[1] == 1 && hi[2] - lo[2] == 1)
      return cellCenter(origin, cell, lo[0], lo[1], lo[2]);
    return origin + 0.5f * cell *
                        glm::vec3(float(lo[0] + hi[0]), float(lo[1] + hi[1]), float(lo[2] + hi[2]));
  }

  // Box [lo, hi) of cells with centre c; its parent's list is arena[begin, end), sorted by
  // distance at the parent's centre, which is @p step away from c.
  void refine(const int lo[3], const int hi[3], glm::vec3 c, size_t begin, size_t end, float step) {
    const glm::vec3 span(float(hi[0] - lo[0]), float(hi[1] - lo[1]), float(hi[2] - lo[2]));
    const float h = 0.5f * cell * glm::length(span) * (1.0f + 1e-5f);  // rounded up
    const float margin = 2.0f * (h + slack) + slack;
    // The parent's nearest first gives a good best; a later candidate whose parent distance
    // minus the step (a lower bound at c, 1-Lipschitz) is past the cut ends the scan, since the
    // list is sorted by that distance and the cut only falls.
    const size_t mine = arena.size();
    float best = INFINITY;
    for (size_t k = begin; k < end; ++k) {
      const Candidate parent = arena[k];
      if (parent.distance - step > best + margin) break;
      const float d = signedDistance(primitives[parent.primitive], c);
      best = std::min(best, d);
      arena.push_back({parent.primitive, d});
    }
    const float cut = best + 2.0f * (h + slack);
    size_t keep = mine;
    for (size_t k = mine; k < arena.size(); ++k)
      if (arena[k].distance <= cut) arena[keep++] = arena[k];
    arena.resize(keep);
    std::sort(arena.begin() + mine, arena.end(), [](const Candidate& a, const Candidate& b) {
      return a.distance < b.distance || (a.distance == b.distance && a.primitive < b.primitive);
    });
    if (span.x * span.y * span.z == 1.0f) {
      const size_t index = (size_t(lo[2]) * size[1] + lo[1]) * size[0] + lo[0];
      cellRange[index] = {uint32_t(leaves.size()), uint32_t(keep - mine)};
      leaves.insert(leaves.end(), arena.begin() + mine, arena.end());
    } else {
      int axis = 0;
      for (int a = 1; a < 3; ++a)
        if (hi[a] - lo[a] > hi[axis] - lo[axis]) axis = a;
      const int mid = lo[axis] + (hi[axis] - lo[axis]) / 2;
      int hiA[3] = {hi[0], hi[1], hi[2]}, loB[3] = {lo[0], lo[1], lo[2]};
      hiA[axis] = loB[axis] = mid;
      const glm::vec3 ca = centre(lo, hiA), cb = centre(loB, hi);
      // Steps rounded up a little: they must not understate the distance.
      refine(lo, hiA, ca, mine, keep, glm::length(ca - c) * (1.0f + 1e-5f) + slack);
      refine(loB, hi, cb, mine, keep, glm::length(cb - c) * (1.0f + 1e-5f) + slack);
    }
    arena.resize(mine);
  }
};

}  // namespace

void Shape::buildGrid() {
  const size_t n = primitives_.size();
  if (n > kGridMaxPrimitives) return;
  const glm::vec3 margin(kGridMargin * glm::length(bounds_.extent()));
  const glm::vec3 origin = bounds_.min - margin;
  const glm::vec3 extent = bounds_.extent() + 2.0f * margin;
  const float count = std::min(kGridMaxCells, kGridCellsPerPrimitive * float(n));
  const float cell = std::cbrt(extent.x * extent.y * extent.z / count);
  // A point-like shape or one whose volume over- or underflows gets no grid.
  if (!(cell > 0.0f) || !std::isfinite(cell)) return;
  GridBuilder b{primitives_, origin, cell, {}, tolerance_, {}, {}, {}};
  for (int a = 0; a < 3; ++a) b.size[a] = std::max(1, int(std::ceil(extent[a] / cell)));
  const size_t cells = size_t(b.size[0]) * b.size[1] * b.size[2];
  b.cellRange.resize(cells);
  // The root list: every primitive, "at distance -inf" so that none is cut before evaluation.
  for (uint32_t j = 0; j < n; ++j) b.arena.push_back({j, -INFINITY});
  const int lo[3] = {0, 0, 0};
  b.refine(lo, b.size, b.centre(lo, b.size), 0, n, 0.0f);

  cellStart_.assign(1, 0);
  cellStart_.reserve(cells + 1);
  cellEntries_.reserve(b.leaves.size());
  for (size_t i = 0; i < cells; ++i) {
    const glm::vec3 c = cellCenter(origin, cell, int(i % b.size[0]), int(i / b.size[0] % b.size[1]),
                                   int(i / (size_t(b.size[0]) * b.size[1])));
    const auto [first, length] = b.cellRange[i];
    for (uint32_t k = first; k < first + length; ++k) {
      const Candidate& cand = b.leaves[k];
      const glm::vec3 normal = spheremesh::closest(primitives_[cand.primitive], c).normal;
      CellEntry e{cand.distance - tolerance_, {}, uint8_t(cand.primitive)};
      for (int a = 0; a < 3; ++a)  // |normal| <= 1: round to nearest, no clamp needed
        e.normal[a] = int8_t(std::floor(kNormalScale * normal[a] + 0.5f));
      cellEntries_.push_back(e);
    }
    cellStart_.push_back(uint32_t(cellEntries_.size()));
  }
  gridOrigin_ = origin;
  gridCell_ = cell;
  gridInvCell_ = 1.0f / cell;
  for (int a = 0; a < 3; ++a) gridSize_[a] = b.size[a];
}

SPHEREMESH_FLATTEN float Shape::nearest(glm::vec3 p, uint32_t* winner) const {
  const glm::vec3 f = (p - gridOrigin_) * gridInvCell_;
  // False for NaN coordinates and when there is no grid (size 0).
  if (f.x >= 0.0f && f.y >= 0.0f && f.z >= 0.0f && f.x < float(gridSize_[0]) &&
      f.y < float(gridSize_[1]) && f.z < float(gridSize_[2])) {
    const int x = int(f.x), y = int(f.y), z = int(f.z);
    const size_t cell = (size_t(z) * gridSize_[1] + y) * gridSize_[0] + x;
    const glm::vec3 offset = p - cellCenter(gridOrigin_, gridCell_, x, y, z);
    const float r = glm::length(offset);
    const glm::vec3 scaled = offset * (1.0f / kNormalScale);
    const float planeSlack = kNormalError * r;
    const CellEntry* e = cellEntries_.data() + cellStart_[cell];
    const CellEntry* end = cellEntries_.data() + cellStart_[cell + 1];
    uint32_t win = e->primitive;
    float best = spheremesh::signedDistance(primitives_[win], p);
    // Sorted by key: once key - r cannot beat best, no later candidate can.
    for (++e; e != end && e->key - r < best; ++e) {
      const float plane = e->key + float(e->normal[0]) * scaled.x + float(e->normal[1]) * scaled.y +
                          float(e->normal[2]) * scaled.z - planeSlack;
      if (!(plane < best)) continue;
      const float d = spheremesh::signedDistance(primitives_[e->primitive], p);
      if (d < best) {
        best = d;
        win = e->primitive;
      }
    }
    if (winner) *winner = win;
    return best;
  }
  return bvh_.nearest(
      p, [&](uint32_t i, float best) { return boundedDistance(i, p, best); }, INFINITY, winner);
}

float Shape::signedDistance(glm::vec3 p) const {
  return nearest(p, nullptr);
}

ShapeClosest Shape::closest(glm::vec3 p) const {
  uint32_t winner = 0;
  nearest(p, &winner);
  // Nothing wins for a NaN point (every bound compares false): answer with primitive 0, whose
  // closest() is NaN too, rather than index out of range.
  if (winner >= primitives_.size()) winner = 0;
  ClosestPoint c = spheremesh::closest(primitives_[winner], p);
  return {c.distance, c.point, c.normal, winner};
}

bool Shape::contains(glm::vec3 p) const {
  // queryPoint stops (returns false) at the first primitive that contains p.
  return !bvh_.queryPoint(p, [&](uint32_t i) { return !spheremesh::contains(primitives_[i], p); });
}

glm::vec3 Shape::projectToBoundary(glm::vec3 p) const {
  ShapeClosest first = closest(p);
  // Outside (or on) the union: the nearest primitive's closest point is on the union's boundary,
  // since a primitive containing it would be nearer to p.
  if (first.distance >= -tolerance_) return first.point;
  glm::vec3 x = first.point;
  glm::vec3 direction = first.normal;
  for (int step = 0; step < kProjectionSteps; ++step) {
    // Project out of the primitive x is shallowest in: the shortest move that leaves one.
    uint32_t pick = UINT32_MAX;
    float pickDepth = 0.0f;
    bvh_.queryPoint(x, [&](uint32_t i) {
      float d = spheremesh::signedDistance(primitives_[i], x);
      if (d < -tolerance_ && (pick == UINT32_MAX || d > pickDepth)) {
        pick = i;
        pickDepth = d;
      }
    });
    if (pick == UINT32_MAX) return x;
    ClosestPoint c = spheremesh::closest(primitives_[pick], x);
    x = c.point;
    direction = c.normal;
  }
  // Fallback: march outward along the last normal. Inside the union the distance to its
  // boundary is at least minus the union's signed distance (each primitive's depth), so a step
  // of that length never crosses it.
  for (int step = 0; step < kMarchSteps; ++step) {
    float d = signedDistance(x);
    if (d >= -tolerance_) break;
    x += std::max(-d, 0.5f * tolerance_) * direction;
  }
  return x;
}

void Shape::signedDistances(std::span<const glm::vec3> points, std::span<float> out) const {
  assert(points.size() == out.size());
  const size_t n = std::min(points.size(), out.size());
  for (size_t i = 0; i < n; ++i) out[i] = signedDistance(points[i]);
}

}  // namespace spheremesh
