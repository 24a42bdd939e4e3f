#pragma once
/// @file deforming_shape.h
/// A sphere-mesh whose sphere centres and radii change over time while its elements stay the
/// same: keyframes interpolated linearly, looping or held at the ends. This is what an animated
/// collider (a skinned character proxy, a pulsing blob) is; PhysicsWorld rebuilds its Shape each
/// step and takes each sphere's velocity into account at contacts.

#include <span>
#include <vector>

#include "spheremesh/sphere_mesh.h"

namespace spheremesh {

/// The spheres of a deforming sphere-mesh at one time.
struct SphereKeyframe {
  float time = 0.0f;            ///< Seconds; strictly increasing across keyframes.
  std::vector<Sphere> spheres;  ///< One per sphere of the mesh, same order.
};

/// Keyframed sphere-mesh: the elements of a fixed mesh over spheres that move and grow.
class DeformingShape {
 public:
  /// @p mesh gives the elements (its spheres are the rest pose, unused when keyframes exist);
  /// @p keys must be non-empty, with strictly increasing finite times and exactly
  /// mesh.spheres.size() valid spheres each; @p loop repeats the clip (duration = last - first
  /// time). Throws spheremesh::Error naming the problem.
  DeformingShape(SphereMesh mesh, std::vector<SphereKeyframe> keys, bool loop = true);

  /// The spheres at time @p t (seconds; clamped or wrapped into the clip).
  std::vector<Sphere> spheresAt(double t) const;
  /// The whole mesh at time @p t.
  SphereMesh meshAt(double t) const;
  /// The elements (and rest spheres).
  const SphereMesh& mesh() const { return mesh_; }
  /// The keyframes.
  std::span<const SphereKeyframe> keys() const { return keys_; }
  /// Clip length in seconds (0 for a single keyframe).
  float duration() const { return keys_.back().time - keys_.front().time; }

 private:
  SphereMesh mesh_;
  std::vector<SphereKeyframe> keys_;
  bool loop_;
};

}  // namespace spheremesh
