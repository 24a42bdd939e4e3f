#pragma once
// Private pieces of the sphere-mesh optimiser (optimize.h): a mutable model of spheres and
// elements, exact element distances in double that also return the interpolation weights of the
// nearest interpolated sphere (the gradient of a distance with respect to the sphere parameters
// follows from them by the envelope theorem), the sample sets both ways, the continuous fit
// (fit.cpp) and the connectivity search (connectivity_search.cpp).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "spheremesh/sphere_mesh.h"
#include "spheremesh/triangle_distance.h"
#include "spheremesh/triangle_mesh.h"

namespace spheremesh::detail {

// An element over 1 (an isolated sphere), 2 (a segment) or 3 (a triangle) spheres.
struct Elem {
  uint8_t n = 1;
  std::array<uint32_t, 3> v{0, 0, 0};
};

// Spheres (xyz = centre, w = radius) and elements; every sphere is in at least one element.
struct Model {
  std::vector<glm::dvec4> spheres;
  std::vector<Elem> elems;
};

// The model of a sphere-mesh: isolated spheres, then segments, then triangles of its canonical
// form, so element i is Shape's primitive i.
Model toModel(const SphereMesh& mesh);
// The canonical sphere-mesh of a model (unused spheres dropped, indices compacted).
SphereMesh toSphereMesh(const Model& model);
// The model in canonical order (toModel(toSphereMesh(model))): what sampling expects.
Model canonicalModel(const Model& model);
// Merges sphere `removed` into sphere `kept` (which becomes `merged`), degrades and dedupes the
// elements (TGB13 3.1) and drops the removed sphere (higher indices shift down).
Model collapseModel(const Model& model, uint32_t kept, uint32_t removed, const glm::dvec4& merged);
// Removes repeated corners, duplicates, elements contained in another's corner set.
void cleanElems(std::vector<Elem>& elems);

// Precomputed constants of one element for distance queries (DESIGN.md, "Exact geometry").
struct ElemGeom {
  uint8_t n = 1;
  std::array<uint32_t, 3> v{0, 0, 0};
  std::array<glm::dvec3, 3> c{};
  std::array<double, 3> r{};
  bool plane = false;  // triangle with tangent planes
  glm::dvec3 m{0.0}, nPlus{0.0}, nMinus{0.0}, dual1{0.0}, dual2{0.0};
  double sinPlane = 0.0;
  // Edge cones 01, 12, 20 (index 0 is the segment of a 2-element): axis, length, tangent slope;
  // length 0 marks an edge whose larger end sphere holds the other (then `big` is that end).
  std::array<glm::dvec3, 3> axis{};
  std::array<double, 3> length{}, slope{};
  std::array<int, 3> big{};
  glm::dvec3 bc{0.0};  // bounding sphere: |p - bc| - br <= distance
  double br = 0.0;
};

// Constants of element @p e over @p spheres.
ElemGeom makeGeom(const std::vector<glm::dvec4>& spheres, const Elem& e);

// Nearest interpolated sphere of an element to a point: d = |p - c(w)| - r(w) minimised over the
// weights w (the exact signed distance of the primitive), the weights, and n = unit(p - c(w)).
struct ElemHit {
  double d = 0.0;
  std::array<double, 3> w{1.0, 0.0, 0.0};
  glm::dvec3 n{0.0, 0.0, 1.0};
};

// Exact signed distance and weights for @p p.
ElemHit closestOnElem(const ElemGeom& g, const glm::dvec3& p);
// Signed distance only (the same value as closestOnElem(g, p).d, without the weights and the
// direction: the search's inner loops need nothing else, and it is their hot spot).
double elemDistance(const ElemGeom& g, const glm::dvec3& p);

// A boundary sample that moves with the spheres: the point c(w) + r(w) n of element `elem`.
struct BoundarySample {
  uint32_t elem = 0;
  std::array<double, 3> w{1.0, 0.0, 0.0};
  glm::dvec3 n{0.0, 0.0, 1.0};
};

// Position of a boundary sample over @p geoms.
glm::dvec3 boundaryPosition(const std::vector<ElemGeom>& geoms, const BoundarySample& s);

// The fixed data of one optimisation: the mesh, its samples, its distance structure.
struct Target {
  const TriangleMesh* mesh = nullptr;
  std::vector<glm::dvec3> points;  // mesh vertices and area-uniform samples
  TriangleMeshDistance distance;
  double diagonal = 1.0;
  size_t boundarySamples = 2000;
  uint64_t seed = 1;
};

// Builds the target: every vertex (at most @p maxVertices of them, evenly strided) plus
// @p samples area-uniform points.
Target makeTarget(const TriangleMesh& mesh, size_t samples, size_t boundarySamples, uint64_t seed,
                  size_t maxVertices = SIZE_MAX);

// Adds to the target's points the @p keep mesh points farthest from @p model's solid (absolute
// signed distance) among @p dense fresh area-uniform samples: the inner samples then see the
// spots that a dense measure finds and a sparse one misses (an active set for the max).
size_t addWorstPoints(Target& target, const Model& model, size_t dense, size_t keep, uint64_t seed);

// Area-uniform samples of the boundary of the union of @p geoms: points on the parts' surfaces
// (corner spheres, edge-cone sides, tangent triangles) that neither those elements nor @p others
// hold deeper than @p tolerance; at most @p count, from at most 20 x count candidates, after
// @p perPart draws on every part whatever its area (those are not area-uniform).
std::vector<BoundarySample> sampleParts(const std::vector<ElemGeom>& geoms,
                                        const std::vector<ElemGeom>& others, size_t count,
                                        uint64_t seed, double tolerance, int perPart = 0);
// The largest distance to the mesh over @p perPart boundary samples of every part of @p model
// (each corner sphere, edge cone and tangent triangle), whatever its area: a small sphere or a
// sliver that pokes out of the mesh is a large distance on a tiny area, which area-uniform
// samples (the check's among them) rarely see, and a dense assessment then finds.
double partwiseMaxDistance(const Target& target, const Model& model, int perPart, uint64_t seed);
// Area-uniform boundary samples of @p model, parameterised by element.
std::vector<BoundarySample> sampleModelBoundary(const Model& model, size_t count, uint64_t seed);

// A model measured on a target's samples, ready for local evaluation of moves (the measured
// collapse and the topology search both start from one).
struct Measured {
  Model model;  // canonical
  std::vector<ElemGeom> geoms;
  std::vector<double> pointD;           // signed distance of each mesh point to the solid
  std::vector<uint32_t> pointElem;      // the element nearest each mesh point
  std::vector<BoundarySample> bSample;  // boundary samples of the model
  std::vector<glm::dvec3> bPos;         // their positions
  std::vector<double> bD;               // their distance to the mesh
  std::vector<uint32_t> bElem;          // their elements
};

// Distance from @p p to the nearest of @p geoms not flagged in @p skip, if under @p bound (else
// bound), and in @p which that element's index (UINT32_MAX when none is under bound).
double nearestAll(const std::vector<ElemGeom>& geoms, const glm::dvec3& p, uint32_t* which,
                  const std::vector<char>* skip = nullptr, double bound = INFINITY);

// @p model canonicalised and measured on @p target's mesh points and on boundary samples drawn
// with @p seed.
Measured measureModel(const Target& target, const Model& model, uint64_t seed);

// Score of a model from its sample distances: the sampled two-sided max, plus a small share of
// 4-means both ways so that moves that do not change the max still rank by how much they help.
struct Score {
  double maxA = 0.0, maxB = 0.0, sumA = 0.0, sumB = 0.0;
  size_t nA = 0, nB = 0;
  void addA(double d) {
    d = std::abs(d);
    maxA = std::max(maxA, d);
    const double d2 = d * d;
    sumA += d2 * d2;
    ++nA;
  }
  void addB(double d) {
    maxB = std::max(maxB, d);
    const double d2 = d * d;
    sumB += d2 * d2;
    ++nB;
  }
  // The largest distance among the samples a move changed (mesh points whose distance
  // moved, boundary samples of the new elements).
  double local = 0.0;
  double means() const {
    const double ma = nA ? std::pow(sumA / double(nA), 0.25) : 0.0;
    const double mb = nB ? std::pow(sumB / double(nB), 0.25) : 0.0;
    return ma + mb;
  }
  // For accepting a move: the two-sided max it leaves.
  double value() const { return std::max(maxA, maxB) + 0.1 * means(); }
  // For ranking collapses: the damage where the collapse acts. Ranking by the global max would
  // make every collapse that stays under the current worst error look free (so the greedy
  // would spend detail it needs later, e.g. the camel's tail); the local max is the measured
  // analogue of the quadric cost of TGB13.
  double collapseCost() const { return local + 0.1 * means(); }
};

// The score of @p s's own samples.
Score scoreOf(const Measured& s);

// The score of @p s after a move, evaluated locally: the elements flagged in @p removed go and
// @p added (over @p spheres, which may differ from the model's only at spheres no kept element
// uses) come in. Mesh points re-measured where they lost their element or the added ones come
// nearer; boundary samples dropped with their element or when an added element hides them; the
// added elements' own boundary sampled (@p newSamples, @p seed). Score::local is the largest
// distance among the samples the move changed.
Score evaluateMove(const Target& target, const Measured& s, const std::vector<glm::dvec4>& spheres,
                   const std::vector<char>& removed, const std::vector<Elem>& added,
                   size_t newSamples, uint64_t seed);

// How the continuous fit runs.
struct FitOptions {
  int outerIterations = 4;   // resample the boundary and rebuild candidate lists this often
  int innerIterations = 25;  // L-BFGS iterations per outer iteration
  double power = 12.0;       // p of the p-mean surrogate of the max
  double boundaryWeight = 1.0;
  bool sharpen = false;  // double the power after each outer iteration (up to 8x)
};

// Moves centres and radii to lower a p-mean of the exact distances both ways (mesh samples to
// the solid, absolute signed distance so engulfed points count; boundary samples to the mesh),
// by L-BFGS. Returns the two maxima (A->B, B->A) measured on the samples at the end.
void fitModel(const Target& target, Model& model, const FitOptions& options);

// Sampled error of a model, in model units.
struct SampledError {
  double ab = 0.0, ba = 0.0;
  double max() const { return ab > ba ? ab : ba; }
};
// Measures @p model on the target's samples (the boundary freshly sampled).
SampledError sampledError(const Target& target, const Model& model);

// The connectivity search state and moves (connectivity_search.cpp).
struct SearchOptions {
  size_t targetSpheres = 0;    // collapse down to this (0: no target)
  double maxHausdorff = -1.0;  // inverse mode: collapse until the sampled error passes this
  FitOptions stepFit{1, 8, 12.0, 1.0, false};
  int newBoundarySamples = 192;
  int refinePairs = 8;        // pairs, best first, whose end-sphere merges are also tried
  int moveRounds = 16;        // accepted element moves at most
  double timeBudgetMs = 0.0;  // > 0: cheaper steps once spent (makes results load-dependent)
};

// A model on the way of the inverse mode's collapse, with its sampled two-sided maximum
// (absolute).
struct Snapshot {
  Model model;
  double error = 0.0;
};

// Collapses @p model with a measured-error cost until the target is reached (or, in the inverse
// mode, until the sampled error stays past options.maxHausdorff), refitting after every
// collapse. In the inverse mode, @p snapshots receives every model on the way, largest first.
void collapseMeasured(const Target& target, Model& model, const SearchOptions& options,
                      std::vector<Snapshot>* snapshots);

// How the topology search (optimize_search.cpp) runs; every limit is a count, so the result does
// not depend on the machine.
struct TopologyOptions {
  FitOptions stepFit{1, 8, 12.0, 1.0, false};  // the short fit after each accepted move
  int newBoundarySamples = 192;                // fresh boundary samples of a move's new elements
  int moveRounds = 8;          // accepted element moves at most, before and after the splits
  int neighbours = 5;          // each sphere's nearest spheres, by surface gap, for new elements
  double maxGap = 1.0;         // ... whose gap is under this many times the larger radius
  int splitRounds = 12;        // accepted split-merge moves at most
  int splitCandidates = 4;     // worst spheres tried per round
  int splitTrials = 16;        // split-merge moves tried at most
  int splitMoveRounds = 0;     // element moves after each split-merge, before it is judged
  int refinePairs = 8;         // split-merge: best pairs whose end-sphere merges are also tried
  int movesTried = 2;          // best-ranked element moves refitted and measured per round
  double minGain = 1e-3;       // relative drop of the sampled score that a move must bring
  double splitMinGain = 0.01;  // ... and a split-merge, a large change (above the samples' noise)
  double timeBudgetMs = 0.0;   // > 0: no further split-merge once spent (load-dependent result)
};

// Sphere @p v of @p s replaced by a plate: a triangle of three smaller spheres in the plane of the
// two largest principal axes of the mesh points v serves (those whose nearest interpolated sphere
// weighs v most), each taking over v's elements (a segment (v, a) becomes the triangles
// (vi, vj, a), a triangle (v, a, b) the triangles (vi, a, b)). One sphere more than a split in
// two; an empty model when v serves too few points for the axes.
Model plateSphere(const Target& target, const Measured& s, uint32_t v);

// At the model's sphere count: element moves (add a segment or a triangle between nearby
// spheres, drop an element, a triangle to its sides) and split-merge moves (split the sphere
// with the worst error in two or into a plate of three, collapse the cheapest pairs elsewhere),
// each kept only when the sampled error drops. Returns the number of accepted moves.
int refineTopology(const Target& target, Model& model, const TopologyOptions& options);

}  // namespace spheremesh::detail
