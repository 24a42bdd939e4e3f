#pragma once
/// @file impostor.h
/// The geometry of a sphere impostor, on the CPU: where shaders/sphere_impostor.vert.glsl puts
/// the quad and what shaders/sphere_impostor.frag.glsl intersects. Kept here, line for line
/// with the shaders, so tests can prove that the quad covers the silhouette.

#include <array>
#include <optional>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace spheremesh::viewer {

/// A quad in view space (eye at the origin looking down -Z) that bounds a sphere's image.
struct ImpostorQuad {
  std::array<glm::vec3, 4> corners{};  ///< Corners at (-1,-1), (1,-1), (-1,1), (1,1).
  bool visible = false;  ///< False when nothing is drawn (perspective eye inside the sphere).
};

/// The quad for sphere (@p center in view space, @p radius). Perspective: the square, facing
/// the eye, that circumscribes the cross-section of the tangent cone from the eye at the
/// sphere's nearest distance d - r, so it bounds the projected silhouette (an ellipse off
/// axis) exactly and lies wholly in front of the sphere (its depth is a lower bound, which the
/// shader's depth_greater layout relies on). It is pushed back to @p nearPlane when d - r is
/// nearer. Orthographic: the radius-sized square at the sphere's front, clamped to the near plane.
ImpostorQuad impostorQuad(glm::vec3 center, float radius, bool orthographic, float nearPlane);

/// Distance along the ray (@p origin, unit @p direction) to its first intersection with the
/// sphere at or beyond parameter @p tMin, or nothing when it misses.
std::optional<float> raySphere(glm::vec3 origin, glm::vec3 direction, glm::vec3 center,
                               float radius, float tMin = 0.0f);

}  // namespace spheremesh::viewer
