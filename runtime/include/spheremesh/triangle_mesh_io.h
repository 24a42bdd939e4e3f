#pragma once
/// @file triangle_mesh_io.h
/// Triangle-mesh readers the runtime owns: OBJ, OFF, PLY and STL here, glTF/GLB in gltf_io.h.
/// All of them are fuzzed: malformed input throws spheremesh::Error naming the file and the line
/// (or byte offset), counts are checked against the bytes left before anything is allocated, and
/// what they return passes validateOrThrow(). The builder reads every mesh through them.

#include <string>
#include <string_view>

#include "spheremesh/triangle_mesh.h"

namespace spheremesh {

/// Parses a PLY triangle mesh (ASCII, binary little or big endian): vertex x, y, z (other
/// properties ignored), faces of 3 or more indices fanned into triangles (orientation kept).
/// Throws spheremesh::Error naming @p name and the line or byte offset; counts are checked
/// against the bytes left before anything is allocated; the result passes validateOrThrow().
TriangleMesh parseTriangleMeshPly(std::string_view bytes, const std::string& name);

/// Parses a Wavefront OBJ mesh: "v x y z [w]" and "f" with i, i/j, i//k or i/j/k references
/// (negative ones relative to the last vertex), polygons fanned; other statements are ignored.
/// Throws spheremesh::Error "name:LINE: ..." on a bad number, NaN, an index of 0 or out of range,
/// or a face of fewer than 3 vertices; "no faces" when there are none.
TriangleMesh parseTriangleMeshObj(std::string_view bytes, const std::string& name);

/// Parses an OFF mesh (Princeton shape benchmark / Geomview: optional [ST][C][N][n]OFF header,
/// "nv nf ne", vertices with extra columns ignored, faces "n i0 .. i(n-1) [colour]" fanned),
/// ASCII or "OFF BINARY". Throws spheremesh::Error naming @p name and the line or byte offset.
TriangleMesh parseTriangleMeshOff(std::string_view bytes, const std::string& name);

/// Parses an STL mesh, binary (80-byte header, uint32 count, 50 bytes a triangle; the size must
/// match exactly) or ASCII ("solid ... endsolid"); exactly equal corners are welded into shared
/// vertices in order of first occurrence. Throws spheremesh::Error naming @p name.
TriangleMesh parseTriangleMeshStl(std::string_view bytes, const std::string& name);

/// Parses @p bytes as the triangle-mesh format that @p name's extension names (obj, off, ply,
/// stl, gltf, glb; case-insensitive); throws spheremesh::Error for any other extension.
TriangleMesh parseTriangleMesh(std::string_view bytes, const std::string& name);

}  // namespace spheremesh
