// libFuzzer target: the triangle-mesh readers the builder uses (OBJ, OFF, PLY, STL, all ours
// now: triangle_mesh_io.h) and the mesh preparation after them. The readers take bytes, so no
// scratch file is written (faster fuzzing); the first byte picks the extension. A reader must
// throw spheremesh::Error or give a mesh that passes validation, and neither may hang.
#include <cstdint>
#include <string>
#include <string_view>

#include "spheremesh/error.h"
#include "spheremesh/mesh_input.h"
#include "spheremesh/triangle_mesh_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const std::string kNames[] = {"fuzz.obj", "fuzz.off", "fuzz.ply", "fuzz.stl"};
  const std::string_view bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    spheremesh::TriangleMesh mesh = spheremesh::parseTriangleMesh(bytes, kNames[data[0] % 4]);
    spheremesh::validateOrThrow(mesh, "fuzz");  // what the reader returns must be valid
    spheremesh::prepareMesh(mesh);
  } catch (const spheremesh::Error&) {
  }
  return 0;
}
