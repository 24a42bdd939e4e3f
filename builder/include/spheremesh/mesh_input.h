#pragma once
/// @file mesh_input.h
/// Reading a triangle mesh from a file (OBJ, OFF, PLY, STL, glTF/GLB through the runtime's
/// fuzzed parsers in triangle_mesh_io.h) and preparing it for the builder: welding, dropping
/// degenerate faces, optional pre-decimation (OpenMesh's decimater). No OpenMesh type appears
/// here.

#include <cstddef>
#include <string>

#include "spheremesh/triangle_mesh.h"

namespace spheremesh {

/// How prepareMesh() cleans a mesh. Open, non-manifold and multi-part meshes are accepted.
struct PrepareOptions {
  /// Vertices closer than this fraction of the bounding-box diagonal are welded into one;
  /// 0 welds exact duplicates only.
  double weldTolerance = 1e-7;
  /// Drop faces that repeat a vertex (after welding) or have zero area.
  bool dropDegenerateFaces = true;
  /// Drop vertices no face uses (and renumber), so every sphere of a build stems from a face.
  bool dropUnusedVertices = true;
  /// When the mesh is closed and its signed volume is negative, flip every face so normals
  /// point outward (the SQEM assumes outward normals).
  bool orientOutward = true;
  /// When > 0 and the mesh has more faces, decimate to about this many faces with OpenMesh's
  /// Decimater and quadric module (as the seed paper prepared its inputs). Needs a manifold
  /// mesh: faces OpenMesh rejects are kept apart, and on failure the mesh stays undecimated
  /// (PrepareReport::note says why).
  size_t predecimateFaces = 0;
};

/// What prepareMesh() did.
struct PrepareReport {
  size_t verticesIn = 0;       ///< Vertices before preparation.
  size_t facesIn = 0;          ///< Faces before preparation.
  size_t verticesOut = 0;      ///< Vertices after preparation.
  size_t facesOut = 0;         ///< Faces after preparation.
  size_t weldedVertices = 0;   ///< Vertices merged into another by welding.
  size_t degenerateFaces = 0;  ///< Faces dropped as degenerate (repeated vertex, zero area).
  bool flipped = false;        ///< Faces were flipped to point outward.
  bool decimated = false;      ///< Pre-decimation ran and reduced the face count.
  std::string note;            ///< Anything worth telling the user (e.g. why decimation failed).
};

/// Welds duplicate vertices, drops degenerate faces and unused vertices, orients a closed mesh
/// outward and optionally pre-decimates (see PrepareOptions). Deterministic. Throws
/// spheremesh::Error when @p mesh has a non-finite coordinate or an index out of range; a mesh
/// left with no faces is returned as such (the caller decides whether that is an error).
TriangleMesh prepareMesh(const TriangleMesh& mesh, const PrepareOptions& options = {},
                         PrepareReport* report = nullptr);

/// Options for readTriangleMesh().
struct InputOptions {
  bool prepare = true;         ///< Run prepareMesh() on what was read.
  PrepareOptions preparation;  ///< How to prepare.
};

/// Reads a triangle mesh from @p path: OBJ, OFF, PLY, STL (OpenMesh; polygons are
/// triangulated) or glTF/GLB (when the runtime's glTF reader is present), chosen by the
/// extension. Throws spheremesh::Error naming the file for a missing or unreadable file, an
/// unknown extension, a malformed file, non-finite coordinates or a mesh with no faces (also
/// after preparation).
TriangleMesh readTriangleMesh(const std::string& path, const InputOptions& options = {},
                              PrepareReport* report = nullptr);

}  // namespace spheremesh
