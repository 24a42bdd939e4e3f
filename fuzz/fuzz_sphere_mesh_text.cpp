// libFuzzer target: the `.sphere-mesh` text reader must throw spheremesh::Error or return a valid
// mesh that formats and reads back identically; never crash, leak or allocate without bound.
#include <cstdint>
#include <string_view>

#include "fuzz_common.h"
#include "spheremesh/error.h"
#include "spheremesh/sphere_mesh_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    spheremesh::SphereMesh m = spheremesh::parseSphereMeshText(text, "fuzz");
    spheremesh::fuzz::checkRoundTrip(m, spheremesh::SphereMeshFormat::Text);
  } catch (const spheremesh::Error&) {
  }
  return 0;
}
