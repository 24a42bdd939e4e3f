// spheremesh convert: any sphere-mesh format to any other, chosen by the file extensions.
#include <cstdio>

#include "cli.h"
#include "spheremesh/mesh_input.h"
#include "spheremesh/sphere_mesh.h"
#include "spheremesh/sphere_mesh_io.h"

namespace spheremesh::cli {
namespace {

const char* kHelp =
    "usage: spheremesh convert INPUT OUTPUT [--ascii] [--canonical] [--mesh RENDER]\n"
    "\n"
    "Converts a sphere-mesh between formats, chosen by extension:\n"
    "  .sphere-mesh  text, as the seed paper's reference editor writes it\n"
    "  .ply          vertices with a radius, faces of 2 (segment) or 3 (triangle) indices\n"
    "  .gltf / .glb  glTF 2.0: the sphere-mesh in the EXT_sphere_mesh node extension, plus a\n"
    "                KHR_implicit_shapes tapered capsule per segment\n"
    "\n"
    "  --ascii       write PLY as ASCII (default: binary little-endian)\n"
    "  --canonical   drop redundant elements (duplicates, segments that are triangle sides)\n"
    "  --mesh RENDER for .gltf/.glb: store this triangle mesh as the render mesh\n"
    "\n"
    "The output is written to a temporary file and renamed, so an existing OUTPUT is never\n"
    "left half-written.\n";

int run(const std::vector<std::string>& argv) {
  Args args(argv, {"--ascii", "--canonical"}, {"--mesh"});
  args.expectPositionals(2, 2, "spheremesh convert INPUT OUTPUT");
  const std::string& in = args.positionals()[0];
  const std::string& out = args.positionals()[1];
  formatFromPath(out);  // an unknown output extension fails before any reading
  SphereMesh mesh = readSphereMesh(in);
  if (args.has("--canonical")) mesh = canonicalize(mesh);
  WriteOptions options;
  options.binaryPly = !args.has("--ascii");
  TriangleMesh render;
  if (auto path = args.value("--mesh")) {
    SphereMeshFormat f = formatFromPath(out);
    if (f != SphereMeshFormat::Gltf && f != SphereMeshFormat::Glb)
      throw UsageError("--mesh needs a .gltf or .glb output");
    InputOptions in;
    in.prepare = false;
    render = readTriangleMesh(*path, in);
    options.renderMesh = &render;
  }
  writeSphereMesh(mesh, out, options);
  Counts c = countElements(mesh);
  std::printf("wrote %s: %zu spheres, %zu segments, %zu triangles\n", out.c_str(), c.spheres,
              c.segments, c.triangles);
  return 0;
}

Register reg({"convert", "convert a sphere-mesh between .sphere-mesh, .ply, .gltf and .glb", kHelp,
              run});

}  // namespace
}  // namespace spheremesh::cli
