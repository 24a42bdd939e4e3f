#pragma once
/// @file cloth.h
/// Cloth as XPBD particles (particles.h) joined by stretch, shear and bending distance
/// constraints, each type with its own compliance (Macklin et al. 2016, section 4; Müller et al.
/// 2007, "Position Based Dynamics", for the constraint set). Every particle collides as a
/// sphere of diameter thickness; collision and coupling with bodies live in PhysicsWorld.

#include <array>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "spheremesh/particles.h"

namespace spheremesh {

/// Index pair of a constraint given explicitly in a ClothDef.
using ParticlePair = std::array<uint32_t, 2>;

/// Everything needed to create a cloth. When stretch, shear and bend are all empty, they are
/// derived from the triangles: every edge is a stretch constraint and every pair of vertices
/// opposite an interior edge a bending one (a triangle mesh has no separate shear).
struct ClothDef {
  std::vector<glm::vec3> positions;                ///< Rest and initial positions, world, m.
  std::vector<std::array<uint32_t, 3>> triangles;  ///< Faces over positions (mass, drawing).
  std::vector<ParticlePair> stretch;               ///< Explicit stretch pairs (optional).
  std::vector<ParticlePair> shear;                 ///< Explicit shear pairs (optional).
  std::vector<ParticlePair> bend;                  ///< Explicit bending pairs (optional).
  std::vector<uint32_t> pinned;                    ///< Particles held in place (inverse mass 0).
  float areaDensity = 0.2f;        ///< kg/m^2; each particle gets a third of its faces' mass.
  float thickness = 0.02f;         ///< Diameter of each particle's collision sphere, m, > 0.
  float stretchCompliance = 0.0f;  ///< m/N (XPBD alpha); 0 is inextensible.
  float shearCompliance = 1e-6f;   ///< m/N.
  float bendCompliance = 1e-3f;    ///< m/N; larger is floppier.
  float damping = 0.2f;            ///< Velocity damping, 1/s.
  float staticFriction = 0.5f;     ///< Against colliders (combined with theirs).
  float dynamicFriction = 0.3f;    ///< Against colliders (combined with theirs).
};

/// A cloth of @p countU x @p countV particles (each >= 2) on the rectangle origin + s axisU +
/// t axisV, s, t in [0, 1]: stretch along grid lines, shear on both quad diagonals, bending
/// between particles two apart along grid lines; triangles split each quad. Particle (i, j) is
/// index j * countU + i. Other ClothDef fields keep their defaults.
ClothDef makeGridCloth(glm::vec3 origin, glm::vec3 axisU, glm::vec3 axisV, uint32_t countU,
                       uint32_t countV);

/// Distance constraints of one kind laid out for the solver: greedily coloured in definition
/// order so that no two constraints of a colour share a particle (a colour is solved four or eight
/// at a time in SIMD lanes and the pass stays Gauss-Seidel), each colour padded to a multiple of
/// 8 with no-op slots on the spare particle (index = particle count).
struct ConstraintBatches {
  std::vector<uint32_t> a;            ///< First particle of each slot.
  std::vector<uint32_t> b;            ///< Second particle of each slot.
  std::vector<float> restLength;      ///< Rest length of each slot, m.
  std::vector<uint32_t> colourStart;  ///< Colour k is slots [colourStart[k], colourStart[k+1]).
  uint32_t spare = 0;                 ///< Particle count when built (the padding's index).
};

/// A cloth owned by a PhysicsWorld.
struct Cloth {
  Particles particles;                             ///< State.
  std::vector<float> mass;                         ///< kg per particle, pinned ones included.
  std::vector<std::array<uint32_t, 3>> triangles;  ///< From the definition.
  std::vector<DistanceConstraint> stretch;         ///< Stretch constraints.
  std::vector<DistanceConstraint> shear;           ///< Shear constraints.
  std::vector<DistanceConstraint> bend;            ///< Bending constraints.
  float radius = 0.01f;                            ///< Collision radius (thickness / 2), m.
  float stretchCompliance = 0.0f;                  ///< m/N.
  float shearCompliance = 0.0f;                    ///< m/N.
  float bendCompliance = 0.0f;                     ///< m/N.
  float damping = 0.0f;                            ///< 1/s.
  float staticFriction = 0.0f;                     ///< Coefficient.
  float dynamicFriction = 0.0f;                    ///< Coefficient.
  /// Solver layout of stretch, shear and bend (rebuildBatches() after editing those).
  std::array<ConstraintBatches, 3> batches;
  /// Solver state during a step: x, y, z and inverse mass per particle plus the spare (the w
  /// lane lets one 16-byte load fetch everything a constraint needs). Between beginStep() and
  /// endStep() it, not particles.position, is the current position, relative to scratchOrigin.
  std::vector<glm::vec4> scratch;
  /// Positions at the start of the substep during a step (w: inverse mass, as in scratch).
  std::vector<glm::vec4> scratchPrevious;
  /// During a step, scratch and scratchPrevious are relative to this (the first particle's
  /// position at beginStep()): far from the origin a world float loses the digits of a substep's
  /// move, and the velocities taken from the moves with them.
  glm::vec3 scratchOrigin{0.0f};
  /// Velocities during a step (w: 0).
  std::vector<glm::vec4> scratchVelocity;

  /// Pins particle @p i (inverse mass 0, it stays where it is put) or frees it again.
  void setPinned(uint32_t i, bool pinned);
  /// Moves particle @p i to @p p (for pinned particles: a kinematic handle).
  void setPosition(uint32_t i, glm::vec3 p);
  /// One XPBD pass over stretch, shear and bending constraints, in that order, each kind colour
  /// by colour (see ConstraintBatches).
  void solveConstraints(float h);
  /// Recolours stretch, shear and bend into batches (makeCloth() does this once).
  void rebuildBatches();
  /// Loads particles into the solver state for a step of substeps (a PhysicsWorld calls the
  /// substep functions below between this and endStep(), allocation-free after the first).
  void beginStep();
  /// integrateParticles() on the solver state.
  void integrateSubstep(glm::vec3 gravity, float h);
  /// solveConstraints() on the solver state.
  void solveSubstep(float h);
  /// updateParticleVelocities() on the solver state.
  void velocitySubstep(float h, float maxSpeed);
  /// Stores the solver state back into particles (position, previous, velocity).
  void endStep();
};

/// Builds a cloth from @p def; throws spheremesh::Error for non-finite positions, out-of-range
/// indices, a pinned index out of range, thickness <= 0, negative compliance, density, damping
/// or friction, or a particle with no mass that is not pinned (not in any face).
Cloth makeCloth(const ClothDef& def);

}  // namespace spheremesh
