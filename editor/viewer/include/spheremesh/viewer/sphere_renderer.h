#pragma once
/// @file sphere_renderer.h
/// Sphere impostors (GL 3.3 core): one instanced quad per sphere, the exact ray-sphere hit per
/// fragment for coverage, depth (gl_FragDepth) and normal, so overlapping balls and their
/// intersections with any other depth-tested geometry come out right under perspective and
/// orthographic projection. Needs a current GL context for every call, construction included.

#include <cstddef>
#include <span>

#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>

#include "spheremesh/sphere_mesh.h"
#include "spheremesh/viewer/frame.h"
#include "spheremesh/viewer/sampling.h"

namespace spheremesh::viewer {

/// How impostors are drawn.
struct SphereStyle {
  float blend = 0.0f;       ///< Structure blend: blendable spheres get mix(radius, thin, blend).
  float thinRadius = 0.0f;  ///< Structure-mode radius, world units.
  glm::mat4 model{1.0f};    ///< Model to world; rigid or uniformly scaled (radii scale too).
  int highlight = -1;       ///< Instance index drawn in highlightColor (-1: none).
  glm::vec4 highlightColor{1.0f, 0.85f, 0.1f, 1.0f};  ///< Colour of the highlighted instance.
};

/// GPU buffer of sphere instances and the impostor program.
class SphereRenderer {
 public:
  /// Compiles the impostor shaders; throws spheremesh::Error with the GL log on failure.
  SphereRenderer();
  /// Frees the GL objects (the context must still be current).
  ~SphereRenderer();
  SphereRenderer(const SphereRenderer&) = delete;
  SphereRenderer& operator=(const SphereRenderer&) = delete;

  /// Replaces the instances (the buffer is orphaned and refilled, so a redraw while dragging an
  /// edit does not wait on the previous frame).
  void upload(std::span<const SphereInstance> instances);
  /// Replaces the instances by @p spheres, all in @p color and not blendable.
  void upload(std::span<const Sphere> spheres, glm::vec4 color);
  /// Draws the instances, opaque, depth test and write on.
  void draw(const Frame& frame, const SphereStyle& style) const;
  /// Instances uploaded.
  size_t instanceCount() const { return count_; }

 private:
  unsigned program_ = 0, vao_ = 0, quad_ = 0, instances_ = 0;
  size_t count_ = 0;
};

}  // namespace spheremesh::viewer
