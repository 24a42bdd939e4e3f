// libFuzzer target: the glTF/GLB readers (sphere-mesh extension and triangle meshes).
#include <cstdint>
#include <string_view>

#include "fuzz_common.h"
#include "spheremesh/error.h"
#include "spheremesh/gltf_io.h"
#include "spheremesh/sphere_mesh_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    spheremesh::SphereMesh m = spheremesh::parseSphereMeshGltf(bytes, "fuzz.glb");
    spheremesh::fuzz::checkRoundTrip(m, spheremesh::SphereMeshFormat::Glb);
  } catch (const spheremesh::Error&) {
  }
  try {
    spheremesh::parseTriangleMeshGltf(bytes, "fuzz.glb");
  } catch (const spheremesh::Error&) {
  }
  return 0;
}
