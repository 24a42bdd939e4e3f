// Two-sided Hausdorff assessment of a sphere-mesh against a triangle mesh (seed paper,
// section 5, Table 1), from area-uniform samples both ways and exact distances per sample.
#include "spheremesh/assessment.h"
#include "parallel.h"

#include <cmath>
#include <thread>

#include <glm/geometric.hpp>

#include "spheremesh/triangle_distance.h"

namespace spheremesh {

namespace {

using detail::parallelFor;

// Fills the statistics: max over every counted point, mean and RMS over the area-uniform ones
// (indices >= firstUniform) unless there are none, in which case over all counted points.
// Sums are in double and in index order, for determinism.
OneSided summarize(const std::vector<float>& d, const std::vector<char>& counted,
                   size_t firstUniform, float diagonal) {
  OneSided s;
  double sum = 0.0, sum2 = 0.0, sumAll = 0.0, sum2All = 0.0;
  size_t nUniform = 0, nAll = 0;
  for (size_t i = 0; i < d.size(); ++i) {
    if (!counted[i]) continue;
    const double x = d[i];
    s.max = std::max(s.max, d[i]);
    ++nAll;
    sumAll += x;
    sum2All += x * x;
    if (i >= firstUniform) {
      ++nUniform;
      sum += x;
      sum2 += x * x;
    }
  }
  s.samples = nAll;
  if (nUniform == 0) {
    sum = sumAll;
    sum2 = sum2All;
    nUniform = nAll;
  }
  if (nUniform > 0) {
    s.mean = float(sum / double(nUniform));
    s.rms = float(std::sqrt(sum2 / double(nUniform)));
  }
  if (diagonal > 0.0f) {
    s.maxPercent = 100.0f * s.max / diagonal;
    s.meanPercent = 100.0f * s.mean / diagonal;
    s.rmsPercent = 100.0f * s.rms / diagonal;
  }
  return s;
}

// Every vertex as a mesh point: normal = area-weighted face normal sum, element = the first
// incident face (UINT32_MAX for a vertex in no face).
std::vector<SurfacePoint> vertexPoints(const TriangleMesh& mesh) {
  std::vector<SurfacePoint> v(mesh.positions.size());
  std::vector<glm::dvec3> normals(mesh.positions.size(), glm::dvec3(0.0));
  for (size_t i = 0; i < v.size(); ++i) v[i].position = mesh.positions[i];
  for (uint32_t f = 0; f < mesh.triangles.size(); ++f) {
    const glm::uvec3& t = mesh.triangles[f];
    const glm::dvec3 a(mesh.positions[t.x]), b(mesh.positions[t.y]), c(mesh.positions[t.z]);
    const glm::dvec3 n = glm::cross(b - a, c - a);  // Length = twice the area: the weight.
    for (int k = 0; k < 3; ++k) {
      normals[t[k]] += n;
      if (v[t[k]].element == UINT32_MAX) v[t[k]].element = f;
    }
  }
  for (size_t i = 0; i < v.size(); ++i) {
    const double len = glm::length(normals[i]);
    if (len > 0.0) v[i].normal = glm::vec3(normals[i] / len);
  }
  return v;
}

}  // namespace

AssessmentResult assess(const TriangleMesh& mesh, const Shape& shape,
                        const AssessmentSettings& settings) {
  validateOrThrow(mesh);
  AssessmentResult result;
  result.diagonal = boundingBoxDiagonal(mesh);

  // Mesh -> sphere-mesh. Independent seeds per direction (derived from the one seed) so that
  // changing one sample count leaves the other stream alone.
  std::vector<SurfacePoint> meshPoints = vertexPoints(mesh);
  const size_t vertexCount = meshPoints.size();
  {
    std::vector<SurfacePoint> samples =
        sampleTriangleMesh(mesh, settings.meshSamples, settings.seed * 2 + 0);
    meshPoints.insert(meshPoints.end(), samples.begin(), samples.end());
  }
  // Cancellation is polled per point (a relaxed load, nothing beside a distance query).
  auto cancelled = [&] {
    return settings.cancel && settings.cancel->load(std::memory_order_relaxed);
  };
  std::vector<float> meshDistances(meshPoints.size());
  parallelFor(meshPoints.size(), settings.threads, [&](size_t i) {
    if (cancelled()) return;
    meshDistances[i] = std::abs(shape.signedDistance(meshPoints[i].position));
  });
  if (cancelled()) {
    result.cancelled = true;
    return result;
  }
  std::vector<char> counted(meshPoints.size(), 1);
  for (size_t i = 0; i < vertexCount; ++i) counted[i] = meshPoints[i].element != UINT32_MAX;
  result.meshToSphereMesh = summarize(meshDistances, counted, vertexCount, result.diagonal);

  // Sphere-mesh -> mesh.
  BoundarySampleSettings bs;
  bs.count = settings.boundarySamples;
  bs.seed = settings.seed * 2 + 1;
  bs.threads = settings.threads;
  BoundarySamples boundary = sampleBoundary(shape, bs);
  result.boundaryArea = boundary.boundaryArea;
  result.boundaryComplete = boundary.complete;
  const TriangleMeshDistance tmd(mesh);
  std::vector<float> boundaryDistances(boundary.points.size());
  parallelFor(boundary.points.size(), settings.threads, [&](size_t i) {
    if (!cancelled()) boundaryDistances[i] = tmd.distance(boundary.points[i].position);
  });
  if (cancelled()) {
    result.cancelled = true;
    return result;
  }
  result.sphereMeshToMesh = summarize(
      boundaryDistances, std::vector<char>(boundaryDistances.size(), 1), 0, result.diagonal);

  if (settings.keepPerPoint) {
    result.meshPoints = std::move(meshPoints);
    result.meshPointDistances = std::move(meshDistances);
    result.boundaryPoints = std::move(boundary.points);
    result.boundaryPointDistances = std::move(boundaryDistances);
  }
  return result;
}

AssessmentResult assess(const TriangleMesh& mesh, const SphereMesh& model,
                        const AssessmentSettings& settings) {
  // Hundreds of thousands of distance queries on one static shape: the candidate grid's few
  // milliseconds of build time pay for themselves many times over.
  ShapeSettings shapeSettings;
  shapeSettings.candidateGrid = true;
  shapeSettings.rayPieces = false;  // no ray casts here
  const Shape shape(model, shapeSettings);
  return assess(mesh, shape, settings);
}

}  // namespace spheremesh
