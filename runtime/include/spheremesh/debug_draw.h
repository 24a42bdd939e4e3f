#pragma once
/// @file debug_draw.h
/// Debug drawing through callbacks (Box2D's b2DebugDraw style): the runtime says what to draw
/// (spheres, segments, points, boxes) and the viewer draws it however it likes, so nothing here
/// knows about OpenGL. Unset callbacks are skipped.

#include <optional>
#include <span>

#include <glm/vec3.hpp>

#include "spheremesh/bvh.h"
#include "spheremesh/pair_query.h"
#include "spheremesh/raycast.h"
#include "spheremesh/shape_instance.h"

namespace spheremesh {

class World;

/// An RGBA colour, components in [0, 1].
struct DebugColor {
  float r = 1.0f, g = 1.0f, b = 1.0f, a = 1.0f;  ///< Red, green, blue, alpha.
};

/// What the caller draws with; @p context is passed back to every callback.
struct DebugDraw {
  /// A sphere (centre, radius), world space.
  void (*drawSphere)(glm::vec3 center, float radius, DebugColor color, void* context) = nullptr;
  /// A line segment, world space.
  void (*drawSegment)(glm::vec3 a, glm::vec3 b, DebugColor color, void* context) = nullptr;
  /// A point of the given pixel size.
  void (*drawPoint)(glm::vec3 p, float size, DebugColor color, void* context) = nullptr;
  /// An axis-aligned box.
  void (*drawBox)(const Aabb& box, DebugColor color, void* context) = nullptr;
  void* context = nullptr;      ///< The caller's pointer, handed back.
  bool drawShapes = true;       ///< drawWorld(): each body's shape.
  bool drawBounds = false;      ///< drawWorld(): each body's tight box.
  bool drawBroadPhase = false;  ///< drawWorld(): each body's fat broad-phase box.
};

/// Draws a placed shape: its corner spheres, its element edges (segment axes, triangle sides) and
/// the edges of the wedges' tangent triangles.
void drawShape(const DebugDraw& draw, const ShapeInstance& inst, DebugColor color);
/// Draws contacts: both points, and the normal from pointA scaled by @p normalLength.
void drawContacts(const DebugDraw& draw, std::span<const Contact> contacts,
                  float normalLength = 0.1f, DebugColor color = {1.0f, 0.2f, 0.2f, 1.0f});
/// Draws a ray to its hit (and the hit normal) or to maxDistance (capped at @p missLength).
void drawRay(const DebugDraw& draw, const Ray& ray, const std::optional<RayHit>& hit,
             float missLength = 10.0f, DebugColor color = {1.0f, 1.0f, 0.0f, 1.0f});
/// Draws every body of @p world as the flags in @p draw ask (dynamic green, kinematic blue,
/// static grey).
void drawWorld(const DebugDraw& draw, const World& world);

}  // namespace spheremesh
