// spheremesh assess: two-sided Hausdorff distance between a triangle mesh and a sphere-mesh.
#include <cstdio>

#include "cli.h"
#include "report.h"
#include "spheremesh/assessment.h"
#include "spheremesh/error.h"
#include "spheremesh/mesh_input.h"
#include "spheremesh/sphere_mesh_io.h"

namespace spheremesh::cli {
namespace {

const char* kHelp =
    "usage: spheremesh assess MESH MODEL [--samples N] [--seed S] [--json]\n"
    "\n"
    "Measures how well the sphere-mesh MODEL approximates the triangle mesh MESH, as the seed\n"
    "paper's Table 1 does: mesh -> sphere-mesh from area-uniform samples of MESH plus its\n"
    "vertices, sphere-mesh -> mesh from area-uniform samples of MODEL's boundary, each distance\n"
    "exact; max (Hausdorff), mean and RMS, in percent of MESH's bounding-box diagonal.\n"
    "\n"
    "  --samples N   samples each way (default 100000)\n"
    "  --seed S      seed of the samples (default 1)\n"
    "  --json        one JSON object on stdout\n";

int run(const std::vector<std::string>& argv) {
  Args args(argv, {"--json"}, {"--samples", "--seed"});
  args.expectPositionals(2, 2, "spheremesh assess MESH MODEL");
  AssessmentSettings settings;
  if (auto s = args.count("--samples")) {
    if (*s == 0) throw UsageError("--samples must be at least 1");
    settings.meshSamples = settings.boundarySamples = static_cast<size_t>(*s);
  }
  if (auto s = args.count("--seed")) settings.seed = static_cast<uint64_t>(*s);
  settings.threads = 0;
  InputOptions inputOptions;
  inputOptions.prepare = false;  // measure the mesh exactly as given
  TriangleMesh mesh = readTriangleMesh(args.positionals()[0], inputOptions);
  SphereMesh model = readSphereMesh(args.positionals()[1]);
  if (model.empty()) throw Error(args.positionals()[1] + ": sphere-mesh has no spheres");
  AssessmentResult r = assess(mesh, model, settings);
  if (args.has("--json")) {
    std::printf("%s\n", assessmentJson(r).c_str());
    return 0;
  }
  std::printf("mesh        %s (%zu faces)\n", args.positionals()[0].c_str(), mesh.triangles.size());
  std::printf("sphere-mesh %s (%zu spheres)\n", args.positionals()[1].c_str(),
              model.spheres.size());
  printAssessment(r);
  return 0;
}

Register reg({"assess", "two-sided Hausdorff distance between a mesh and a sphere-mesh", kHelp,
              run});

}  // namespace
}  // namespace spheremesh::cli
