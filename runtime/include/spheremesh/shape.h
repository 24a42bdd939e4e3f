#pragma once
/// @file shape.h
/// A compiled sphere-mesh: its primitives and a BVH over them, for distance, closest-point,
/// containment and boundary-projection queries. Immutable after construction (share it as
/// std::shared_ptr<const Shape>); every const method is thread-safe (no mutable caches).

#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

#include "spheremesh/bvh.h"
#include "spheremesh/primitive.h"
#include "spheremesh/sphere_mesh.h"

namespace spheremesh {

/// Result of Shape::closest().
struct ShapeClosest {
  float distance = 0.0f;               ///< Signed distance to the union (negative inside).
  glm::vec3 point{0.0f};               ///< Closest boundary point of the nearest primitive.
  glm::vec3 normal{0.0f, 0.0f, 1.0f};  ///< Outward unit normal of that primitive at point.
  uint32_t primitive = 0;              ///< Index into Shape::primitives() of the nearest one.
};

/// Which element of the canonical sphere-mesh a primitive came from.
struct PrimitiveSource {
  PrimitiveKind element =
      PrimitiveKind::Sphere;  ///< Sphere, segment (RoundCone) or triangle (Wedge).
  uint32_t index = 0;         ///< Index into mesh().spheres, mesh().segments or mesh().triangles.
};

/// Supporting half-spaces n . (p - c) <= w of one primitive, c its bounding sphere's centre: a
/// wedge's two tangent planes and three edge planes, a round cone's oriented box. Ray casts clip
/// against them before the exact closed form: a conservative entry bound much tighter than the
/// primitive's box or bounding sphere, so fewer exact tests on overlapping primitives. Stored
/// coordinate by coordinate, so that they are clipped four at a time without branches.
struct alignas(16) RayBound {
  float nx[8];  ///< Unit outward normals, x (0 in unused lanes).
  float ny[8];  ///< Normals, y.
  float nz[8];  ///< Normals, z.
  /// Offsets from the bounding sphere's centre, grown by a few ulps so that rounding never cuts
  /// off a grazing hit (1 in unused lanes: a plane that every point is inside).
  float w[8];
  uint32_t count = 0;  ///< Planes in use (0 for a sphere: its bounding sphere is exact).
};

/// A wedge's three edge cones lane by lane (lane i: the edge from corner i to corner i + 1; lane 3
/// repeats lane 0), for ray casts' four-wide first entry (raycast.cpp), with the constants of the
/// scalar cone test precomputed as it computes them. `used` is false where it does not apply: not
/// a wedge with tangent planes, or an edge of length 0.
struct alignas(16) WedgeRay {
  float cx[4], cy[4], cz[4];       ///< Start sphere centres (corner i).
  float c1x[4], c1y[4], c1z[4];    ///< End sphere centres, c0 + L u as the scalar test forms them.
  float ax[4], ay[4], az[4];       ///< Unit axes u.
  float r0[4], r1[4];              ///< Start and end radii.
  float s[4];                      ///< dr / L, the lateral surface's slope.
  float c2[4];                     ///< 1 - s^2.
  float eps[4];                    ///< Seam tolerance 1e-5 (L + r0 + r1).
  float bandLo[4], bandHi[4];      ///< Lateral band -s r0 - eps <= x <= L - s r1 + eps.
  float capLo[4], capHi[4];        ///< Caps: x <= -s r0 + eps (start), x >= L - s r1 - eps (end).
  glm::vec3 tangentCorners[2][3];  ///< Tangent triangles' corners c_i + r_i n (n+, then n-).
  glm::vec3 tangentEdges[2][2];    ///< Their edges b - a and c - a.
  bool used = false;               ///< Whether ray casts use this entry.
};

/// What a RayPiece is.
enum class RayPieceKind : uint8_t {
  Sphere,   ///< A corner sphere (or a sphere primitive): index is the corner.
  Lateral,  ///< The lateral surface of an edge cone between its tangent circles: index is the cone.
  Face,     ///< A wedge's tangent triangle: index 0 on n+, 1 on n-.
};

/// One piece of a shape's boundary for first hits from outside (Shape::rayPieces()): the union's
/// boundary lies on these pieces, so the earliest crossing of any piece from an origin outside the
/// solid is the entry. Its geometry is copied from its primitive, formed as the primitive's own ray
/// test forms it, so a piece gives the crossings the per-primitive test computes.
struct RayPiece {
  uint32_t primitive = 0;                    ///< The lowest-index primitive it belongs to.
  RayPieceKind kind = RayPieceKind::Sphere;  ///< Sphere, lateral surface or tangent triangle.
  uint8_t index = 0;                         ///< Which corner, cone or face of the primitive.
  glm::vec3 anchor{
      0.0f};          ///< The primitive's bounding-sphere centre: casts move the origin near it.
  glm::vec3 a{0.0f};  ///< Sphere: centre; lateral: start centre c0; face: corner 0.
  float r = 0.0f;     ///< Sphere: radius; lateral: start radius r0.
  glm::vec3 u{0.0f};  ///< Lateral: unit axis; face: corner 1.
  float s = 0.0f;     ///< Lateral: slope dr / L.
  glm::vec3 v{0.0f};  ///< Face: corner 2.
  float c2 = 0.0f;    ///< Lateral: 1 - s^2.
  glm::vec3 n{0.0f};  ///< Face: unit normal (n+ or n-).
  float bandLo = 0.0f, bandHi = 0.0f;  ///< Lateral: its band along the axis, with the seam slack.
};

/// A node of the eight-wide BVH that ray casts walk: up to eight children's boxes coordinate by
/// coordinate (tested eight at a time with AVX, four with SSE2), each child a node or a primitive.
/// Collapsed from the binary BVH (Wald et al. 2008, "Getting rid of packets"; Embree's BVH8), so
/// its boxes are the binary tree's node and item boxes.
struct alignas(32) WideNode {
  float lo[3][8];  ///< Children's box minima per axis (unused lanes: +infinity).
  float hi[3][8];  ///< Children's box maxima per axis (unused lanes: -infinity).
  /// Per child: the primitive index with kWidePrimitive set, or the index of a WideNode.
  uint32_t child[8] = {};
  uint32_t count = 0;  ///< Children in use, in lanes [0, count).
  /// Piece trees: bit l of kinds[k] set when child l is a piece of RayPieceKind k (else 0).
  uint8_t kinds[3] = {};
};

/// Flag of WideNode::child for a primitive (clear: a node).
inline constexpr uint32_t kWidePrimitive = 0x80000000u;

/// How ray casts walk the shape (a speed choice: the answers are the same bit for bit).
enum class RayTraversal : uint8_t {
  Wide,    ///< The eight-wide BVH (wideNodes()), the default: a few vector tests per ray.
  Binary,  ///< The binary BVH (bvh()), box by box: kept as the reference the tests compare with.
};

/// Options for compiling a Shape.
struct ShapeSettings {
  /// How ray casts walk the shape (a speed choice only).
  RayTraversal rayTraversal = RayTraversal::Wide;
  /// Also build the candidate grid (shapes of at most 256 primitives; see shape.cpp): signed
  /// distance and closest point of points near the surface get about 4x faster (one exact
  /// primitive evaluation instead of a BVH walk), for about 8 ms of build time and 100-300 KB on a
  /// 60-primitive shape, against about 0.05 ms without. Worth it for a shape that answers tens of
  /// thousands of queries or more; leave it off for one rebuilt often (a deforming collider
  /// rebuilt every step). Answers are the same either way.
  bool candidateGrid = false;
  /// Also list the boundary pieces (rayPieces()) that first hits from outside the shape's bounds
  /// walk instead of the primitives: each corner sphere, edge cone and tangent triangle once,
  /// however many primitives share it, without those strictly inside another primitive. On the
  /// builder's overlapping proxies about half the instructions a ray; the answers agree with the
  /// per-primitive walk's to float rounding (about 1e-6 of the shape's size), not bit for bit.
  /// Costs build time (about 0.8 ms for a 91-primitive proxy, 10x the rest of the build): leave
  /// it off for a shape rebuilt often. Off, every ray takes the per-primitive walk.
  bool rayPieces = true;
};

/// A sphere-mesh compiled for queries. Primitives are, in order: every sphere in no element (by
/// sphere index), then the canonical segments, then the canonical triangles (see canonicalize());
/// spheres that are corners of elements are not separate primitives.
class Shape {
 public:
  /// Compiles @p mesh: validateOrThrow(), canonicalize(), one primitive per element and isolated
  /// sphere, then the BVH (and the candidate grid when @p settings ask for it). Throws
  /// spheremesh::Error for an invalid or empty mesh.
  explicit Shape(const SphereMesh& mesh, const ShapeSettings& settings = {});

  /// Exact signed distance from @p p to the solid (the minimum over primitives).
  float signedDistance(glm::vec3 p) const;
  /// Signed distance, and closest point and normal of the nearest primitive.
  ShapeClosest closest(glm::vec3 p) const;
  /// True when some primitive strictly contains @p p.
  bool contains(glm::vec3 p) const;
  /// Moves @p p onto the boundary of the union: a point outside goes to its closest boundary
  /// point; a point inside is projected out of the primitive it is shallowest in, repeatedly,
  /// until no primitive contains it (Tkach et al. 2016; the seed paper, section 5), with a bounded
  /// number of steps and a march along the last normal as the fallback. The result is on the
  /// boundary up to boundaryTolerance().
  glm::vec3 projectToBoundary(glm::vec3 p) const;
  /// Signed distances of @p points into @p out (same size; asserted).
  void signedDistances(std::span<const glm::vec3> points, std::span<float> out) const;

  /// The primitives, in the order described at the class.
  const std::vector<Primitive>& primitives() const { return primitives_; }
  /// Where primitive @p i came from in mesh().
  PrimitiveSource source(uint32_t i) const { return sources_[i]; }
  /// The canonical sphere-mesh the shape was compiled from.
  const SphereMesh& mesh() const { return mesh_; }
  /// The BVH over the primitives' boxes, padded by a few ulps (item i = primitive i).
  const Bvh& bvh() const { return bvh_; }
  /// Per primitive, the half-spaces that ray casts clip against first (parallel to primitives()).
  const std::vector<RayBound>& rayBounds() const { return rayBounds_; }
  /// Per primitive, the wedge's edge cones for the four-wide ray entry (parallel to primitives()).
  const std::vector<WedgeRay>& wedgeRays() const { return wedgeRays_; }
  /// The eight-wide BVH of the ray casts, root first (empty with RayTraversal::Binary).
  const std::vector<WideNode>& wideNodes() const { return wideNodes_; }
  /// The boundary pieces of first hits from outside (empty unless ShapeSettings::rayPieces).
  const std::vector<RayPiece>& rayPieces() const { return pieces_; }
  /// The eight-wide BVH over rayPieces(), root first (lanes with kWidePrimitive hold a piece).
  const std::vector<WideNode>& pieceNodes() const { return pieceNodes_; }
  /// True when the candidate grid was built (asked for, and the shape is small enough).
  bool hasCandidateGrid() const { return !cellStart_.empty(); }
  /// Bounds of the solid.
  Aabb bounds() const { return bounds_; }
  /// Distance within which projectToBoundary() counts a point as on the boundary: a small
  /// multiple of float precision at the shape's scale.
  float boundaryTolerance() const { return tolerance_; }

 private:
  // One candidate of a grid cell (see shape.cpp): key = its signed distance at the cell centre
  // minus a slack, the normal there quantised to int8 (for the plane bound), its index.
  struct CellEntry {
    float key;
    int8_t normal[3];
    uint8_t primitive;
  };

  // Minimum signed distance over primitives and (when given) the primitive that has it.
  float nearest(glm::vec3 p, uint32_t* winner) const;
  // Builds the candidate grid (small shapes only; see shape.cpp).
  void buildGrid();
  // Lists the boundary pieces and their eight-wide BVH (see ShapeSettings::rayPieces).
  void buildRayPieces();
  // Signed distance of primitive i, or infinity when its bounding sphere shows it cannot beat
  // best.
  float boundedDistance(uint32_t i, glm::vec3 p, float best) const;

  SphereMesh mesh_;
  std::vector<Primitive> primitives_;
  std::vector<PrimitiveSource> sources_;
  Bvh bvh_;
  std::vector<RayBound> rayBounds_;
  std::vector<WedgeRay> wedgeRays_;
  std::vector<WideNode> wideNodes_;
  std::vector<RayPiece> pieces_;
  std::vector<WideNode> pieceNodes_;
  Aabb bounds_;
  float tolerance_ = 0.0f;

  // Candidate grid: cells of side gridCell_ from gridOrigin_, gridSize_ of them per axis (all 0
  // when there is no grid); cell c's candidates are cellEntries_[cellStart_[c], cellStart_[c+1]).
  glm::vec3 gridOrigin_{0.0f};
  float gridCell_ = 0.0f;
  float gridInvCell_ = 0.0f;
  int gridSize_[3] = {0, 0, 0};
  std::vector<uint32_t> cellStart_;
  std::vector<CellEntry> cellEntries_;
};

}  // namespace spheremesh
