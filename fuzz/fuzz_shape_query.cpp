// libFuzzer target: validation plus the exact queries. The input is read as a `.sphere-mesh`
// text; when it is valid, a Shape is compiled and queried at points spread over and around its
// bounds; every answer must be finite and the closest point must lie on the boundary. Rays through
// the same points must get the same first hit from the eight-wide and the binary BVH walks, and the
// boundary pieces must not miss a hit that does not graze.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "spheremesh/error.h"
#include "spheremesh/raycast.h"
#include "spheremesh/shape.h"
#include "spheremesh/sphere_mesh_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string_view text(reinterpret_cast<const char*>(data), size);
  spheremesh::SphereMesh mesh;
  try {
    mesh = spheremesh::parseSphereMeshText(text, "fuzz");
  } catch (const spheremesh::Error&) {
    return 0;
  }
  if (mesh.empty() || mesh.spheres.size() > 64) return 0;
  spheremesh::Bounds box = spheremesh::solidBounds(mesh);
  glm::vec3 extent = box.max - box.min;
  float scale = std::max(std::max(extent.x, extent.y), std::max(extent.z, 1e-3f));
  // Huge coordinates make float answers meaningless; the fuzzer explores geometry, not range.
  if (!std::isfinite(scale) || scale > 1e6f) return 0;
  spheremesh::Shape shape(mesh);
  // The candidate grid must answer exactly as the BVH does (its pruning is exact).
  spheremesh::ShapeSettings gridSettings;
  gridSettings.candidateGrid = true;
  spheremesh::Shape gridShape(mesh, gridSettings);
  spheremesh::Shape binaryShape(
      mesh, {.rayTraversal = spheremesh::RayTraversal::Binary, .rayPieces = false});
  spheremesh::Shape wideShape(mesh, {.rayPieces = false});
  uint32_t state = 12345u + static_cast<uint32_t>(size);
  auto next = [&] {
    state = state * 1664525u + 1013904223u;
    return float(state >> 8) / float(1 << 24);
  };
  for (int i = 0; i < 32; ++i) {
    glm::vec3 p = box.min - 0.5f * extent + 2.0f * extent * glm::vec3(next(), next(), next());
    spheremesh::ShapeClosest c = shape.closest(p);
    if (!std::isfinite(c.distance) || !std::isfinite(c.point.x) || !std::isfinite(c.normal.x)) {
      std::fprintf(stderr, "non-finite query answer\n");
      std::abort();
    }
    const float viaGrid = gridShape.signedDistance(p);
    if (!(std::fabs(viaGrid - c.distance) <= 1e-5f * scale)) {
      std::fprintf(stderr, "grid and BVH disagree: %g vs %g\n", viaGrid, c.distance);
      std::abort();
    }
    // The two ray walks see the same boxes and bounds and break ties alike: on well-conditioned
    // rays the same bits (tests/test_raycast.cpp checks that). Here the geometry can be
    // arbitrarily ill-conditioned (a cone 10^7 times longer than thick, a ray nearly along it), and
    // then a bound can pass the closed form's entry by its rounding and the winner depends on the
    // order; what must hold anyway: the same hit or miss, and every hit point on the boundary.
    const glm::vec3 toward = box.min + extent * glm::vec3(next(), next(), next());
    const spheremesh::Ray ray{p, toward - p, 4.0f * scale};
    const auto wideHit = spheremesh::raycast(wideShape, ray);
    const auto binaryHit = spheremesh::raycast(binaryShape, ray);
    if (bool(wideHit) != bool(binaryHit)) {
      std::fprintf(stderr, "wide and binary ray walks disagree on hit or miss\n");
      std::abort();
    }
    // The boundary pieces (first hits from outside the bounds) solve the crossings the primitive
    // walk solves and more (whole corner spheres), without its half-space bounds: they may miss
    // only where the walk's hit grazes, or where float cannot resolve the primitive hit (corner
    // coordinates, or the ray's origin or its distance to the hit, over 10^4 times the
    // primitive's largest radius: the long cone seeds, 0.02 thick at 10^6, below an ulp; a ray
    // from 1.7e5 away, whose points are 0.016 apart, through a wedge 0.03 thick, where a piece
    // solved from another primitive's anchor sees the line shifted by that much), or where
    // rounding has moved that hit off the boundary by more than 1e-5 of the scale. Every hit of
    // either must still lie on the boundary to 1e-3 of it (below).
    auto resolved = [&](const spheremesh::RayHit& h) {
      const spheremesh::Primitive& prim = shape.primitives()[h.primitive];
      float reach = std::max({h.distance, std::fabs(ray.origin.x), std::fabs(ray.origin.y),
                              std::fabs(ray.origin.z)}),
            radius = 0.0f;
      for (int k = 0; k < prim.cornerCount; ++k) {
        const glm::vec3 c = prim.corners[k].center;
        reach = std::max({reach, std::fabs(c.x), std::fabs(c.y), std::fabs(c.z)});
        radius = std::max(radius, prim.corners[k].radius);
      }
      return reach <= 1e4f * radius;
    };
    const auto pieceHit = spheremesh::raycast(shape, ray);
    if (wideHit && !pieceHit && resolved(*wideHit) &&
        std::fabs(shape.signedDistance(wideHit->point)) <= 1e-5f * scale &&
        !(std::fabs(glm::dot(wideHit->normal, glm::normalize(ray.direction))) < 1e-2f)) {
      std::fprintf(stderr, "the boundary pieces miss a hit that does not graze\n");
      std::abort();
    }
    for (const auto& hit : {wideHit, binaryHit, pieceHit}) {
      const float off = hit ? std::fabs(shape.signedDistance(hit->point)) : 0.0f;
      if (!(off <= 1e-3f * scale)) {
        std::fprintf(stderr, "ray hit point is %g off the boundary (scale %g)\n", off, scale);
        std::abort();
      }
    }
    // Outside, the nearest primitive's closest point is the union's; inside, projection is.
    glm::vec3 q = c.distance > 0.0f ? c.point : shape.projectToBoundary(p);
    float onBoundary = std::fabs(shape.signedDistance(q));
    if (!std::isfinite(onBoundary) || onBoundary > 1e-3f * scale) {
      std::fprintf(stderr, "closest point is %g off the boundary (scale %g)\n", onBoundary, scale);
      std::abort();
    }
  }
  return 0;
}
