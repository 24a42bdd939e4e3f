// Links the installed runtime, builds a sphere-mesh, validates and round-trips it through text.
#include <cstdio>

#include <spheremesh/sphere_mesh.h>
#include <spheremesh/sphere_mesh_io.h>

int main() {
  spheremesh::SphereMesh m;
  m.spheres = {{{0, 0, 0}, 1.0f}, {{2, 0, 0}, 0.5f}};
  m.segments = {{0, 1}};
  if (spheremesh::validate(m)) return 1;
  spheremesh::SphereMesh back =
      spheremesh::parseSphereMeshText(spheremesh::formatSphereMeshText(m), "memory");
  if (back.spheres.size() != 2 || back.segments.size() != 1) return 1;
  std::printf("consumer: ok (%zu spheres)\n", back.spheres.size());
  return 0;
}
