// Cloth: XPBD distance constraints (Macklin et al. 2016) of three kinds with their own
// compliance; bending as the distance across each interior edge (Müller et al. 2007, section 4.2
// names this the simpler alternative to the dihedral constraint; it is cheap and stable).
// Constraints are solved colour by colour (no two in a colour share a particle), four at a time
// in SSE or AVX lanes; a colour's result does not depend on the order within it, so the pass is the
// same Gauss-Seidel sweep whichever lane width computes it.

#include "spheremesh/cloth.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <map>
#include <span>
#include <string>
#include <utility>

#include <glm/geometric.hpp>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define SPHEREMESH_CLOTH_AVX 1
#else
#define SPHEREMESH_CLOTH_AVX 0
#endif

#include "spheremesh/error.h"
#include "validation.h"

namespace spheremesh {

namespace {

using detail::finite;
using detail::finiteNonNegative;

// Greedy colouring in definition order (deterministic): each constraint takes the lowest colour
// that neither of its particles has yet.
ConstraintBatches colour(std::span<const DistanceConstraint> cs, uint32_t particleCount) {
  std::vector<uint32_t> colourOf(cs.size());
  std::vector<uint64_t> low(particleCount, 0);  // colours 0..63 used, per particle
  std::vector<std::vector<uint8_t>> high;       // colours 64.. (dense meshes only)
  uint32_t colours = 0;
  for (size_t k = 0; k < cs.size(); ++k) {
    uint32_t a = cs[k].a, b = cs[k].b;
    uint64_t used = low[a] | low[b];
    uint32_t c;
    if (used != ~0ull) {
      c = uint32_t(std::countr_one(used));
      low[a] |= 1ull << c;
      low[b] |= 1ull << c;
    } else {
      c = 64;
      for (;; ++c) {
        if (c - 64 == high.size()) high.emplace_back(particleCount, 0);
        std::vector<uint8_t>& u = high[c - 64];
        if (!u[a] && !u[b]) {
          u[a] = u[b] = 1;
          break;
        }
      }
    }
    colourOf[k] = c;
    colours = std::max(colours, c + 1);
  }
  std::vector<uint32_t> count(colours, 0);
  for (uint32_t c : colourOf) ++count[c];
  ConstraintBatches out;
  out.spare = particleCount;
  out.colourStart.assign(colours + 1, 0);
  for (uint32_t c = 0; c < colours; ++c)
    out.colourStart[c + 1] = out.colourStart[c] + (count[c] + 7) / 8 * 8;
  const uint32_t slots = out.colourStart[colours];
  out.a.assign(slots, particleCount);
  out.b.assign(slots, particleCount);
  out.restLength.assign(slots, 0.0f);
  std::vector<uint32_t> next(out.colourStart.begin(), out.colourStart.end() - 1);
  for (size_t k = 0; k < cs.size(); ++k) {
    uint32_t s = next[colourOf[k]]++;
    out.a[s] = cs[k].a;
    out.b[s] = cs[k].b;
    out.restLength[s] = cs[k].restLength;
  }
  return out;
}

// One XPBD pass over every slot of @p cb on positions-with-inverse-mass @p x: per slot
// f = (rest - len) / ((w_a + w_b + alpha~) len), x_a += w_a f d, x_b -= w_b f d, skipped when
// w_a + w_b + alpha~ <= 0 or len < 1e-12 (coincident: no direction). Padding slots join the
// spare particle to itself: len = 0, skipped. Three versions of the same IEEE operations in the
// same order (no fused multiply-add, no approximate reciprocal), so all give identical bits and
// the state hash does not depend on which one the CPU runs.
[[maybe_unused]] void solveBatchesScalar(glm::vec4* x, const ConstraintBatches& cb,
                                         float alphaTilde) {
  const uint32_t* A = cb.a.data();
  const uint32_t* B = cb.b.data();
  const float* R = cb.restLength.data();
  for (size_t k = 0, slots = cb.a.size(); k < slots; ++k) {
    glm::vec4& pa = x[A[k]];
    glm::vec4& pb = x[B[k]];
    float dx = pa.x - pb.x, dy = pa.y - pb.y, dz = pa.z - pb.z;
    float len = std::sqrt((dx * dx + dy * dy) + dz * dz);
    float wSum = (pa.w + pb.w) + alphaTilde;
    if (!(wSum > 0.0f) || !(len >= 1e-12f)) continue;
    float f = (R[k] - len) / (wSum * len);
    float fa = pa.w * f, fb = pb.w * f;
    pa.x += fa * dx, pa.y += fa * dy, pa.z += fa * dz;
    pb.x -= fb * dx, pb.y -= fb * dy, pb.z -= fb * dz;
  }
}

#if defined(__SSE2__)
void solveBatchesSse(glm::vec4* x, const ConstraintBatches& cb, float alphaTilde) {
  const uint32_t* A = cb.a.data();
  const uint32_t* B = cb.b.data();
  const float* R = cb.restLength.data();
  const __m128 alpha = _mm_set1_ps(alphaTilde), tiny = _mm_set1_ps(1e-12f);
  const __m128 zero = _mm_setzero_ps(), one = _mm_set1_ps(1.0f);
  for (size_t k = 0, slots = cb.a.size(); k < slots; k += 4) {
    float* pa[4] = {&x[A[k]].x, &x[A[k + 1]].x, &x[A[k + 2]].x, &x[A[k + 3]].x};
    float* pb[4] = {&x[B[k]].x, &x[B[k + 1]].x, &x[B[k + 2]].x, &x[B[k + 3]].x};
    __m128 ax = _mm_loadu_ps(pa[0]), ay = _mm_loadu_ps(pa[1]), az = _mm_loadu_ps(pa[2]),
           aw = _mm_loadu_ps(pa[3]);
    __m128 bx = _mm_loadu_ps(pb[0]), by = _mm_loadu_ps(pb[1]), bz = _mm_loadu_ps(pb[2]),
           bw = _mm_loadu_ps(pb[3]);
    _MM_TRANSPOSE4_PS(ax, ay, az, aw);
    _MM_TRANSPOSE4_PS(bx, by, bz, bw);
    __m128 dx = _mm_sub_ps(ax, bx), dy = _mm_sub_ps(ay, by), dz = _mm_sub_ps(az, bz);
    __m128 len = _mm_sqrt_ps(
        _mm_add_ps(_mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy)), _mm_mul_ps(dz, dz)));
    __m128 wSum = _mm_add_ps(_mm_add_ps(aw, bw), alpha);
    __m128 valid = _mm_and_ps(_mm_cmpgt_ps(wSum, zero), _mm_cmpge_ps(len, tiny));
    // Skipped lanes divide by 1 (not 0: no FP exception is raised, traps stay usable).
    __m128 denom = _mm_or_ps(_mm_and_ps(valid, _mm_mul_ps(wSum, len)), _mm_andnot_ps(valid, one));
    __m128 f = _mm_and_ps(_mm_div_ps(_mm_sub_ps(_mm_loadu_ps(R + k), len), denom), valid);
    __m128 fa = _mm_mul_ps(aw, f), fb = _mm_mul_ps(bw, f);
    ax = _mm_add_ps(ax, _mm_mul_ps(fa, dx));
    ay = _mm_add_ps(ay, _mm_mul_ps(fa, dy));
    az = _mm_add_ps(az, _mm_mul_ps(fa, dz));
    bx = _mm_sub_ps(bx, _mm_mul_ps(fb, dx));
    by = _mm_sub_ps(by, _mm_mul_ps(fb, dy));
    bz = _mm_sub_ps(bz, _mm_mul_ps(fb, dz));
    _MM_TRANSPOSE4_PS(ax, ay, az, aw);  // the w lanes come back unchanged
    _MM_TRANSPOSE4_PS(bx, by, bz, bw);
    _mm_storeu_ps(pa[0], ax);
    _mm_storeu_ps(pa[1], ay);
    _mm_storeu_ps(pa[2], az);
    _mm_storeu_ps(pa[3], aw);
    _mm_storeu_ps(pb[0], bx);
    _mm_storeu_ps(pb[1], by);
    _mm_storeu_ps(pb[2], bz);
    _mm_storeu_ps(pb[3], bw);
  }
}
#endif

#if SPHEREMESH_CLOTH_AVX
// Eight slots at once: slot k + i in the low half of register i, slot k + 4 + i in the high
// half, and the SSE transpose done in both 128-bit halves. "avx" only: no FMA contraction.
#define SM_AVX __attribute__((target("avx")))
SM_AVX inline __m256 load2(const glm::vec4* x, uint32_t lo, uint32_t hi) {
  return _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(&x[lo].x)),
                              _mm_loadu_ps(&x[hi].x), 1);
}
SM_AVX inline void store2(glm::vec4* x, uint32_t lo, uint32_t hi, __m256 v) {
  _mm_storeu_ps(&x[lo].x, _mm256_castps256_ps128(v));
  _mm_storeu_ps(&x[hi].x, _mm256_extractf128_ps(v, 1));
}
SM_AVX inline void transpose(__m256& r0, __m256& r1, __m256& r2, __m256& r3) {
  __m256 t0 = _mm256_unpacklo_ps(r0, r1), t1 = _mm256_unpacklo_ps(r2, r3);
  __m256 t2 = _mm256_unpackhi_ps(r0, r1), t3 = _mm256_unpackhi_ps(r2, r3);
  r0 = _mm256_shuffle_ps(t0, t1, 0x44);
  r1 = _mm256_shuffle_ps(t0, t1, 0xEE);
  r2 = _mm256_shuffle_ps(t2, t3, 0x44);
  r3 = _mm256_shuffle_ps(t2, t3, 0xEE);
}
SM_AVX void solveBatchesAvx(glm::vec4* x, const ConstraintBatches& cb, float alphaTilde) {
  const uint32_t* A = cb.a.data();
  const uint32_t* B = cb.b.data();
  const float* R = cb.restLength.data();
  const __m256 alpha = _mm256_set1_ps(alphaTilde), tiny = _mm256_set1_ps(1e-12f);
  const __m256 zero = _mm256_setzero_ps(), one = _mm256_set1_ps(1.0f);
  for (size_t k = 0, slots = cb.a.size(); k < slots; k += 8) {
    const uint32_t* a = A + k;
    const uint32_t* b = B + k;
    __m256 ax = load2(x, a[0], a[4]), ay = load2(x, a[1], a[5]), az = load2(x, a[2], a[6]),
           aw = load2(x, a[3], a[7]);
    __m256 bx = load2(x, b[0], b[4]), by = load2(x, b[1], b[5]), bz = load2(x, b[2], b[6]),
           bw = load2(x, b[3], b[7]);
    transpose(ax, ay, az, aw);
    transpose(bx, by, bz, bw);
    __m256 dx = _mm256_sub_ps(ax, bx), dy = _mm256_sub_ps(ay, by), dz = _mm256_sub_ps(az, bz);
    __m256 len = _mm256_sqrt_ps(_mm256_add_ps(
        _mm256_add_ps(_mm256_mul_ps(dx, dx), _mm256_mul_ps(dy, dy)), _mm256_mul_ps(dz, dz)));
    __m256 wSum = _mm256_add_ps(_mm256_add_ps(aw, bw), alpha);
    __m256 valid =
        _mm256_and_ps(_mm256_cmp_ps(wSum, zero, _CMP_GT_OS), _mm256_cmp_ps(len, tiny, _CMP_GE_OS));
    __m256 denom = _mm256_blendv_ps(one, _mm256_mul_ps(wSum, len), valid);
    __m256 f =
        _mm256_and_ps(_mm256_div_ps(_mm256_sub_ps(_mm256_loadu_ps(R + k), len), denom), valid);
    __m256 fa = _mm256_mul_ps(aw, f), fb = _mm256_mul_ps(bw, f);
    ax = _mm256_add_ps(ax, _mm256_mul_ps(fa, dx));
    ay = _mm256_add_ps(ay, _mm256_mul_ps(fa, dy));
    az = _mm256_add_ps(az, _mm256_mul_ps(fa, dz));
    bx = _mm256_sub_ps(bx, _mm256_mul_ps(fb, dx));
    by = _mm256_sub_ps(by, _mm256_mul_ps(fb, dy));
    bz = _mm256_sub_ps(bz, _mm256_mul_ps(fb, dz));
    transpose(ax, ay, az, aw);
    transpose(bx, by, bz, bw);
    store2(x, a[0], a[4], ax);
    store2(x, a[1], a[5], ay);
    store2(x, a[2], a[6], az);
    store2(x, a[3], a[7], aw);
    store2(x, b[0], b[4], bx);
    store2(x, b[1], b[5], by);
    store2(x, b[2], b[6], bz);
    store2(x, b[3], b[7], bw);
  }
}
#endif

void solveBatches(glm::vec4* x, const ConstraintBatches& cb, float alphaTilde) {
#if SPHEREMESH_CLOTH_AVX
  static const bool avx = __builtin_cpu_supports("avx");
  if (avx) return solveBatchesAvx(x, cb, alphaTilde);
#endif
#if defined(__SSE2__)
  solveBatchesSse(x, cb, alphaTilde);
#else
  solveBatchesScalar(x, cb, alphaTilde);
#endif
}

}  // namespace

ClothDef makeGridCloth(glm::vec3 origin, glm::vec3 axisU, glm::vec3 axisV, uint32_t countU,
                       uint32_t countV) {
  if (countU < 2 || countV < 2) throw Error("grid cloth: needs at least 2 x 2 particles");
  ClothDef d;
  auto id = [countU](uint32_t i, uint32_t j) { return j * countU + i; };
  for (uint32_t j = 0; j < countV; ++j)
    for (uint32_t i = 0; i < countU; ++i)
      d.positions.push_back(origin + axisU * (float(i) / float(countU - 1)) +
                            axisV * (float(j) / float(countV - 1)));
  for (uint32_t j = 0; j < countV; ++j)
    for (uint32_t i = 0; i < countU; ++i) {
      if (i + 1 < countU) d.stretch.push_back({id(i, j), id(i + 1, j)});
      if (j + 1 < countV) d.stretch.push_back({id(i, j), id(i, j + 1)});
      if (i + 1 < countU && j + 1 < countV) {
        d.shear.push_back({id(i, j), id(i + 1, j + 1)});
        d.shear.push_back({id(i + 1, j), id(i, j + 1)});
        // Alternate the split so the triangulation has no preferred direction.
        if ((i + j) % 2 == 0) {
          d.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
          d.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        } else {
          d.triangles.push_back({id(i, j), id(i + 1, j), id(i, j + 1)});
          d.triangles.push_back({id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
        }
      }
      if (i + 2 < countU) d.bend.push_back({id(i, j), id(i + 2, j)});
      if (j + 2 < countV) d.bend.push_back({id(i, j), id(i, j + 2)});
    }
  return d;
}

void Cloth::setPinned(uint32_t i, bool pinned) {
  if (i >= particles.size()) throw Error("cloth: particle index out of range");
  particles.inverseMass[i] = pinned || !(mass[i] > 0.0f) ? 0.0f : 1.0f / mass[i];
  if (pinned) particles.velocity[i] = glm::vec3(0.0f);
}

void Cloth::setPosition(uint32_t i, glm::vec3 p) {
  if (i >= particles.size()) throw Error("cloth: particle index out of range");
  if (!finite(p)) throw Error("cloth: position is not finite");
  particles.position[i] = p;
  particles.previous[i] = p;
}

void Cloth::rebuildBatches() {
  const uint32_t n = uint32_t(particles.size());
  batches = {colour(stretch, n), colour(shear, n), colour(bend, n)};
  scratch.assign(n + 1, glm::vec4(0.0f));
}

void Cloth::beginStep() {
  const size_t n = particles.size();
  if (batches[0].spare != n || scratch.size() != n + 1) rebuildBatches();
  scratchPrevious.resize(n);
  scratchVelocity.resize(n);
  const float* w = particles.inverseMass.data();
  // A cloth 1 km from the origin slid 2.4 m from 1 m/s where near it friction stopped it in
  // 0.15 m: its velocities, the substep's position change over h, stepped by 0.037 m/s.
  const glm::vec3 o = scratchOrigin = n ? particles.position[0] : glm::vec3(0.0f);
  for (size_t i = 0; i < n; ++i) {
    scratch[i] = glm::vec4(particles.position[i] - o, w[i]);
    scratchPrevious[i] = glm::vec4(particles.previous[i] - o, w[i]);
    scratchVelocity[i] = glm::vec4(particles.velocity[i], 0.0f);
  }
}

void Cloth::integrateSubstep(glm::vec3 gravity, float h) {
  // integrateParticles() without the branch: a pinned particle (w = 0) gets v = 0 and stays.
  const float damp = 1.0f / (1.0f + h * damping);
  const glm::vec4 hg(h * gravity, 0.0f);
  glm::vec4* x = scratch.data();
  glm::vec4* prev = scratchPrevious.data();
  glm::vec4* vel = scratchVelocity.data();
  for (size_t i = 0, n = particles.size(); i < n; ++i) {
    glm::vec4 p = x[i];
    prev[i] = p;
    float free = p.w > 0.0f ? 1.0f : 0.0f;
    glm::vec4 v = ((vel[i] + hg) * damp) * free;
    vel[i] = v;
    x[i] = p + h * v;
  }
}

void Cloth::solveSubstep(float h) {
  glm::vec4* x = scratch.data();
  const float invH2 = 1.0f / (h * h);
  solveBatches(x, batches[0], stretchCompliance * invH2);
  solveBatches(x, batches[1], shearCompliance * invH2);
  solveBatches(x, batches[2], bendCompliance * invH2);
}

void Cloth::velocitySubstep(float h, float maxSpeed) {
  // A pinned particle never moves within a step (w = 0 everywhere), so its v comes out 0.
  const float invH = 1.0f / h;
  const float max2 = maxSpeed * maxSpeed;
  glm::vec4* x = scratch.data();
  const glm::vec4* prev = scratchPrevious.data();
  glm::vec4* vel = scratchVelocity.data();
  for (size_t i = 0, n = particles.size(); i < n; ++i) {
    glm::vec4 v = (x[i] - prev[i]) * invH;
    float s2 = v.x * v.x + v.y * v.y + v.z * v.z;
    if (!(s2 <= max2)) {
      // Over the cap (or NaN): clamp the velocity and the step that produced it alike.
      v = std::isfinite(s2) ? v * (maxSpeed / std::sqrt(s2)) : glm::vec4(0.0f);
      x[i] = glm::vec4(glm::vec3(prev[i]) + h * glm::vec3(v), x[i].w);
    }
    vel[i] = v;
  }
}

void Cloth::endStep() {
  for (size_t i = 0, n = particles.size(); i < n; ++i) {
    particles.position[i] = glm::vec3(scratch[i]) + scratchOrigin;
    particles.previous[i] = glm::vec3(scratchPrevious[i]) + scratchOrigin;
    particles.velocity[i] = glm::vec3(scratchVelocity[i]);
  }
}

void Cloth::solveConstraints(float h) {
  const size_t n = particles.size();
  if (batches[0].spare != n || scratch.size() != n + 1) rebuildBatches();
  glm::vec4* x = scratch.data();
  const glm::vec3* p = particles.position.data();
  const float* w = particles.inverseMass.data();
  for (size_t i = 0; i < n; ++i) x[i] = glm::vec4(p[i], w[i]);
  scratchOrigin = glm::vec3(0.0f);
  solveSubstep(h);
  glm::vec3* out = particles.position.data();
  for (size_t i = 0; i < n; ++i) out[i] = glm::vec3(x[i]);
}

Cloth makeCloth(const ClothDef& def) {
  const size_t n = def.positions.size();
  if (n == 0) throw Error("cloth: no particles");
  for (size_t i = 0; i < n; ++i)
    if (!finite(def.positions[i]))
      throw Error("cloth: position " + std::to_string(i) + " is not finite");
  if (!(std::isfinite(def.thickness) && def.thickness > 0.0f))
    throw Error("cloth: thickness must be finite and > 0");
  if (!finiteNonNegative(def.stretchCompliance) || !finiteNonNegative(def.shearCompliance) ||
      !finiteNonNegative(def.bendCompliance))
    throw Error("cloth: compliance must be finite and >= 0");
  if (!(std::isfinite(def.areaDensity) && def.areaDensity > 0.0f))
    throw Error("cloth: areaDensity must be finite and > 0");
  if (!finiteNonNegative(def.damping)) throw Error("cloth: damping must be finite and >= 0");
  if (!finiteNonNegative(def.staticFriction) || !finiteNonNegative(def.dynamicFriction))
    throw Error("cloth: friction must be finite and >= 0");
  auto checkIndex = [n](uint32_t i, const char* what) {
    if (i >= n)
      throw Error(std::string("cloth: ") + what + " index " + std::to_string(i) +
                  " out of range (" + std::to_string(n) + " particles)");
  };
  Cloth c;
  c.triangles = def.triangles;
  c.mass.assign(n, 0.0f);
  for (const auto& t : def.triangles) {
    for (uint32_t i : t) checkIndex(i, "triangle");
    float area = 0.5f * glm::length(glm::cross(def.positions[t[1]] - def.positions[t[0]],
                                               def.positions[t[2]] - def.positions[t[0]]));
    for (uint32_t i : t) c.mass[i] += def.areaDensity * area / 3.0f;
  }
  std::vector<bool> pinned(n, false);
  for (uint32_t i : def.pinned) {
    checkIndex(i, "pinned");
    pinned[i] = true;
  }
  for (size_t i = 0; i < n; ++i) {
    if (!pinned[i] && !(c.mass[i] > 0.0f))
      throw Error("cloth: particle " + std::to_string(i) +
                  " has no mass (in no face of non-zero area) and is not pinned");
    c.particles.add(def.positions[i], pinned[i] ? 0.0f : 1.0f / c.mass[i]);
  }
  auto make = [&](const std::vector<ParticlePair>& pairs, const char* what) {
    std::vector<DistanceConstraint> out;
    out.reserve(pairs.size());
    for (const ParticlePair& p : pairs) {
      checkIndex(p[0], what);
      checkIndex(p[1], what);
      if (p[0] == p[1]) continue;
      out.push_back({p[0], p[1], glm::length(def.positions[p[0]] - def.positions[p[1]])});
    }
    return out;
  };
  if (def.stretch.empty() && def.shear.empty() && def.bend.empty()) {
    // Edges in sorted order (deterministic); remember the opposite vertex of each side.
    std::map<std::pair<uint32_t, uint32_t>, std::vector<uint32_t>> edges;
    for (const auto& t : def.triangles)
      for (int k = 0; k < 3; ++k) {
        uint32_t a = t[k], b = t[(k + 1) % 3], o = t[(k + 2) % 3];
        if (a != b) edges[std::minmax(a, b)].push_back(o);
      }
    std::vector<ParticlePair> stretch, bend;
    for (const auto& [e, opposite] : edges) {
      stretch.push_back({e.first, e.second});
      if (opposite.size() == 2 && opposite[0] != opposite[1])
        bend.push_back({opposite[0], opposite[1]});
    }
    c.stretch = make(stretch, "stretch");
    c.bend = make(bend, "bend");
  } else {
    c.stretch = make(def.stretch, "stretch");
    c.shear = make(def.shear, "shear");
    c.bend = make(def.bend, "bend");
  }
  c.radius = 0.5f * def.thickness;
  c.stretchCompliance = def.stretchCompliance;
  c.shearCompliance = def.shearCompliance;
  c.bendCompliance = def.bendCompliance;
  c.damping = def.damping;
  c.staticFriction = def.staticFriction;
  c.dynamicFriction = def.dynamicFriction;
  c.rebuildBatches();
  return c;
}

}  // namespace spheremesh
