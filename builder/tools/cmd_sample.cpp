// spheremesh sample: an area-uniform point cloud, with normals, of a sphere-mesh's boundary.
#include <cstdio>
#include <string>

#include "cli.h"
#include "spheremesh/error.h"
#include "spheremesh/file_util.h"
#include "spheremesh/sampling.h"
#include "spheremesh/shape.h"
#include "spheremesh/sphere_mesh_io.h"

namespace spheremesh::cli {
namespace {

const char* kHelp =
    "usage: spheremesh sample MODEL -o CLOUD.ply [--count N] [--seed S] [--ascii]\n"
    "\n"
    "Writes N points uniform by area on the boundary of MODEL's solid, with outward normals, as\n"
    "a PLY point cloud (x y z nx ny nz). Each primitive's own surface is sampled in proportion\n"
    "to its area and a point is kept only when no other primitive contains it.\n"
    "\n"
    "  -o, --output FILE  the PLY to write (required)\n"
    "  --count N          points (default 100000)\n"
    "  --seed S           seed (default 1)\n"
    "  --ascii            ASCII PLY (default binary little-endian)\n";

std::string cloudPly(const std::vector<SurfacePoint>& points, bool binary) {
  std::string out = "ply\nformat ";
  out += binary ? "binary_little_endian" : "ascii";
  out += " 1.0\ncomment boundary samples of a sphere-mesh (spheremesh sample)\nelement vertex " +
         std::to_string(points.size()) +
         "\nproperty float x\nproperty float y\nproperty float z\nproperty float nx\n"
         "property float ny\nproperty float nz\nend_header\n";
  char line[160];
  for (const SurfacePoint& p : points) {
    const float v[6] = {p.position.x, p.position.y, p.position.z,
                        p.normal.x,   p.normal.y,   p.normal.z};
    if (binary) {
      out.append(reinterpret_cast<const char*>(v), sizeof v);  // x86/ARM are little-endian
    } else {
      std::snprintf(line, sizeof line, "%.9g %.9g %.9g %.6g %.6g %.6g\n", v[0], v[1], v[2], v[3],
                    v[4], v[5]);
      out += line;
    }
  }
  return out;
}

int run(const std::vector<std::string>& argv) {
  std::vector<std::string> args = argv;
  for (auto& a : args)
    if (a == "-o") a = "--output";
  Args parsed(args, {"--ascii"}, {"--output", "--count", "--seed"});
  parsed.expectPositionals(1, 1, "spheremesh sample MODEL -o CLOUD.ply [--count N]");
  auto output = parsed.value("--output");
  if (!output) throw UsageError("missing -o CLOUD.ply");
  if (fileExtension(*output) != "ply") throw UsageError("the point cloud is written as .ply");
  BoundarySampleSettings settings;
  if (auto n = parsed.count("--count")) {
    if (*n == 0) throw UsageError("--count must be at least 1");
    settings.count = static_cast<size_t>(*n);
  }
  if (auto s = parsed.count("--seed")) settings.seed = static_cast<uint64_t>(*s);
  SphereMesh model = readSphereMesh(parsed.positionals()[0]);
  if (model.empty()) throw Error(parsed.positionals()[0] + ": sphere-mesh has no spheres");
  Shape shape(model);
  BoundarySamples samples = sampleBoundary(shape, settings);
  writeFileAtomically(*output, cloudPly(samples.points, !parsed.has("--ascii")));
  std::printf("wrote %s: %zu boundary points (boundary area %.6g, %zu candidates)%s\n",
              output->c_str(), samples.points.size(), samples.boundaryArea, samples.candidates,
              samples.complete ? "" : "; stopped early: most of the parts are swallowed");
  return 0;
}

Register reg({"sample", "area-uniform point cloud of a sphere-mesh's boundary (PLY)", kHelp, run});

}  // namespace
}  // namespace spheremesh::cli
