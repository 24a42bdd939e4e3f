#pragma once
/// @file sampling.h
/// Turns a sphere-mesh into the spheres the impostor renderer draws: every sphere of S plus
/// interpolated spheres on every segment and triangle, spaced so that the valleys between
/// neighbours stay shallower than a tolerance (half a pixel, chosen by the caller from the
/// camera), and so no gap shows at that zoom.

#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/vec4.hpp>

#include "spheremesh/sphere_mesh.h"

namespace spheremesh::viewer {

/// One impostor instance, laid out as the vertex buffer the shader reads (36 bytes).
struct SphereInstance {
  glm::vec3 center{0.0f};  ///< Centre, world units.
  float radius = 0.0f;     ///< Radius in boundary mode, world units.
  glm::vec4 color{1.0f};   ///< Linear RGBA.
  /// 0: always drawn at radius (a sphere of S); 1: drawn at mix(radius, thin, blend), the
  /// structure blend of the seed paper's Figure 4 (an interpolated sphere).
  float blendable = 0.0f;
};

/// Colours of the three kinds of sphere.
struct SamplingColors {
  glm::vec4 sphere{0.86f, 0.36f, 0.30f, 1.0f};    ///< Spheres of S.
  glm::vec4 segment{0.93f, 0.80f, 0.58f, 1.0f};   ///< Interpolated spheres on segments.
  glm::vec4 triangle{0.93f, 0.80f, 0.58f, 1.0f};  ///< Interpolated spheres on triangles.
};

/// How densely to sample. The drawn radius of an interpolated sphere is
/// mix(r, thinRadius, blend); the sampling is dense enough for every blend in
/// [blendLow, blendHigh], so a slider may move within that range without a re-sample.
struct SamplingSettings {
  float tolerance = 0.01f;       ///< Deepest valley allowed between neighbours, world units, > 0.
  float thinRadius = 0.01f;      ///< Structure-mode radius, world units, >= 0.
  float maxNormalAngle = 0.06f;  ///< Largest normal turn across a valley, radians (see below).
  float blendLow = 0.0f;         ///< Lowest blend the sampling must serve, in [0, 1].
  float blendHigh = 0.0f;        ///< Highest blend the sampling must serve, in [blendLow, 1].
  /// Most instances to produce: when the tolerance would give more, it is raised (coarser
  /// sampling, gaps may show) until they fit. 0 means no limit.
  size_t maxInstances = 3'000'000;
  SamplingColors colors;  ///< Colours per kind.
  /// Per triangle of the mesh (empty: none): 1 where the caller draws the wedge's two flat
  /// faces as geometry (wedgeFaces()), so only the triangle's three sides are sampled (1D)
  /// instead of its whole barycentric grid (2D): the faces cover the interior exactly.
  std::vector<uint8_t> facesDrawn;
};

/// The two flat faces (tangent triangles) of the wedge swept over @p a, @p b, @p c, appended to
/// @p out as six positions with a unit outward normal each (plus face, then minus face); false,
/// and nothing appended, when the wedge has no such faces (one sphere holds the plane of the
/// others, or the centres are collinear).
bool wedgeFaces(const Sphere& a, const Sphere& b, const Sphere& c,
                std::vector<glm::vec3>& positions, std::vector<glm::vec3>& normals);

/// Largest covering radius (distance from any point of an element's centre set to its nearest
/// sample) for spheres of radius @p radius: the valleys between neighbours stay no deeper than
/// @p tolerance (rho <= sqrt(2 r tol - tol^2), r raised to tol so tiny radii stay finite), and
/// the normals across a valley turn by at most @p maxNormalAngle (rho <= r sin(angle)), which
/// is what hides the ribs in the shading, unless that would space samples closer than
/// 2 tolerance (a pixel, when the tolerance is half a pixel: finer ribs are not seen).
float coveringRadius(float radius, float tolerance, float maxNormalAngle);

/// Number of instances sampleSphereMesh() would produce for @p settings, ignoring maxInstances
/// (cheap: no allocation).
size_t countSamples(const SphereMesh& mesh, const SamplingSettings& settings);

/// Samples @p mesh (indices in range): spheres of S first, in order, so instance i < spheres.size()
/// is sphere i; then the interior samples of each segment (endpoints are spheres of S), then
/// each triangle's barycentric grid without its corners (its edges included, since a side
/// shared with no segment has no samples otherwise).
std::vector<SphereInstance> sampleSphereMesh(const SphereMesh& mesh,
                                             const SamplingSettings& settings);

/// The tolerance sampleSphereMesh() actually uses for @p settings: settings.tolerance, raised
/// as needed to keep the count within maxInstances.
float effectiveTolerance(const SphereMesh& mesh, const SamplingSettings& settings);

}  // namespace spheremesh::viewer
