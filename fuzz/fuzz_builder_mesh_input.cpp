// libFuzzer target: the triangle-mesh readers (OBJ, OFF, PLY, STL through OpenMesh) and the
// mesh preparation. OpenMesh reads files, so each input is written to a scratch file whose
// extension the first byte picks; the reader must throw spheremesh::Error or give a mesh that
// passes validation.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "spheremesh/error.h"
#include "spheremesh/mesh_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const char* kExtensions[] = {"obj", "off", "ply", "stl"};
  const std::string path = "/tmp/spheremesh-fuzz-" + std::to_string(::getpid()) + "." +
                           kExtensions[data[0] % 4];
  if (FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(data + 1, 1, size - 1, f);
    std::fclose(f);
  } else {
    return 0;
  }
  try {
    spheremesh::TriangleMesh mesh = spheremesh::readTriangleMesh(path);
    spheremesh::validateOrThrow(mesh, "fuzz");  // what the reader returns must be valid
  } catch (const spheremesh::Error&) {
  }
  std::remove(path.c_str());
  return 0;
}
