#pragma once
// Shared checks of the fuzz targets: a mesh a reader accepted must be valid and survive a
// format/parse round trip with the same counts; anything else is a bug, so abort.
#include <cstdio>
#include <cstdlib>

#include "spheremesh/sphere_mesh.h"
#include "spheremesh/sphere_mesh_io.h"

namespace spheremesh::fuzz {

/// Aborts (a fuzzer finding) unless @p m is valid and reads back with the same counts.
inline void checkRoundTrip(const SphereMesh& m, SphereMeshFormat format) {
  if (auto issue = validate(m)) {
    std::fprintf(stderr, "reader accepted an invalid mesh: %s\n", issue->message.c_str());
    std::abort();
  }
  SphereMesh back = parseSphereMesh(formatSphereMesh(m, format), "roundtrip");
  if (back.spheres.size() != m.spheres.size() || back.segments.size() != m.segments.size() ||
      back.triangles.size() != m.triangles.size()) {
    std::fprintf(stderr, "round trip changed the counts\n");
    std::abort();
  }
}

}  // namespace spheremesh::fuzz
