#pragma once
/// @file particles.h
/// Particles and distance constraints for extended position-based dynamics (XPBD): Macklin,
/// Müller, Chentanez 2016, "XPBD: Position-Based Simulation of Compliant Constrained Dynamics",
/// with the one-iteration-per-substep scheme of Macklin et al. 2019, "Small Steps in Physics
/// Simulation". Each substep predicts positions (Verlet-style: velocity from the last two
/// positions), projects constraints once with compliance alpha / h^2, and derives velocities.

#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

namespace spheremesh {

/// A set of point masses in structure-of-arrays form (all vectors have the same size).
struct Particles {
  std::vector<glm::vec3> position;  ///< Current position, world units (m).
  std::vector<glm::vec3> previous;  ///< Position at the start of the substep.
  std::vector<glm::vec3> velocity;  ///< Velocity, m/s.
  std::vector<float> inverseMass;   ///< 1 / mass in 1/kg; 0 pins the particle.

  /// Number of particles.
  size_t size() const { return position.size(); }
  /// Appends a particle at @p p with inverse mass @p w (0: pinned) at rest.
  void add(glm::vec3 p, float w) {
    position.push_back(p);
    previous.push_back(p);
    velocity.push_back(glm::vec3(0.0f));
    inverseMass.push_back(w);
  }
};

/// |x_a - x_b| = restLength, between two particles of one set.
struct DistanceConstraint {
  uint32_t a = 0;           ///< First particle.
  uint32_t b = 0;           ///< Second particle.
  float restLength = 0.0f;  ///< Target distance, m, >= 0.
};

/// Substep prediction: v += h g for free particles, v *= 1 / (1 + h damping) (damping in 1/s,
/// unconditionally stable), previous = position, position += h v. Pinned particles keep their
/// position and have zero velocity.
void integrateParticles(Particles& particles, glm::vec3 gravity, float damping, float h);

/// One Gauss-Seidel pass over @p constraints in order, XPBD with compliance @p compliance (m/N,
/// 0 = rigid): delta lambda = -C / (w_a + w_b + compliance / h^2), lambda starting at 0 each
/// substep (Small Steps: one iteration per substep needs no accumulated lambda).
void solveDistanceConstraints(Particles& particles, std::span<const DistanceConstraint> constraints,
                              float compliance, float h);

/// Substep velocity update v = (position - previous) / h, with speeds clamped to @p maxSpeed
/// (m/s) so that no input can blow the state up.
void updateParticleVelocities(Particles& particles, float h, float maxSpeed);

}  // namespace spheremesh
