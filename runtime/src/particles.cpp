// XPBD particles: Macklin, Müller, Chentanez 2016 (XPBD), eq. 18 with lambda reset per substep as
// in Macklin et al. 2019 (Small Steps), section 3.

#include "spheremesh/particles.h"

#include <cmath>

#include <glm/geometric.hpp>

namespace spheremesh {

void integrateParticles(Particles& particles, glm::vec3 gravity, float damping, float h) {
  const float damp = 1.0f / (1.0f + h * damping);
  for (size_t i = 0, n = particles.size(); i < n; ++i) {
    particles.previous[i] = particles.position[i];
    if (particles.inverseMass[i] == 0.0f) {
      particles.velocity[i] = glm::vec3(0.0f);
      continue;
    }
    glm::vec3 v = (particles.velocity[i] + h * gravity) * damp;
    particles.velocity[i] = v;
    particles.position[i] += h * v;
  }
}

void solveDistanceConstraints(Particles& particles, std::span<const DistanceConstraint> constraints,
                              float compliance, float h) {
  const float alphaTilde = compliance / (h * h);
  glm::vec3* x = particles.position.data();
  const float* w = particles.inverseMass.data();
  for (const DistanceConstraint& c : constraints) {
    float wSum = w[c.a] + w[c.b] + alphaTilde;
    if (wSum <= 0.0f) continue;
    glm::vec3 d = x[c.a] - x[c.b];
    float len = std::sqrt(glm::dot(d, d));
    if (len < 1e-12f) continue;  // coincident: no direction to push along
    float dLambda = -(len - c.restLength) / wSum;
    glm::vec3 corr = (dLambda / len) * d;
    x[c.a] += w[c.a] * corr;
    x[c.b] -= w[c.b] * corr;
  }
}

void updateParticleVelocities(Particles& particles, float h, float maxSpeed) {
  const float invH = 1.0f / h;
  const float max2 = maxSpeed * maxSpeed;
  for (size_t i = 0, n = particles.size(); i < n; ++i) {
    if (particles.inverseMass[i] == 0.0f) {
      particles.velocity[i] = glm::vec3(0.0f);
      continue;
    }
    glm::vec3 v = (particles.position[i] - particles.previous[i]) * invH;
    float s2 = glm::dot(v, v);
    if (!(s2 <= max2)) {
      // Over the cap (or NaN): clamp the velocity and the step that produced it alike.
      v = std::isfinite(s2) ? v * (maxSpeed / std::sqrt(s2)) : glm::vec3(0.0f);
      particles.position[i] = particles.previous[i] + h * v;
    }
    particles.velocity[i] = v;
  }
}

}  // namespace spheremesh
