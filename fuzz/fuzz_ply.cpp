// libFuzzer target: the PLY sphere-mesh reader (ASCII and binary).
#include <cstdint>
#include <string_view>

#include "fuzz_common.h"
#include "spheremesh/error.h"
#include "spheremesh/sphere_mesh_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    spheremesh::SphereMesh m = spheremesh::parseSphereMeshPly(bytes, "fuzz.ply");
    spheremesh::fuzz::checkRoundTrip(m, spheremesh::SphereMeshFormat::PlyBinary);
  } catch (const spheremesh::Error&) {
  }
  return 0;
}
