#pragma once
/// @file sqem.h
/// Spherical quadric error metric (SQEM) of Thiery, Guy, Boubekeur 2013, "Sphere-Meshes: Shape
/// Approximation using Spherical Quadric Error Metrics" (SIGGRAPH Asia 2013), section 4: a
/// quadratic form over a sphere s = (c, r) that measures how far s is from being tangent, from
/// inside, to a set of weighted planes. Double precision throughout.

#include <array>
#include <limits>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace spheremesh {

/// A spherical quadric E(s) = s^T A s - 2 b^T s + k over s = (cx, cy, cz, r) (TGB13, eq. 3-4).
/// A is symmetric 4x4 and stored as its upper triangle. A default Sqem is zero (no planes).
struct Sqem {
  /// Upper triangle of A, row by row: a00 a01 a02 a03 a11 a12 a13 a22 a23 a33.
  std::array<double, 10> a{};
  std::array<double, 4> b{};  ///< The linear term b (E has -2 b^T s).
  double k = 0.0;             ///< The constant term.

  /// The quadric of the plane through @p point with unit outward normal @p normal, times
  /// @p weight: weight * (n.(c - p) + r)^2, zero for a sphere inside and tangent to the plane.
  static Sqem fromPlane(const glm::dvec3& point, const glm::dvec3& normal, double weight = 1.0);

  /// Element (row, col) of A, 0 <= row, col < 4.
  double A(int row, int col) const;
  /// The total plane weight (A's (r, r) entry): the summed area for area-weighted quadrics.
  double weight() const { return a[9]; }

  /// Adds @p other's planes to these.
  Sqem& operator+=(const Sqem& other);
  /// Scales every plane's weight by @p s.
  Sqem& operator*=(double s);
  /// E(s) for the sphere (center, radius); >= 0 up to round-off.
  double evaluate(const glm::dvec3& center, double radius) const;
  /// E(s) for s = (cx, cy, cz, r).
  double evaluate(const glm::dvec4& s) const { return evaluate(glm::dvec3(s), s.w); }
};

/// The sum of two quadrics.
inline Sqem operator+(Sqem x, const Sqem& y) {
  return x += y;
}

/// How sqemMinimize() constrains and regularises the minimiser.
struct SqemMinimizeOptions {
  /// Upper bound on the radius; the lower bound is always 0.
  double maxRadius = std::numeric_limits<double>::infinity();
  /// Tikhonov weight: adds lambda |s - reference|^2 with lambda = regularization * weight(), so
  /// A is invertible even for one plane or coplanar planes and the scale stays unit-free.
  double regularization = 1e-6;
  glm::dvec3 referenceCenter{0.0};  ///< Centre of the sphere the regulariser pulls toward.
  double referenceRadius = 0.0;     ///< Radius of the sphere the regulariser pulls toward.
  /// When set, the segment [segmentA, segmentB] is the fallback for the centre (TGB13 4.2:
  /// restrict the centre to the segment between the two collapsing spheres).
  bool haveSegment = false;
  glm::dvec3 segmentA{0.0};  ///< First end of the fallback segment (centre of one sphere).
  glm::dvec3 segmentB{0.0};  ///< Second end of the fallback segment (centre of the other).
};

/// Which candidate sqemMinimize() chose.
enum class SqemSolution {
  Free,           ///< The 4x4 system's solution, radius within its bounds.
  RadiusAtBound,  ///< Radius fixed at 0 or maxRadius, centre from the 3x3 system.
  Segment,        ///< Centre restricted to the fallback segment (the 2x2 problem in (t, r)).
  Reference,      ///< Nothing solvable: the reference sphere itself.
};

/// The minimiser of a quadric and its cost.
struct SqemMinimum {
  glm::dvec3 center{0.0};                      ///< Optimal centre.
  double radius = 0.0;                         ///< Optimal radius, in [0, maxRadius].
  double error = 0.0;                          ///< E at the optimum, without the regulariser.
  SqemSolution solution = SqemSolution::Free;  ///< Which candidate won.
};

/// Minimises @p q (plus the regulariser) subject to 0 <= r <= maxRadius. The objective is convex,
/// so the free 4x4 solution, or else the radius clamped to the violated bound with the 3x3
/// centre system re-solved, is the exact constrained optimum; the segment and the reference
/// sphere are the fallbacks when those systems are singular (regularization 0) or not finite.
SqemMinimum sqemMinimize(const Sqem& q, const SqemMinimizeOptions& options = {});

}  // namespace spheremesh
