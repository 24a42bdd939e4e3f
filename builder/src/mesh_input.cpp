// Triangle-mesh input and preparation. The runtime's parsers read the files (triangle_mesh_io.h);
// OpenMesh only pre-decimates, on data those parsers have validated. Everything the SQEM needs
// is done on the plain triangle soup, so open, non-manifold and multi-part meshes pass
// (OpenMesh's halfedge structure is only required by the optional decimation).
#include "spheremesh/mesh_input.h"
#include "spheremesh/triangle_mesh_io.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <numeric>
#include <tuple>

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>
#include <glm/geometric.hpp>

#include "spheremesh/error.h"
#include "spheremesh/file_util.h"

namespace spheremesh {
namespace {

using OmMesh = OpenMesh::TriMesh_ArrayKernelT<>;

// Silences OpenMesh's own stderr chatter ("complex edge", "cannot open file") while alive:
// problems reach the caller as spheremesh::Error instead.
class QuietOpenMesh {
 public:
  QuietOpenMesh()
      : err_(omerr().is_enabled()), log_(omlog().is_enabled()), out_(omout().is_enabled()) {
    omerr().disable();
    omlog().disable();
    omout().disable();
  }
  ~QuietOpenMesh() {
    if (err_) omerr().enable();
    if (log_) omlog().enable();
    if (out_) omout().enable();
  }
  QuietOpenMesh(const QuietOpenMesh&) = delete;
  QuietOpenMesh& operator=(const QuietOpenMesh&) = delete;

 private:
  bool err_, log_, out_;
};

// Smallest-index representative union-find, so welding does not depend on visiting order.
struct UnionFind {
  std::vector<uint32_t> parent;
  explicit UnionFind(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  uint32_t find(uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(uint32_t x, uint32_t y) {
    x = find(x), y = find(y);
    if (x == y) return;
    if (x < y) std::swap(x, y);
    parent[x] = y;
  }
};

// Welds vertices within @p tol of each other (transitively); returns each vertex's
// representative (the smallest index of its cluster).
std::vector<uint32_t> weldMap(const std::vector<glm::vec3>& p, double tol) {
  const size_t n = p.size();
  UnionFind uf(n);
  std::vector<uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  if (!(tol > 0.0)) {
    auto key = [&](uint32_t i) { return std::make_tuple(p[i].x, p[i].y, p[i].z, i); };
    std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return key(a) < key(b); });
    for (size_t k = 1; k < n; ++k)
      if (p[order[k]] == p[order[k - 1]]) uf.unite(order[k], order[k - 1]);
  } else {
    // Cells much larger than tol: a partner can only sit in a neighbouring cell when the point
    // is within tol of that side, so most points look at their own cell only.
    const double cell = 16.0 * tol;
    glm::dvec3 lo(p[0]);
    for (const glm::vec3& q : p) lo = glm::min(lo, glm::dvec3(q));
    using Key = std::array<int64_t, 3>;
    std::vector<Key> keys(n);
    for (size_t i = 0; i < n; ++i)
      for (int a = 0; a < 3; ++a)
        keys[i][a] = static_cast<int64_t>(std::floor((double(p[i][a]) - lo[a]) / cell));
    std::sort(order.begin(), order.end(),
              [&](uint32_t a, uint32_t b) { return std::tie(keys[a], a) < std::tie(keys[b], b); });
    std::vector<Key> sortedKeys(n);
    for (size_t k = 0; k < n; ++k) sortedKeys[k] = keys[order[k]];
    const double tol2 = tol * tol;
    for (uint32_t i = 0; i < n; ++i) {
      int lo3[3], hi3[3];
      for (int a = 0; a < 3; ++a) {
        const double f = (double(p[i][a]) - lo[a]) / cell - double(keys[i][a]);
        lo3[a] = f * cell < tol ? -1 : 0;
        hi3[a] = (1.0 - f) * cell < tol ? 1 : 0;
      }
      for (int dx = lo3[0]; dx <= hi3[0]; ++dx)
        for (int dy = lo3[1]; dy <= hi3[1]; ++dy)
          for (int dz = lo3[2]; dz <= hi3[2]; ++dz) {
            const Key k{keys[i][0] + dx, keys[i][1] + dy, keys[i][2] + dz};
            auto range = std::equal_range(sortedKeys.begin(), sortedKeys.end(), k);
            for (auto it = range.first; it != range.second; ++it) {
              const uint32_t j = order[it - sortedKeys.begin()];
              if (j <= i) continue;
              const glm::dvec3 d = glm::dvec3(p[i]) - glm::dvec3(p[j]);
              if (glm::dot(d, d) <= tol2) uf.unite(i, j);
            }
          }
    }
  }
  std::vector<uint32_t> rep(n);
  for (uint32_t i = 0; i < n; ++i) rep[i] = uf.find(i);
  return rep;
}

// True when every undirected edge is used by exactly two faces.
bool isClosed(const TriangleMesh& m) {
  std::vector<std::pair<uint32_t, uint32_t>> edges;
  edges.reserve(m.triangles.size() * 3);
  for (const glm::uvec3& t : m.triangles)
    for (int k = 0; k < 3; ++k) edges.push_back(std::minmax(t[k], t[(k + 1) % 3]));
  std::sort(edges.begin(), edges.end());
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    if (j - i != 2) return false;
    i = j;
  }
  return !edges.empty();
}

TriangleMesh fromOpenMesh(const OmMesh& om) {
  TriangleMesh m;
  m.positions.reserve(om.n_vertices());
  for (auto v : om.vertices()) {
    const auto& q = om.point(v);
    m.positions.emplace_back(q[0], q[1], q[2]);
  }
  m.triangles.reserve(om.n_faces());
  for (auto f : om.faces()) {
    glm::uvec3 t;
    int k = 0;
    for (auto v : om.fv_range(f)) {
      if (k < 3) t[k] = static_cast<uint32_t>(v.idx());
      ++k;
    }
    if (k == 3) m.triangles.push_back(t);
  }
  return m;
}

// Pre-decimation with OpenMesh's quadric decimater. Faces the halfedge structure rejects
// (non-manifold) get their own copies of their vertices, as OpenMesh's importer does.
bool decimate(TriangleMesh& mesh, size_t targetFaces, std::string& note) {
  try {
    QuietOpenMesh quiet;
    OmMesh om;
    std::vector<OmMesh::VertexHandle> vh;
    vh.reserve(mesh.positions.size());
    for (const glm::vec3& p : mesh.positions) vh.push_back(om.add_vertex({p.x, p.y, p.z}));
    size_t separated = 0;
    for (const glm::uvec3& t : mesh.triangles) {
      if (om.add_face(vh[t[0]], vh[t[1]], vh[t[2]]).is_valid()) continue;
      ++separated;
      std::array<OmMesh::VertexHandle, 3> copy;
      for (int k = 0; k < 3; ++k) copy[k] = om.add_vertex(om.point(vh[t[k]]));
      om.add_face(copy[0], copy[1], copy[2]);
    }
    OpenMesh::Decimater::DecimaterT<OmMesh> decimater(om);
    OpenMesh::Decimater::ModQuadricT<OmMesh>::Handle quadric;
    decimater.add(quadric);
    if (!decimater.initialize()) {
      note = "pre-decimation skipped: OpenMesh's decimater did not initialise";
      return false;
    }
    decimater.decimate_to_faces(0, targetFaces);
    om.garbage_collection();
    if (om.n_faces() == 0) {
      note = "pre-decimation skipped: it left no faces";
      return false;
    }
    mesh = fromOpenMesh(om);
    if (separated > 0)
      note = "pre-decimation: " + std::to_string(separated) +
             " non-manifold faces were decimated apart from their neighbours";
    return true;
  } catch (const std::exception& e) {
    note = std::string("pre-decimation failed: ") + e.what();
    return false;
  }
}

}  // namespace

TriangleMesh prepareMesh(const TriangleMesh& in, const PrepareOptions& options,
                         PrepareReport* report) {
  PrepareReport local;
  PrepareReport& r = report ? *report : local;
  r = PrepareReport{};
  r.verticesIn = in.positions.size();
  r.facesIn = in.triangles.size();
  if (!in.triangles.empty()) validateOrThrow(in);
  for (size_t i = 0; i < in.positions.size(); ++i) {
    const glm::vec3& p = in.positions[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw Error("vertex " + std::to_string(i) + " has a non-finite coordinate");
  }
  const double diag = boundingBoxDiagonal(in);
  const std::vector<uint32_t> rep =
      weldMap(in.positions, std::max(0.0, options.weldTolerance) * diag);

  // Faces over representatives; degenerate ones and same-orientation duplicates go. Opposite
  // orientations both stay: together they are a two-sided sheet.
  std::vector<std::array<uint32_t, 4>> faces;  // rotated corners + original index
  faces.reserve(in.triangles.size());
  const double minCross = 1e-14 * diag * diag;
  for (uint32_t f = 0; f < in.triangles.size(); ++f) {
    uint32_t a = rep[in.triangles[f][0]], b = rep[in.triangles[f][1]], c = rep[in.triangles[f][2]];
    bool degenerate = a == b || b == c || a == c;
    if (!degenerate && options.dropDegenerateFaces) {
      const glm::dvec3 pa(in.positions[a]), pb(in.positions[b]), pc(in.positions[c]);
      degenerate = !(glm::length(glm::cross(pb - pa, pc - pa)) > minCross);
    }
    if (degenerate && (options.dropDegenerateFaces || a == b || b == c || a == c)) {
      ++r.degenerateFaces;
      continue;
    }
    while (!(a < b && a < c)) std::tie(a, b, c) = std::make_tuple(b, c, a);
    faces.push_back({a, b, c, f});
  }
  std::sort(faces.begin(), faces.end());
  std::vector<std::array<uint32_t, 4>> unique;
  for (const auto& f : faces)
    if (unique.empty() || !std::equal(f.begin(), f.begin() + 3, unique.back().begin()))
      unique.push_back(f);
  r.degenerateFaces += faces.size() - unique.size();
  // Back to input order, so the output follows the file.
  std::sort(unique.begin(), unique.end(), [](const auto& x, const auto& y) { return x[3] < y[3]; });

  TriangleMesh out;
  std::vector<uint32_t> newIndex(in.positions.size(), UINT32_MAX);
  std::vector<char> used(in.positions.size(), options.dropUnusedVertices ? 0 : 1);
  for (const auto& f : unique) used[f[0]] = used[f[1]] = used[f[2]] = 1;
  for (uint32_t i = 0; i < in.positions.size(); ++i) {
    if (rep[i] != i) ++r.weldedVertices;
    if (rep[i] == i && used[i]) {
      newIndex[i] = static_cast<uint32_t>(out.positions.size());
      out.positions.push_back(in.positions[i]);
    }
  }
  out.triangles.reserve(unique.size());
  for (const auto& f : unique)
    out.triangles.push_back({newIndex[f[0]], newIndex[f[1]], newIndex[f[2]]});

  if (options.orientOutward && isClosed(out)) {
    double volume = 0.0;
    for (const glm::uvec3& t : out.triangles)
      volume +=
          glm::dot(glm::dvec3(out.positions[t[0]]),
                   glm::cross(glm::dvec3(out.positions[t[1]]), glm::dvec3(out.positions[t[2]])));
    if (volume < 0.0) {
      for (glm::uvec3& t : out.triangles) std::swap(t[1], t[2]);
      r.flipped = true;
    }
  }

  if (options.predecimateFaces > 0 && out.triangles.size() > options.predecimateFaces) {
    TriangleMesh decimated = out;
    if (decimate(decimated, options.predecimateFaces, r.note)) {
      PrepareOptions again = options;
      again.predecimateFaces = 0;
      PrepareReport second;
      out = prepareMesh(decimated, again, &second);
      r.decimated = true;
      r.flipped = r.flipped != second.flipped;
    }
  }
  r.verticesOut = out.positions.size();
  r.facesOut = out.triangles.size();
  return out;
}

TriangleMesh readTriangleMesh(const std::string& path, const InputOptions& options,
                              PrepareReport* report) {
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st)) throw Error(path + ": no such file");
  if (std::filesystem::is_directory(st)) throw Error(path + ": is a directory");
  const std::string ext = fileExtension(path);
  // Our own readers for every format (triangle_mesh_io.h): OpenMesh's loop forever or hang on
  // some malformed input (a fuzzer found its PLY reader spinning on "end_header" run into the
  // next line, and its OFF reader on a 16-byte file), and skip lines they cannot parse; ours
  // are fuzzed, name the line of the first problem and check counts before allocating.
  // Checked before reading, so that a file of unknown type is not read in full first.
  static constexpr const char* kFormats[] = {"obj", "off", "ply", "stl", "gltf", "glb"};
  if (std::find(std::begin(kFormats), std::end(kFormats), ext) == std::end(kFormats))
    throw Error(path + ": unknown mesh format '" + ext +
                "' (expected obj, off, ply, stl, gltf or glb)");
  TriangleMesh mesh = parseTriangleMesh(readFile(path), path);
  validateOrThrow(mesh, path);
  if (!options.prepare) {
    if (report) {
      *report = PrepareReport{};
      report->verticesIn = report->verticesOut = mesh.positions.size();
      report->facesIn = report->facesOut = mesh.triangles.size();
    }
    return mesh;
  }
  TriangleMesh prepared = prepareMesh(mesh, options.preparation, report);
  if (prepared.triangles.empty())
    throw Error(path + ": mesh has no faces left after dropping degenerate ones");
  return prepared;
}

}  // namespace spheremesh
