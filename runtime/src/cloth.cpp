// Cloth: XPBD distance constraints (Macklin et al. 2016) of three kinds with their own
// compliance; bending as the distance across each interior edge (Müller et al. 2007, section 4.2
// names this the simpler alternative to the dihedral constraint; it is cheap and stable).

#include "spheremesh/cloth.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <utility>

#include <glm/geometric.hpp>

#include "spheremesh/error.h"

namespace spheremesh {

namespace {

bool finite(glm::vec3 v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

bool nonNegative(float v) {
  return std::isfinite(v) && v >= 0.0f;
}

}  // namespace

ClothDef makeGridCloth(glm::vec3 origin, glm::vec3 axisU, glm::vec3 axisV, uint32_t countU,
                       uint32_t countV) {
  if (countU < 2 || countV < 2) throw Error("grid cloth: needs at least 2 x 2 particles");
  ClothDef d;
  auto id = [countU](uint32_t i, uint32_t j) { return j * countU + i; };
  for (uint32_t j = 0; j < countV; ++j)
    for (uint32_t i = 0; i < countU; ++i)
      d.positions.push_back(origin + axisU * (float(i) / float(countU - 1)) +
                            axisV * (float(j) / float(countV - 1)));
  for (uint32_t j = 0; j < countV; ++j)
    for (uint32_t i = 0; i < countU; ++i) {
      if (i + 1 < countU) d.stretch.push_back({id(i, j), id(i + 1, j)});
      if (j + 1 < countV) d.stretch.push_back({id(i, j), id(i, j + 1)});
      if (i + 1 < countU && j + 1 < countV) {
        d.shear.push_back({id(i, j), id(i + 1, j + 1)});
        d.shear.push_back({id(i + 1, j), id(i, j + 1)});
        // Alternate the split so the triangulation has no preferred direction.
        if ((i + j) % 2 == 0) {
          d.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
          d.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        } else {
          d.triangles.push_back({id(i, j), id(i + 1, j), id(i, j + 1)});
          d.triangles.push_back({id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
        }
      }
      if (i + 2 < countU) d.bend.push_back({id(i, j), id(i + 2, j)});
      if (j + 2 < countV) d.bend.push_back({id(i, j), id(i, j + 2)});
    }
  return d;
}

void Cloth::setPinned(uint32_t i, bool pinned) {
  if (i >= particles.size()) throw Error("cloth: particle index out of range");
  particles.inverseMass[i] = pinned || !(mass[i] > 0.0f) ? 0.0f : 1.0f / mass[i];
  if (pinned) particles.velocity[i] = glm::vec3(0.0f);
}

void Cloth::setPosition(uint32_t i, glm::vec3 p) {
  if (i >= particles.size()) throw Error("cloth: particle index out of range");
  if (!finite(p)) throw Error("cloth: position is not finite");
  particles.position[i] = p;
  particles.previous[i] = p;
}

void Cloth::solveConstraints(float h) {
  solveDistanceConstraints(particles, stretch, stretchCompliance, h);
  solveDistanceConstraints(particles, shear, shearCompliance, h);
  solveDistanceConstraints(particles, bend, bendCompliance, h);
}

Cloth makeCloth(const ClothDef& def) {
  const size_t n = def.positions.size();
  if (n == 0) throw Error("cloth: no particles");
  for (size_t i = 0; i < n; ++i)
    if (!finite(def.positions[i]))
      throw Error("cloth: position " + std::to_string(i) + " is not finite");
  if (!(std::isfinite(def.thickness) && def.thickness > 0.0f))
    throw Error("cloth: thickness must be finite and > 0");
  if (!nonNegative(def.stretchCompliance) || !nonNegative(def.shearCompliance) ||
      !nonNegative(def.bendCompliance))
    throw Error("cloth: compliance must be finite and >= 0");
  if (!(std::isfinite(def.areaDensity) && def.areaDensity > 0.0f))
    throw Error("cloth: areaDensity must be finite and > 0");
  if (!nonNegative(def.damping)) throw Error("cloth: damping must be finite and >= 0");
  if (!nonNegative(def.staticFriction) || !nonNegative(def.dynamicFriction))
    throw Error("cloth: friction must be finite and >= 0");
  auto checkIndex = [n](uint32_t i, const char* what) {
    if (i >= n)
      throw Error(std::string("cloth: ") + what + " index " + std::to_string(i) +
                  " out of range (" + std::to_string(n) + " particles)");
  };
  Cloth c;
  c.triangles = def.triangles;
  c.mass.assign(n, 0.0f);
  for (const auto& t : def.triangles) {
    for (uint32_t i : t) checkIndex(i, "triangle");
    float area = 0.5f * glm::length(glm::cross(def.positions[t[1]] - def.positions[t[0]],
                                               def.positions[t[2]] - def.positions[t[0]]));
    for (uint32_t i : t) c.mass[i] += def.areaDensity * area / 3.0f;
  }
  std::vector<bool> pinned(n, false);
  for (uint32_t i : def.pinned) {
    checkIndex(i, "pinned");
    pinned[i] = true;
  }
  for (size_t i = 0; i < n; ++i) {
    if (!pinned[i] && !(c.mass[i] > 0.0f))
      throw Error("cloth: particle " + std::to_string(i) +
                  " has no mass (in no face of non-zero area) and is not pinned");
    c.particles.add(def.positions[i], pinned[i] ? 0.0f : 1.0f / c.mass[i]);
  }
  auto make = [&](const std::vector<ParticlePair>& pairs, const char* what) {
    std::vector<DistanceConstraint> out;
    out.reserve(pairs.size());
    for (const ParticlePair& p : pairs) {
      checkIndex(p[0], what);
      checkIndex(p[1], what);
      if (p[0] == p[1]) continue;
      out.push_back({p[0], p[1], glm::length(def.positions[p[0]] - def.positions[p[1]])});
    }
    return out;
  };
  if (def.stretch.empty() && def.shear.empty() && def.bend.empty()) {
    // Edges in sorted order (deterministic); remember the opposite vertex of each side.
    std::map<std::pair<uint32_t, uint32_t>, std::vector<uint32_t>> edges;
    for (const auto& t : def.triangles)
      for (int k = 0; k < 3; ++k) {
        uint32_t a = t[k], b = t[(k + 1) % 3], o = t[(k + 2) % 3];
        if (a != b) edges[std::minmax(a, b)].push_back(o);
      }
    std::vector<ParticlePair> stretch, bend;
    for (const auto& [e, opposite] : edges) {
      stretch.push_back({e.first, e.second});
      if (opposite.size() == 2 && opposite[0] != opposite[1])
        bend.push_back({opposite[0], opposite[1]});
    }
    c.stretch = make(stretch, "stretch");
    c.bend = make(bend, "bend");
  } else {
    c.stretch = make(def.stretch, "stretch");
    c.shear = make(def.shear, "shear");
    c.bend = make(def.bend, "bend");
  }
  c.radius = 0.5f * def.thickness;
  c.stretchCompliance = def.stretchCompliance;
  c.shearCompliance = def.shearCompliance;
  c.bendCompliance = def.bendCompliance;
  c.damping = def.damping;
  c.staticFriction = def.staticFriction;
  c.dynamicFriction = def.dynamicFriction;
  return c;
}

}  // namespace spheremesh
