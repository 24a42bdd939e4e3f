#pragma once
/// @file triangle_mesh_io.h
/// Triangle-mesh readers the runtime owns: PLY here (the same fuzzed parser as the sphere-mesh
/// PLY reader), glTF/GLB in gltf_io.h. The builder reads OBJ, OFF and STL through OpenMesh.

#include <string>
#include <string_view>

#include "spheremesh/triangle_mesh.h"

namespace spheremesh {

/// Parses a PLY triangle mesh (ASCII, binary little or big endian): vertex x, y, z (other
/// properties ignored), faces of 3 or more indices fanned into triangles (orientation kept).
/// Throws spheremesh::Error naming @p name and the line or byte offset; counts are checked
/// against the bytes left before anything is allocated; the result passes validateOrThrow().
TriangleMesh parseTriangleMeshPly(std::string_view bytes, const std::string& name);

}  // namespace spheremesh
