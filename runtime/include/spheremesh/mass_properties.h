#pragma once
/// @file mass_properties.h
/// Mass, centre of mass and inertia tensor of a sphere-mesh solid of uniform density, by dense
/// sampling on a grid with the exact signed distance (Shape::signedDistance): each cell counts
/// with the fraction of it inside, estimated from the distance at its centre (linear across one
/// cell width), and with its own inertia as a small cube. Converges as O(h^2) for smooth
/// boundaries; tests compare with closed forms for a sphere, a capsule and a rounded slab.

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "spheremesh/shape.h"

namespace spheremesh {

/// How finely to sample.
struct MassSettings {
  int resolution = 64;  ///< Grid cells along the longest side of the bounds, in [4, 1024].
};

/// Mass properties of a solid, in the shape's frame.
struct MassProperties {
  float volume = 0.0f;           ///< m^3.
  float mass = 0.0f;             ///< kg (volume * density).
  glm::vec3 centerOfMass{0.0f};  ///< Shape coordinates, m.
  glm::mat3 inertia{0.0f};       ///< About the centre of mass, shape axes, kg m^2.
};

/// Integrates @p shape at @p density (kg/m^3, finite, > 0). Throws spheremesh::Error for a bad
/// density or resolution, and for a solid whose sampled volume is zero (all radii zero, or far
/// below one cell). Deterministic: the same shape and settings give the same bits.
MassProperties computeMassProperties(const Shape& shape, float density,
                                     const MassSettings& settings = {});

}  // namespace spheremesh
