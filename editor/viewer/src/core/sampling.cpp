#include "spheremesh/viewer/sampling.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include <glm/geometric.hpp>

#include "spheremesh/primitive.h"

namespace spheremesh::viewer {

namespace {

// No element gets more than this many intervals per side, so absurd tolerances stay finite.
constexpr double kMaxSubdivisions = 100000.0;

// The smallest drawn radius of a sphere of boundary radius r over the blend range: the drawn
// radius is linear in the blend, so one end of the range gives it.
float smallestShown(float r, const SamplingSettings& s) {
  float lo = r + (s.thinRadius - r) * s.blendLow;
  float hi = r + (s.thinRadius - r) * s.blendHigh;
  return std::min(lo, hi);
}

size_t subdivisions(double length, double spacing) {
  double n = std::ceil(length / spacing);
  return size_t(std::clamp(n, 1.0, kMaxSubdivisions));
}

// Segment: samples every 2 rho, so any centre is within rho of one.
size_t segmentSubdivisions(const SphereMesh& m, const Segment& e, const SamplingSettings& s,
                           float tolerance) {
  const Sphere &a = m.spheres[e.a], &b = m.spheres[e.b];
  float r = std::min(smallestShown(a.radius, s), smallestShown(b.radius, s));
  return subdivisions(glm::length(b.center - a.center),
                      2.0 * coveringRadius(r, tolerance, s.maxNormalAngle));
}

// Triangle: a barycentric grid whose cells have longest side l; every point of a cell is within
// l / sqrt(3) of a cell corner (equality for the equilateral cell's centroid).
size_t triangleSubdivisions(const SphereMesh& m, const Triangle& t, const SamplingSettings& s,
                            float tolerance) {
  const Sphere &a = m.spheres[t.a], &b = m.spheres[t.b], &c = m.spheres[t.c];
  float r = std::min(
      {smallestShown(a.radius, s), smallestShown(b.radius, s), smallestShown(c.radius, s)});
  float edge = std::max({glm::length(b.center - a.center), glm::length(c.center - b.center),
                         glm::length(a.center - c.center)});
  return subdivisions(edge, std::sqrt(3.0) * coveringRadius(r, tolerance, s.maxNormalAngle));
}

bool facesDrawn(const SamplingSettings& s, size_t triangle) {
  return triangle < s.facesDrawn.size() && s.facesDrawn[triangle] != 0;
}

// The three sides of a triangle whose faces are drawn, as segments.
std::array<Segment, 3> sides(const Triangle& t) {
  return {{{t.a, t.b}, {t.b, t.c}, {t.c, t.a}}};
}

size_t countFor(const SphereMesh& m, const SamplingSettings& s, float tolerance) {
  size_t count = m.spheres.size();
  for (const Segment& e : m.segments) count += segmentSubdivisions(m, e, s, tolerance) - 1;
  for (size_t i = 0; i < m.triangles.size(); ++i) {
    const Triangle& t = m.triangles[i];
    if (facesDrawn(s, i)) {
      for (const Segment& e : sides(t)) count += segmentSubdivisions(m, e, s, tolerance) - 1;
      continue;
    }
    size_t n = triangleSubdivisions(m, t, s, tolerance);
    count += (n + 1) * (n + 2) / 2 - 3;
  }
  return count;
}

}  // namespace

float coveringRadius(float radius, float tolerance, float maxNormalAngle) {
  // A valley between spheres of radius r whose centres are 2 rho apart is r - sqrt(r^2 - rho^2)
  // deep, at most tol when rho^2 <= 2 r tol - tol^2; the normals there lean by asin(rho / r).
  float r = std::max(radius, tolerance);
  float valley = std::sqrt(std::max(2.0f * r * tolerance - tolerance * tolerance, 0.0f));
  float smooth = std::max(r * std::sin(maxNormalAngle), 2.0f * tolerance);
  return std::min(valley, smooth);
}

size_t countSamples(const SphereMesh& mesh, const SamplingSettings& settings) {
  return countFor(mesh, settings, std::max(settings.tolerance, 1e-30f));
}

float effectiveTolerance(const SphereMesh& mesh, const SamplingSettings& settings) {
  float tol = std::max(settings.tolerance, 1e-30f);
  if (settings.maxInstances == 0) return tol;
  for (int i = 0; i < 60; ++i) {
    size_t count = countFor(mesh, settings, tol);
    if (count <= settings.maxInstances) break;
    // Triangle counts go as 1 / tol, segment counts as 1 / sqrt(tol): scaling by the overshoot
    // lands at or under the budget in one or two steps.
    tol *= std::max(1.05f, float(double(count) / double(settings.maxInstances)));
  }
  return tol;
}

std::vector<SphereInstance> sampleSphereMesh(const SphereMesh& mesh,
                                             const SamplingSettings& settings) {
  float tol = effectiveTolerance(mesh, settings);
  std::vector<SphereInstance> out;
  out.reserve(countFor(mesh, settings, tol));
  for (const Sphere& s : mesh.spheres)
    out.push_back({s.center, s.radius, settings.colors.sphere, 0.0f});
  auto sampleSegment = [&](const Segment& e, const glm::vec4& color) {
    const Sphere &a = mesh.spheres[e.a], &b = mesh.spheres[e.b];
    size_t n = segmentSubdivisions(mesh, e, settings, tol);
    for (size_t i = 1; i < n; ++i) {
      float t = float(i) / float(n);
      out.push_back({a.center + t * (b.center - a.center), a.radius + t * (b.radius - a.radius),
                     color, 1.0f});
    }
  };
  for (const Segment& e : mesh.segments) sampleSegment(e, settings.colors.segment);
  for (size_t ti = 0; ti < mesh.triangles.size(); ++ti) {
    const Triangle& tri = mesh.triangles[ti];
    if (facesDrawn(settings, ti)) {
      for (const Segment& e : sides(tri)) sampleSegment(e, settings.colors.triangle);
      continue;
    }
    const Sphere &a = mesh.spheres[tri.a], &b = mesh.spheres[tri.b], &c = mesh.spheres[tri.c];
    size_t n = triangleSubdivisions(mesh, tri, settings, tol);
    float inv = 1.0f / float(n);
    for (size_t i = 0; i <= n; ++i) {
      for (size_t j = 0; i + j <= n; ++j) {
        size_t k = n - i - j;
        if (i == n || j == n || k == n) continue;  // corners are spheres of S
        float wa = float(i) * inv, wb = float(j) * inv, wc = float(k) * inv;
        out.push_back({wa * a.center + wb * b.center + wc * c.center,
                       wa * a.radius + wb * b.radius + wc * c.radius, settings.colors.triangle,
                       1.0f});
      }
    }
  }
  return out;
}

bool wedgeFaces(const Sphere& a, const Sphere& b, const Sphere& c,
                std::vector<glm::vec3>& positions, std::vector<glm::vec3>& normals) {
  const std::optional<TangentTriangles> t = tangentTriangles(makeWedge(a, b, c));
  if (!t) return false;
  const glm::vec3 middle = (a.center + b.center + c.center) / 3.0f;
  for (const std::array<glm::vec3, 3>& face : {t->plus, t->minus}) {
    glm::vec3 n = glm::cross(face[1] - face[0], face[2] - face[0]);
    const float len = glm::length(n);
    if (!(len > 0.0f)) {
      n = glm::vec3(0.0f, 0.0f, 1.0f);  // a sliver: lit two-sided, either normal will do
    } else {
      n /= len;
      // Outward: away from the centres' triangle, which lies inside the wedge.
      if (glm::dot(n, (face[0] + face[1] + face[2]) / 3.0f - middle) < 0.0f) n = -n;
    }
    for (const glm::vec3& p : face) {
      positions.push_back(p);
      normals.push_back(n);
    }
  }
  return true;
}

}  // namespace spheremesh::viewer
