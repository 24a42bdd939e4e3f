// Spherical quadric error metric: Thiery, Guy, Boubekeur 2013, "Sphere-Meshes: Shape
// Approximation using Spherical Quadric Error Metrics", section 4. A plane (p, n) gives
// E(s) = (n.(c - p) + r)^2 = s^T A s - 2 b^T s + k with A = (n,1)(n,1)^T, b = (n.p)(n,1),
// k = (n.p)^2 (eq. 3); quadrics add (eq. 4); the collapse minimises the sum (section 4.2).
#include "spheremesh/sqem.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

namespace spheremesh {
namespace {

// Index of (row, col) in the packed upper triangle.
constexpr int kPacked[4][4] = {{0, 1, 2, 3}, {1, 4, 5, 6}, {2, 5, 7, 8}, {3, 6, 8, 9}};

// Solves the symmetric positive definite n x n system M x = rhs by Cholesky (n <= 4); false
// when a pivot is not clearly positive (relative to the largest diagonal entry), i.e. when M is
// singular up to round-off.
template <int N>
bool solveSpd(double m[N][N], double rhs[N], double x[N]) {
  double scale = 0.0;
  for (int i = 0; i < N; ++i) scale = std::max(scale, std::abs(m[i][i]));
  if (!(scale > 0.0) || !std::isfinite(scale)) return false;
  const double tiny = 1e-13 * scale;
  double l[N][N] = {};
  for (int j = 0; j < N; ++j) {
    double d = m[j][j];
    for (int k = 0; k < j; ++k) d -= l[j][k] * l[j][k];
    if (!(d > tiny)) return false;
    l[j][j] = std::sqrt(d);
    for (int i = j + 1; i < N; ++i) {
      double s = m[i][j];
      for (int k = 0; k < j; ++k) s -= l[i][k] * l[j][k];
      l[i][j] = s / l[j][j];
    }
  }
  double y[N];
  for (int i = 0; i < N; ++i) {
    double s = rhs[i];
    for (int k = 0; k < i; ++k) s -= l[i][k] * y[k];
    y[i] = s / l[i][i];
  }
  for (int i = N - 1; i >= 0; --i) {
    double s = y[i];
    for (int k = i + 1; k < N; ++k) s -= l[k][i] * x[k];
    x[i] = s / l[i][i];
  }
  for (int i = 0; i < N; ++i)
    if (!std::isfinite(x[i])) return false;
  return true;
}

// The regularised objective E(s) + lambda |s - s0|^2 that the minimiser works on.
struct Objective {
  const Sqem& q;
  double lambda;
  glm::dvec4 s0;

  double A(int i, int j) const { return q.a[kPacked[i][j]] + (i == j ? lambda : 0.0); }
  double g(int i) const { return q.b[i] + lambda * s0[i]; }
  double value(const glm::dvec4& s) const {
    const glm::dvec4 d = s - s0;
    return q.evaluate(s) + lambda * (d.x * d.x + d.y * d.y + d.z * d.z + d.w * d.w);
  }
};

}  // namespace

Sqem Sqem::fromPlane(const glm::dvec3& point, const glm::dvec3& normal, double weight) {
  const double m[4] = {normal.x, normal.y, normal.z, 1.0};
  const double d = normal.x * point.x + normal.y * point.y + normal.z * point.z;
  Sqem q;
  for (int i = 0; i < 4; ++i)
    for (int j = i; j < 4; ++j) q.a[kPacked[i][j]] = weight * m[i] * m[j];
  for (int i = 0; i < 4; ++i) q.b[i] = weight * d * m[i];
  q.k = weight * d * d;
  return q;
}

double Sqem::A(int row, int col) const {
  return a[kPacked[row][col]];
}

Sqem& Sqem::operator+=(const Sqem& other) {
  for (int i = 0; i < 10; ++i) a[i] += other.a[i];
  for (int i = 0; i < 4; ++i) b[i] += other.b[i];
  k += other.k;
  return *this;
}

Sqem& Sqem::operator*=(double s) {
  for (double& x : a) x *= s;
  for (double& x : b) x *= s;
  k *= s;
  return *this;
}

double Sqem::evaluate(const glm::dvec3& center, double radius) const {
  const double s[4] = {center.x, center.y, center.z, radius};
  double quad = 0.0;
  for (int i = 0; i < 4; ++i) {
    quad += a[kPacked[i][i]] * s[i] * s[i];
    for (int j = i + 1; j < 4; ++j) quad += 2.0 * a[kPacked[i][j]] * s[i] * s[j];
  }
  const double lin = b[0] * s[0] + b[1] * s[1] + b[2] * s[2] + b[3] * s[3];
  // Cancellation can leave a tiny negative; the true value is a sum of squares.
  return std::max(0.0, quad - 2.0 * lin + k);
}

SqemMinimum sqemMinimize(const Sqem& q, const SqemMinimizeOptions& options) {
  const double rMax = std::max(0.0, options.maxRadius);
  const Objective f{q, std::max(0.0, options.regularization) * q.weight(),
                    glm::dvec4(options.referenceCenter, options.referenceRadius)};

  // The free 4x4 system (A + lambda I) s = b + lambda s0.
  {
    double m[4][4], rhs[4], x[4];
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j) m[i][j] = f.A(i, j);
      rhs[i] = f.g(i);
    }
    if (solveSpd<4>(m, rhs, x)) {
      const glm::dvec3 c(x[0], x[1], x[2]);
      if (x[3] >= 0.0 && x[3] <= rMax) return {c, x[3], q.evaluate(c, x[3]), SqemSolution::Free};
      // Convexity: with the radius out of bounds the optimum has it at the violated bound.
      const double r = x[3] < 0.0 ? 0.0 : rMax;
      double m3[3][3], rhs3[3], c3[3];
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) m3[i][j] = f.A(i, j);
        rhs3[i] = f.g(i) - f.A(i, 3) * r;
      }
      if (solveSpd<3>(m3, rhs3, c3)) {
        const glm::dvec3 cc(c3[0], c3[1], c3[2]);
        return {cc, r, q.evaluate(cc, r), SqemSolution::RadiusAtBound};
      }
    }
  }

  // Fallbacks: the best sphere centred on the segment (a 2x2 box-constrained problem in
  // u = (t, r), c = a + t (b - a)), else the reference sphere.
  SqemMinimum best{options.referenceCenter, std::clamp(options.referenceRadius, 0.0, rMax), 0.0,
                   SqemSolution::Reference};
  // With a segment, its best sphere wins even when the reference ties with it.
  double bestValue = options.haveSegment ? std::numeric_limits<double>::infinity()
                                         : f.value(glm::dvec4(best.center, best.radius));
  if (options.haveSegment) {
    const glm::dvec3 a = options.segmentA;
    const glm::dvec4 p1(options.segmentB - a, 0.0), p2(0.0, 0.0, 0.0, 1.0), s0(a, 0.0);
    auto mul = [&](const glm::dvec4& v) {
      glm::dvec4 out(0.0);
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) out[i] += f.A(i, j) * v[j];
      return out;
    };
    const glm::dvec4 mp1 = mul(p1), mp2 = mul(p2), ms0 = mul(s0);
    glm::dvec4 g(f.g(0), f.g(1), f.g(2), f.g(3));
    g -= ms0;
    const double htt = glm::dot(p1, mp1), htr = glm::dot(p1, mp2), hrr = glm::dot(p2, mp2);
    const double gt = glm::dot(p1, g), gr = glm::dot(p2, g);
    auto consider = [&](double t, double r) {
      if (!std::isfinite(t) || !std::isfinite(r)) return;
      t = std::clamp(t, 0.0, 1.0);
      r = std::clamp(r, 0.0, rMax);
      const glm::dvec4 s = s0 + t * p1 + r * p2;
      const double v = f.value(s);
      if (v < bestValue) {
        bestValue = v;
        best = {glm::dvec3(s), r, 0.0, SqemSolution::Segment};
      }
    };
    const double det = htt * hrr - htr * htr;
    if (det > 1e-13 * std::max(htt * hrr, 1e-300)) {
      const double t = (gt * hrr - gr * htr) / det, r = (htt * gr - htr * gt) / det;
      if (t >= 0.0 && t <= 1.0 && r >= 0.0 && r <= rMax) consider(t, r);
    }
    // Each edge of the box [0,1] x [0,rMax] is a 1-D convex problem: clamp is exact there.
    for (double t : {0.0, 1.0}) consider(t, hrr > 0.0 ? (gr - htr * t) / hrr : 0.0);
    for (double r : {0.0, rMax})
      if (std::isfinite(r)) consider(htt > 0.0 ? (gt - htr * r) / htt : 0.0, r);
  }
  best.error = q.evaluate(best.center, best.radius);
  return best;
}

}  // namespace spheremesh
