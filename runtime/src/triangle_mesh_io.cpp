// Triangle-mesh input by file extension, and what the readers share. Each format has its own
// parser (ply_io.cpp, obj_io.cpp, off_io.cpp, stl_io.cpp, gltf_io.cpp); none of them trusts a
// count before checking it against the bytes left, so malformed input fails fast with the line
// or byte offset rather than hanging or allocating without bound.

#include <algorithm>
#include <numeric>
#include <string>
#include <tuple>
#include <vector>

#include "spheremesh/error.h"
#include "spheremesh/file_util.h"
#include "spheremesh/gltf_io.h"
#include "spheremesh/triangle_mesh_io.h"
#include "triangle_mesh_io_common.h"

namespace spheremesh {

namespace io {

TriangleMesh weldExactCorners(std::vector<glm::vec3>&& corners) {
  const size_t n = corners.size();
  if (n > size_t(UINT32_MAX)) throw Error("too many triangle corners to index with 32 bits");
  // Adding +0 turns -0 into +0, so the sort key and the equality agree.
  for (glm::vec3& p : corners) p += glm::vec3(0.0f);
  // A stable sort by position puts each group's first occurrence first: it becomes the shared
  // vertex, and vertices are numbered in file order.
  std::vector<uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
    return std::tie(corners[a].x, corners[a].y, corners[a].z) <
           std::tie(corners[b].x, corners[b].y, corners[b].z);
  });
  std::vector<uint32_t> rep(n);
  for (size_t k = 0; k < n; ++k)
    rep[order[k]] =
        k > 0 && corners[order[k]] == corners[order[k - 1]] ? rep[order[k - 1]] : order[k];
  order.clear();
  order.shrink_to_fit();
  TriangleMesh mesh;
  std::vector<uint32_t> index(n, UINT32_MAX);
  for (size_t i = 0; i < n; ++i)
    if (rep[i] == i) {
      index[i] = static_cast<uint32_t>(mesh.positions.size());
      mesh.positions.push_back(corners[i]);
    }
  mesh.triangles.reserve(n / 3);
  for (size_t t = 0; t + 2 < n; t += 3)
    mesh.triangles.push_back({index[rep[t]], index[rep[t + 1]], index[rep[t + 2]]});
  return mesh;
}

}  // namespace io

TriangleMesh parseTriangleMesh(std::string_view bytes, const std::string& name) {
  const std::string ext = fileExtension(name);
  if (ext == "obj") return parseTriangleMeshObj(bytes, name);
  if (ext == "off") return parseTriangleMeshOff(bytes, name);
  if (ext == "stl") return parseTriangleMeshStl(bytes, name);
  if (ext == "ply") return parseTriangleMeshPly(bytes, name);
  if (ext == "gltf" || ext == "glb") return parseTriangleMeshGltf(bytes, name);
  throw Error(name + ": unknown mesh format '" + ext +
              "' (expected obj, off, ply, stl, gltf or glb)");
}

}  // namespace spheremesh
