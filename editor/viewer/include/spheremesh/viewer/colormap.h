#pragma once
/// @file colormap.h
/// The colour map used to shade a mesh by a scalar (e.g. distance to the sphere-mesh): a
/// polynomial fit of matplotlib's viridis, the same polynomial as shaders/mesh.frag.glsl.

#include <glm/vec3.hpp>

namespace spheremesh::viewer {

/// Viridis at @p t (clamped to [0, 1]), linear-ish RGB in [0, 1].
glm::vec3 viridis(float t);

}  // namespace spheremesh::viewer
