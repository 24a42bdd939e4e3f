#pragma once
/// @file sampling.h
/// Area-uniform random point clouds, with normals, on a triangle mesh and on the boundary of a
/// sphere-mesh's solid: the inputs of the Hausdorff assessment (seed paper, section 5).
///
/// The seed paper sampled the sphere-mesh boundary by drawing a point on a random element, a
/// point on the interpolated sphere there, and projecting it out of every other primitive
/// (after Tkach et al. 2016); that density follows the elements, not the area. Here the
/// boundary of the union is covered by the surfaces of its parts (corner spheres, lateral
/// surfaces of edge cones, tangent triangles of wedges); each part is sampled uniformly by area
/// and a point is kept only when no primitive strictly contains it, so the kept points are
/// uniform by area over the true boundary.

#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "spheremesh/shape.h"
#include "spheremesh/triangle_mesh.h"

namespace spheremesh {

/// A deterministic pseudo-random generator (xoshiro256**, Blackman and Vigna 2018, seeded
/// through splitmix64), with its own distribution math so that a seed gives the same stream
/// on every platform and standard library.
class Rng {
 public:
  /// Seeds the four state words from @p seed through splitmix64 (any seed, 0 included).
  explicit Rng(uint64_t seed);
  /// Next 64 random bits.
  uint64_t next();
  /// Uniform double in [0, 1), 53 random bits.
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }

 private:
  uint64_t s_[4];
};

/// A point on a surface with its outward unit normal and the element it lies on.
struct SurfacePoint {
  glm::vec3 position{0.0f};            ///< Position, in model units.
  glm::vec3 normal{0.0f, 0.0f, 1.0f};  ///< Outward unit normal of the element at position.
  /// Triangle index for mesh samples; for sphere-mesh boundary samples the index in
  /// Shape::primitives() of a primitive whose surface holds the point. UINT32_MAX: none (a
  /// vertex in no face).
  uint32_t element = UINT32_MAX;
};

/// @p count points uniform by area on @p mesh (cumulative-area table and binary search for the
/// face, uniform barycentrics by the square-root map of Osada et al. 2002), with the face's
/// unit normal (counter-clockwise = outward) and index. The same seed gives the same points.
/// Zero-area faces are never chosen; a mesh of zero total area gives no points. Indices must be
/// in range (validateOrThrow).
std::vector<SurfacePoint> sampleTriangleMesh(const TriangleMesh& mesh, size_t count, uint64_t seed);

/// Settings of sampleBoundary().
struct BoundarySampleSettings {
  size_t count = 100000;  ///< Points wanted on the boundary.
  uint64_t seed = 1;      ///< Seed of the random stream; the same seed gives the same points.
  /// Give up after this many candidates per wanted point (the accepted fraction is the share of
  /// the parts' area that is on the boundary; well below 1/100 only for models whose parts are
  /// nearly all swallowed, where the result is then marked incomplete instead of hanging).
  size_t maxCandidatesPerPoint = 200;
  /// A candidate counts as strictly inside a primitive when its signed distance is below
  /// -tolerance x (diagonal of the shape's bounds); absorbs the rounding of the samples.
  float relativeTolerance = 1e-5f;
  /// Threads for the containment tests (1: the calling thread; 0: the hardware count). The
  /// points are the same for every value.
  unsigned threads = 1;
};

/// Result of sampleBoundary().
struct BoundarySamples {
  std::vector<SurfacePoint> points;  ///< Kept points, uniform by area on the boundary.
  double partArea = 0.0;      ///< Total area of the parts' surfaces (an upper bound on area).
  double boundaryArea = 0.0;  ///< Estimated boundary area: kept / candidates x partArea.
  size_t candidates = 0;      ///< Candidates drawn.
  bool complete = false;      ///< True when `count` points were kept.
};

/// Samples the boundary of @p shape's solid uniformly by area (see the file comment). The
/// parts are every distinct corner sphere, the lateral surface between the tangent circles of
/// every distinct edge cone (segments and wedge edges whose end spheres do not contain each
/// other), and the two tangent triangles of every wedge that has tangent planes; each is drawn
/// with probability proportional to its area. Each normal is the part's outward normal. Zero
/// part area (all radii 0) gives no points and complete == false at once.
BoundarySamples sampleBoundary(const Shape& shape, const BoundarySampleSettings& settings = {});

/// Shorthand: sampleBoundary(shape, {count, seed}).points.
std::vector<SurfacePoint> sampleBoundary(const Shape& shape, size_t count, uint64_t seed);

}  // namespace spheremesh
