// spheremesh info: counts, bounds, radius range and validation verdict of a sphere-mesh file.
#include <cmath>
#include <cstdio>
#include <sstream>

#include "cli.h"
#include "spheremesh/error.h"
#include "spheremesh/file_util.h"
#include "spheremesh/sphere_mesh.h"
#include "spheremesh/sphere_mesh_io.h"

namespace spheremesh::cli {
namespace {

const char* kHelp =
    "usage: spheremesh info MODEL [--json]\n"
    "\n"
    "Prints the counts (spheres, segments, triangles, isolated spheres), the bounding box of\n"
    "the solid, the radius range and whether the sphere-mesh is valid and canonical.\n"
    "MODEL: .sphere-mesh (the seed paper's editor format), .ply, .gltf or .glb.\n"
    "\n"
    "  --json   one JSON object on stdout instead of the table\n"
    "\n"
    "Exit status: 0 valid, 1 unreadable or invalid (the reason on stderr), 2 usage.\n";

int run(const std::vector<std::string>& argv) {
  Args args(argv, {"--json"}, {});
  args.expectPositionals(1, 1, "spheremesh info MODEL [--json]");
  const std::string& path = args.positionals()[0];
  // The readers validate: an invalid file ends here with the reader's one-line reason.
  SphereMesh mesh = readSphereMesh(path);
  Counts counts = countElements(mesh);
  Bounds box = solidBounds(mesh);
  float rmin = INFINITY, rmax = -INFINITY;
  for (const Sphere& s : mesh.spheres) {
    rmin = std::min(rmin, s.radius);
    rmax = std::max(rmax, s.radius);
  }
  if (mesh.spheres.empty()) rmin = rmax = 0.0f;
  SphereMesh canon = canonicalize(mesh);
  bool canonical = canon.segments.size() == mesh.segments.size() &&
                   canon.triangles.size() == mesh.triangles.size();
  if (args.has("--json")) {
    std::printf(
        "{\"file\": %s, \"valid\": true, \"canonical\": %s, \"spheres\": %zu, \"segments\": %zu, "
        "\"triangles\": %zu, \"isolated_spheres\": %zu, \"canonical_segments\": %zu, "
        "\"canonical_triangles\": %zu, \"bounds_min\": [%.9g, %.9g, %.9g], "
        "\"bounds_max\": [%.9g, %.9g, %.9g], \"radius_min\": %.9g, \"radius_max\": %.9g}\n",
        jsonString(path).c_str(), canonical ? "true" : "false", counts.spheres, counts.segments,
        counts.triangles, counts.isolated, canon.segments.size(), canon.triangles.size(), box.min.x,
        box.min.y, box.min.z, box.max.x, box.max.y, box.max.z, rmin, rmax);
    return 0;
  }
  std::printf("file       %s\n", path.c_str());
  std::printf("spheres    %zu (%zu isolated)\n", counts.spheres, counts.isolated);
  std::printf("segments   %zu\n", counts.segments);
  std::printf("triangles  %zu\n", counts.triangles);
  if (!canonical)
    std::printf("canonical  no: %zu segments and %zu triangles after removing redundant ones\n",
                canon.segments.size(), canon.triangles.size());
  else
    std::printf("canonical  yes\n");
  std::printf("bounds     [%g, %g, %g] .. [%g, %g, %g]\n", box.min.x, box.min.y, box.min.z,
              box.max.x, box.max.y, box.max.z);
  std::printf("radius     %g .. %g\n", rmin, rmax);
  std::printf("valid      yes\n");
  return 0;
}

Register reg({"info", "counts, bounds, radius range and validity of a sphere-mesh", kHelp, run});

}  // namespace
}  // namespace spheremesh::cli
