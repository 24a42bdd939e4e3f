// Debug drawing: turns shapes, contacts, rays and a world into callback calls (debug_draw.h).

#include "spheremesh/debug_draw.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "spheremesh/world.h"

namespace spheremesh {

void drawShape(const DebugDraw& draw, const ShapeInstance& inst, DebugColor color) {
  const Transform& t = inst.transform;
  for (const Primitive& p : inst.shape->primitives()) {
    if (draw.drawSphere)
      for (const Sphere& s : cornerSpheres(p))
        draw.drawSphere(toWorld(t, s.center), s.radius * t.scale, color, draw.context);
    if (!draw.drawSegment) continue;
    for (int i = 0; i + 1 < p.cornerCount + (p.cornerCount == 3 ? 1 : 0); ++i)
      draw.drawSegment(toWorld(t, p.corners[i].center),
                       toWorld(t, p.corners[(i + 1) % p.cornerCount].center), color, draw.context);
    if (auto tri = tangentTriangles(p))
      for (const auto* side : {&tri->plus, &tri->minus})
        for (int i = 0; i < 3; ++i)
          draw.drawSegment(toWorld(t, (*side)[i]), toWorld(t, (*side)[(i + 1) % 3]), color,
                           draw.context);
  }
}

void drawContacts(const DebugDraw& draw, std::span<const Contact> contacts, float normalLength,
                  DebugColor color) {
  for (const Contact& c : contacts) {
    if (draw.drawPoint) {
      draw.drawPoint(c.pointA, 6.0f, color, draw.context);
      draw.drawPoint(c.pointB, 4.0f, color, draw.context);
    }
    if (draw.drawSegment)
      draw.drawSegment(c.pointA, c.pointA + normalLength * c.normal, color, draw.context);
  }
}

void drawRay(const DebugDraw& draw, const Ray& ray, const std::optional<RayHit>& hit,
             float missLength, DebugColor color) {
  if (!draw.drawSegment) return;
  const float len = glm::length(ray.direction);
  if (!(len > 0.0f)) return;
  const glm::vec3 d = ray.direction / len;
  if (hit) {
    draw.drawSegment(ray.origin, hit->point, color, draw.context);
    draw.drawSegment(hit->point, hit->point + 0.1f * missLength * hit->normal,
                     {1.0f, 0.3f, 0.3f, 1.0f}, draw.context);
    if (draw.drawPoint) draw.drawPoint(hit->point, 6.0f, color, draw.context);
  } else {
    draw.drawSegment(ray.origin, ray.origin + std::min(ray.maxDistance, missLength) * d, color,
                     draw.context);
  }
}

void drawWorld(const DebugDraw& draw, const World& world) {
  for (BodyId id : world.bodies()) {
    const BodyType type = world.type(id);
    const DebugColor color = type == BodyType::Dynamic     ? DebugColor{0.3f, 0.9f, 0.3f, 1.0f}
                             : type == BodyType::Kinematic ? DebugColor{0.3f, 0.5f, 1.0f, 1.0f}
                                                           : DebugColor{0.6f, 0.6f, 0.6f, 1.0f};
    if (draw.drawShapes) drawShape(draw, world.instance(id), color);
    if (draw.drawBounds && draw.drawBox) draw.drawBox(world.bounds(id), color, draw.context);
    if (draw.drawBroadPhase && draw.drawBox)
      draw.drawBox(world.fatBounds(id), {1.0f, 0.6f, 0.2f, 0.5f}, draw.context);
  }
}

}  // namespace spheremesh
