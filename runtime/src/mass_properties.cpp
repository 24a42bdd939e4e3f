// Mass properties by grid sampling of the exact signed distance (see mass_properties.h).

#include "spheremesh/mass_properties.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "spheremesh/error.h"

namespace spheremesh {

MassProperties computeMassProperties(const Shape& shape, float density,
                                     const MassSettings& settings) {
  if (!(std::isfinite(density) && density > 0.0f))
    throw Error("mass properties: density must be finite and > 0, got " + std::to_string(density));
  if (settings.resolution < 4 || settings.resolution > 1024)
    throw Error("mass properties: resolution must be in [4, 1024], got " +
                std::to_string(settings.resolution));
  Aabb box = shape.bounds();
  glm::vec3 ext = box.extent();
  float longest = std::max(ext.x, std::max(ext.y, ext.z));
  float maxRadius = 0.0f;
  for (const Sphere& sp : shape.mesh().spheres) maxRadius = std::max(maxRadius, sp.radius);
  // A solid of zero-radius spheres is points, lines and flat triangles: no volume (the coverage
  // estimate below would otherwise credit the cells the set passes through).
  if (!(longest > 0.0f) || !std::isfinite(longest) || !(maxRadius > 0.0f))
    throw Error("mass properties: the solid has zero volume (degenerate shape)");
  const double h = double(longest) / settings.resolution;
  // One extra cell around the box so partially covered boundary cells are all visited.
  int n[3];
  for (int a = 0; a < 3; ++a) n[a] = int(std::ceil(double(ext[a]) / h)) + 2;
  glm::dvec3 origin = glm::dvec3(box.min) - glm::dvec3(h * 0.5);
  // Accumulate in double, relative to the box centre to keep the second moments well scaled.
  glm::dvec3 center = glm::dvec3(box.center());
  double m0 = 0.0;
  glm::dvec3 m1(0.0);
  double sxx = 0, syy = 0, szz = 0, sxy = 0, syz = 0, szx = 0;
  const float hf = float(h);
  for (int k = 0; k < n[2]; ++k) {
    double z = origin.z + (k + 0.5) * h;
    for (int j = 0; j < n[1]; ++j) {
      double y = origin.y + (j + 0.5) * h;
      for (int i = 0; i < n[0]; ++i) {
        double x = origin.x + (i + 0.5) * h;
        float d = shape.signedDistance(glm::vec3(float(x), float(y), float(z)));
        float f = std::clamp(0.5f - d / hf, 0.0f, 1.0f);
        if (f == 0.0f) continue;
        double px = x - center.x, py = y - center.y, pz = z - center.z;
        m0 += f;
        m1 += double(f) * glm::dvec3(px, py, pz);
        sxx += f * px * px, syy += f * py * py, szz += f * pz * pz;
        sxy += f * px * py, syz += f * py * pz, szx += f * pz * px;
      }
    }
  }
  const double cell = h * h * h;
  double volume = m0 * cell;
  if (!(volume > 0.0)) throw Error("mass properties: the solid has zero volume (degenerate shape)");
  glm::dvec3 c = m1 / m0;
  // Central second moments (per unit weight), then the cells' own cube inertia h^2 / 6.
  double cxx = sxx / m0 - c.x * c.x, cyy = syy / m0 - c.y * c.y, czz = szz / m0 - c.z * c.z;
  double cxy = sxy / m0 - c.x * c.y, cyz = syz / m0 - c.y * c.z, czx = szx / m0 - c.z * c.x;
  double mass = volume * double(density);
  double own = h * h / 12.0;  // per axis second moment of a cube; inertia adds two of them
  MassProperties out;
  out.volume = float(volume);
  out.mass = float(mass);
  out.centerOfMass = glm::vec3(c + center);
  glm::dmat3 I(0.0);
  I[0][0] = mass * (cyy + czz + 2 * own);
  I[1][1] = mass * (czz + cxx + 2 * own);
  I[2][2] = mass * (cxx + cyy + 2 * own);
  I[0][1] = I[1][0] = -mass * cxy;
  I[1][2] = I[2][1] = -mass * cyz;
  I[2][0] = I[0][2] = -mass * czx;
  out.inertia = glm::mat3(I);
  return out;
}

}  // namespace spheremesh
