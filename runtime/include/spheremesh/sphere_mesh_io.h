#pragma once
/// @file sphere_mesh_io.h
/// Sphere-mesh files: the reference editor's `.sphere-mesh` text, PLY (ASCII and binary) and,
/// through gltf_io.h, glTF/GLB; plus reading and writing whole files with the format picked by
/// content and extension. See DESIGN.md, "Files".
///
/// Every reader throws spheremesh::Error with one line naming the file (the @p name argument),
/// the line (text formats) or byte offset (binary formats) and what was expected, e.g.
/// `bad.sphere-mesh:7: expected 4 numbers "x y z r", got 3`; counts are checked against the
/// bytes left before anything is allocated, and every parsed mesh passes validateOrThrow().

#include <string>
#include <string_view>

#include "spheremesh/sphere_mesh.h"
#include "spheremesh/triangle_mesh.h"

namespace spheremesh {

/// The file formats a sphere-mesh can be stored in.
enum class SphereMeshFormat {
  Text,       ///< `.sphere-mesh` (or `.sm`): the seed paper's reference editor text format.
  PlyAscii,   ///< `.ply`, format ascii 1.0.
  PlyBinary,  ///< `.ply`, format binary_little_endian 1.0 (big endian too, on read).
  Gltf,       ///< `.gltf`: glTF 2.0 JSON with embedded (data URI) buffers.
  Glb,        ///< `.glb`: binary glTF 2.0.
};

/// The format a path names by its extension (case-insensitive): .sphere-mesh and .sm give Text,
/// .ply gives PlyBinary (whether a PLY is written ASCII is WriteOptions::binaryPly's call),
/// .gltf Gltf, .glb Glb. Throws spheremesh::Error naming the path and its unknown extension.
SphereMeshFormat formatFromPath(const std::string& path);

/// Parses the `.sphere-mesh` text (DESIGN.md, "Files"). Tolerant of CRLF, extra blanks and blank
/// lines, and of the editor's older files without the Duration and `=` lines. When
/// @p durationSeconds is given it receives the Duration line's value (0 when absent). @p name
/// prefixes error messages.
SphereMesh parseSphereMeshText(std::string_view text, const std::string& name,
                               double* durationSeconds = nullptr);

/// Formats @p mesh as `.sphere-mesh` text exactly as the reference editor lays it out (20 `=`),
/// with every float written in its shortest form that reads back to the same float, so the
/// output is deterministic and round-trips bit for bit. @p durationSeconds fills the Duration
/// line (the time the build took; 0 when unknown).
std::string formatSphereMeshText(const SphereMesh& mesh, double durationSeconds = 0);

/// Parses a PLY sphere-mesh: element vertex with x, y, z and radius (or r), float or double,
/// other properties ignored; element face with a list of 2 (segment) or 3 (triangle) indices;
/// optionally element edge with vertex1, vertex2 (segments); other elements are skipped. ASCII,
/// binary_little_endian and binary_big_endian. A PLY without a radius property is a triangle
/// mesh, not a sphere-mesh, and gets an error that says so.
SphereMesh parseSphereMeshPly(std::string_view bytes, const std::string& name);

/// Formats @p mesh as PLY (binary little endian when @p binary, else ASCII): float x y z radius
/// per vertex, then one face list per triangle (3 indices) and per segment (2 indices).
std::string formatSphereMeshPly(const SphereMesh& mesh, bool binary);

/// Parses @p bytes in whichever format its content shows (GLB magic, `ply`, `Sphere Mesh`, a
/// JSON object for glTF), falling back on @p name's extension; @p name prefixes errors.
SphereMesh parseSphereMesh(std::string_view bytes, const std::string& name);

/// Options of writeSphereMesh().
struct WriteOptions {
  bool binaryPly = true;                     ///< For .ply: binary little endian (else ASCII).
  double durationSeconds = 0;                ///< For .sphere-mesh: the Duration line, in seconds.
  const TriangleMesh* renderMesh = nullptr;  ///< For glTF/GLB: a render mesh stored beside it.
};

/// Formats @p mesh in @p format (PlyAscii/PlyBinary as named, WriteOptions::binaryPly ignored).
std::string formatSphereMesh(const SphereMesh& mesh, SphereMeshFormat format,
                             const WriteOptions& options = {});

/// Reads the sphere-mesh file at @p path (format by content, then extension) and validates it;
/// throws spheremesh::Error whose message starts with @p path.
SphereMesh readSphereMesh(const std::string& path);

/// Validates @p mesh and writes it to @p path in the format its extension names, atomically:
/// on any failure @p path is left as it was (an existing file survives) and spheremesh::Error
/// names the problem.
void writeSphereMesh(const SphereMesh& mesh, const std::string& path,
                     const WriteOptions& options = {});

}  // namespace spheremesh
