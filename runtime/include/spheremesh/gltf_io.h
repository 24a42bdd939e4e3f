#pragma once
/// @file gltf_io.h
/// glTF 2.0 / GLB for sphere-meshes (our vendor extension EXT_sphere_mesh, with one
/// KHR_implicit_shapes capsule per segment for engines that know only that) and triangle-mesh
/// input for the builder. tinygltf stays behind this header: only gltf_io.cpp includes it.
///
/// Layout written: node 0 "sphere-mesh" carries extension EXT_sphere_mesh
/// `{"spheres": a, "triangles": b, "segments": c}` where a is an accessor of VEC4 float
/// (x, y, z, r) and b, c are accessors of SCALAR unsigned int (3 resp. 2 per element; omitted
/// when there are none). Its children are one node per segment, placed at the segment's middle
/// and turned so local +Y runs from sphere a to sphere b, referencing a KHR_implicit_shapes
/// `capsule` (height = centre distance, radiusBottom = sphere a, radiusTop = sphere b) through
/// KHR_physics_rigid_bodies `collider.geometry.shape`. A render mesh, when given, is node 1.

#include <string>
#include <string_view>

#include "spheremesh/sphere_mesh.h"
#include "spheremesh/triangle_mesh.h"

namespace spheremesh {

/// Name of our vendor extension that stores a whole sphere-mesh on a node (not registered with
/// Khronos; KHR_implicit_shapes has no wedge, so the triangles need a home of their own).
inline constexpr const char* kSphereMeshGltfExtension = "EXT_sphere_mesh";

/// Formats @p mesh as glTF (@p binary false: JSON with a base64 data URI buffer) or GLB; when
/// @p renderMesh is not null it is stored as a normal glTF mesh (positions and indices).
std::string formatSphereMeshGltf(const SphereMesh& mesh, const TriangleMesh* renderMesh,
                                 bool binary);

/// Reads the sphere-mesh of the first node (in node order) that carries EXT_sphere_mesh, in that
/// node's local frame, exactly as written. @p bytes is GLB (by its magic) or glTF JSON; external
/// buffer URIs are resolved next to @p name, which also prefixes errors.
SphereMesh parseSphereMeshGltf(std::string_view bytes, const std::string& name);

/// Reads every mesh primitive of mode TRIANGLES of every node of the default scene (or of all
/// root nodes when there is no scene), with node transforms applied (winding flipped under a
/// mirroring transform), indexed or not, into one triangle mesh. Throws spheremesh::Error on
/// malformed input or when there are no triangles.
TriangleMesh parseTriangleMeshGltf(std::string_view bytes, const std::string& name);

}  // namespace spheremesh
