// glTF 2.0 / GLB through tinygltf: sphere-meshes in our vendor extension EXT_sphere_mesh (plus a
// KHR_implicit_shapes capsule per segment), and triangle-mesh input for the builder.
//
// The only file of the runtime that includes tiny_gltf.h. Debian's libtinygltf-dev ships the
// implementation compiled into libtinygltf.so (with stb_image and the file-system callbacks),
// so TINYGLTF_IMPLEMENTATION is not defined here and no other TINYGLTF_* switch is needed: the
// header's declarations match the library as built. Two of its defaults are replaced anyway:
// images are never decoded (collision geometry needs none, and stb_image on untrusted input is
// attack surface we do not need), and file paths are not passed through wordexp(), which is
// what tinygltf's ExpandFilePath does on POSIX.
//
// KHR_implicit_shapes (Khronos, release candidate): document-level `shapes`, each
// `{"type": "capsule", "capsule": {"height", "radiusTop", "radiusBottom"}}`, a capsule centred at
// the origin along local Y, height being the distance between the two capping spheres' centres,
// radiusTop the sphere at +height/2. Nodes reference a shape through KHR_physics_rigid_bodies
// `{"collider": {"geometry": {"shape": index}}}`.

#include "spheremesh/gltf_io.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <sstream>
#include <vector>

#include <tiny_gltf.h>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>
#include <glm/matrix.hpp>

#include "spheremesh/error.h"
#include "spheremesh/file_util.h"

namespace spheremesh {
namespace {

constexpr const char* kImplicitShapes = "KHR_implicit_shapes";
constexpr const char* kRigidBodies = "KHR_physics_rigid_bodies";

// Bounds the triangle mesh a small file can expand to: nodes may instance one mesh many times,
// so output size is not bounded by file size alone.
constexpr size_t kMaxTriangleMeshElements = size_t(1) << 26;

// ---- tinygltf callbacks ---------------------------------------------------------------------

bool ignoreImage(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                 const unsigned char*, int, void*) {
  return true;
}

bool fileExists(const std::string& path, void*) {
  std::error_code ec;
  return std::filesystem::is_regular_file(path, ec);
}

std::string expandFilePath(const std::string& path, void*) {
  return path;
}

bool readWholeFile(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                   void*) {
  try {
    std::string data = readFile(path, size_t(1) << 31);
    out->assign(data.begin(), data.end());
    return true;
  } catch (const Error& e) {
    if (err) *err += e.what();
    return false;
  }
}

bool refuseWrite(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err += "writing files through tinygltf is disabled";
  return false;
}

tinygltf::TinyGLTF makeLoader() {
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(&ignoreImage, nullptr);
  loader.SetFsCallbacks({&fileExists, &expandFilePath, &readWholeFile, &refuseWrite, nullptr});
  return loader;
}

// tinygltf reports several problems on several lines; an Error is one line.
std::string oneLine(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ';';
  return s;
}

uint32_t loadU32(const unsigned char* p) {
  uint32_t v;
  std::memcpy(&v, p, 4);
  if constexpr (std::endian::native == std::endian::big) v = __builtin_bswap32(v);
  return v;
}

// Checks the GLB header and chunk table so a garbled or truncated GLB gets a message with the
// offending byte, before tinygltf looks at it; returns the length the header declares.
size_t checkGlb(std::string_view bytes, const std::string& name) {
  auto fail = [&](size_t at, const std::string& what) {
    throw Error(name + ": byte " + std::to_string(at) + ": " + what);
  };
  const auto* b = reinterpret_cast<const unsigned char*>(bytes.data());
  if (bytes.size() < 20) fail(bytes.size(), "truncated GLB, a GLB header needs 20 bytes");
  if (uint32_t version = loadU32(b + 4); version != 2)
    fail(4, "GLB version " + std::to_string(version) + ", expected 2");
  const uint64_t length = loadU32(b + 8);
  if (length > bytes.size())
    fail(8, "GLB header declares " + std::to_string(length) + " bytes, the file has " +
                std::to_string(bytes.size()) + " (truncated?)");
  const uint64_t jsonLength = loadU32(b + 12);
  if (loadU32(b + 16) != 0x4E4F534Au) fail(16, "first GLB chunk is not JSON");
  if (jsonLength == 0 || 20 + jsonLength > length)
    fail(12, "GLB JSON chunk of " + std::to_string(jsonLength) + " bytes does not fit in " +
                 std::to_string(length) + " bytes");
  const uint64_t binAt = 20 + ((jsonLength + 3) & ~uint64_t(3));
  if (binAt + 8 <= length) {
    const uint64_t binLength = loadU32(b + binAt);
    if (loadU32(b + binAt + 4) != 0x004E4942u) fail(binAt + 4, "second GLB chunk is not BIN");
    if (binAt + 8 + binLength > length)
      fail(binAt, "GLB BIN chunk of " + std::to_string(binLength) + " bytes runs past the end");
  }
  return static_cast<size_t>(length);
}

tinygltf::Model loadModel(std::string_view bytes, const std::string& name) {
  if (bytes.empty()) throw Error(name + ": empty file, expected glTF or GLB");
  if (bytes.size() >= std::numeric_limits<unsigned int>::max())
    throw Error(name + ": glTF file larger than 4 GiB");
  const bool glb = bytes.substr(0, 4) == "glTF";
  size_t size = glb ? checkGlb(bytes, name) : bytes.size();
  const std::string baseDir = std::filesystem::path(name).parent_path().string();
  tinygltf::Model model;
  tinygltf::TinyGLTF loader = makeLoader();
  std::string err, warn;
  bool ok = false;
  try {
    ok = glb ? loader.LoadBinaryFromMemory(&model, &err, &warn,
                                           reinterpret_cast<const unsigned char*>(bytes.data()),
                                           static_cast<unsigned int>(size), baseDir)
             : loader.LoadASCIIFromString(&model, &err, &warn, bytes.data(),
                                          static_cast<unsigned int>(size), baseDir);
  } catch (const std::exception& e) {
    throw Error(name + ": invalid glTF: " + oneLine(e.what()));
  }
  if (!ok) throw Error(name + ": invalid glTF: " + (err.empty() ? "unknown error" : oneLine(err)));
  return model;
}

// ---- accessors ------------------------------------------------------------------------------

// A bounds-checked view of an accessor's elements inside its buffer.
struct AccessorView {
  const unsigned char* base = nullptr;
  size_t stride = 0;
  size_t count = 0;
  int componentType = 0;
  int components = 0;

  // Component @p c of element @p i, as a double (glTF data is little endian).
  double get(size_t i, int c) const {
    const unsigned char* p = base + i * stride;
    switch (componentType) {
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
        return p[c];
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
        return p[2 * c] | (p[2 * c + 1] << 8);
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        return loadU32(p + 4 * c);
      case TINYGLTF_COMPONENT_TYPE_FLOAT:
        return std::bit_cast<float>(loadU32(p + 4 * c));
    }
    return 0;
  }
};

const char* typeName(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return "SCALAR";
    case TINYGLTF_TYPE_VEC2:
      return "VEC2";
    case TINYGLTF_TYPE_VEC3:
      return "VEC3";
    case TINYGLTF_TYPE_VEC4:
      return "VEC4";
  }
  return "a matrix or unknown type";
}

// Returns the view of accessor @p index after checking that it has @p type, one of the
// component types in @p allowed, and lies wholly inside its buffer view and buffer; @p what
// names its use in messages. Nothing is allocated from its count.
AccessorView viewAccessor(const tinygltf::Model& m, int index, int type,
                          std::initializer_list<int> allowed, const std::string& what,
                          const std::string& name) {
  auto fail = [&](const std::string& why) { throw Error(name + ": " + what + ": " + why); };
  if (index < 0 || size_t(index) >= m.accessors.size())
    fail("accessor " + std::to_string(index) + " out of range (" +
         std::to_string(m.accessors.size()) + " accessors)");
  const tinygltf::Accessor& a = m.accessors[size_t(index)];
  const std::string self = "accessor " + std::to_string(index);
  if (a.sparse.isSparse) fail(self + " is sparse, which is not supported");
  if (a.type != type) fail(self + " has type " + typeName(a.type) + ", expected " + typeName(type));
  bool okComponent = false;
  for (int c : allowed) okComponent |= a.componentType == c;
  if (!okComponent)
    fail(self + " has unsupported component type " + std::to_string(a.componentType));
  AccessorView v;
  v.componentType = a.componentType;
  v.components = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a.type));
  v.count = a.count;
  if (a.count == 0) return v;
  if (a.bufferView < 0 || size_t(a.bufferView) >= m.bufferViews.size())
    fail(self + " has no valid buffer view");
  const tinygltf::BufferView& bv = m.bufferViews[size_t(a.bufferView)];
  if (bv.buffer < 0 || size_t(bv.buffer) >= m.buffers.size())
    fail("buffer view " + std::to_string(a.bufferView) + " has no valid buffer");
  const std::vector<unsigned char>& data = m.buffers[size_t(bv.buffer)].data;
  if (bv.byteOffset > data.size() || bv.byteLength > data.size() - bv.byteOffset)
    fail("buffer view " + std::to_string(a.bufferView) + " runs past the end of its buffer (" +
         std::to_string(data.size()) + " bytes)");
  const size_t elementSize =
      size_t(tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(a.componentType))) *
      size_t(v.components);
  v.stride = bv.byteStride ? bv.byteStride : elementSize;
  if (v.stride < elementSize) fail("buffer view stride smaller than an element");
  if (a.byteOffset > bv.byteLength || elementSize > bv.byteLength - a.byteOffset ||
      (a.count - 1) > (bv.byteLength - a.byteOffset - elementSize) / v.stride)
    fail(self + " claims " + std::to_string(a.count) + " elements, more than its buffer view of " +
         std::to_string(bv.byteLength) + " bytes holds");
  v.base = data.data() + bv.byteOffset + a.byteOffset;
  return v;
}

// ---- writing --------------------------------------------------------------------------------

// Collects the binary data and accessors of the model being written.
class ModelBuilder {
 public:
  explicit ModelBuilder(tinygltf::Model& model) : model_(model) {}

  template <class T>
  int addAccessor(const std::vector<T>& items, int componentType, int type, size_t count,
                  int target, const std::vector<double>& min = {},
                  const std::vector<double>& max = {}) {
    std::vector<unsigned char>& data = buffer_.data;
    while (data.size() % 4) data.push_back(0);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = data.size();
    view.byteLength = items.size() * sizeof(T);
    view.target = target;
    const auto* p = reinterpret_cast<const unsigned char*>(items.data());
    data.insert(data.end(), p, p + view.byteLength);
    model_.bufferViews.push_back(view);
    tinygltf::Accessor a;
    a.bufferView = static_cast<int>(model_.bufferViews.size() - 1);
    a.byteOffset = 0;
    a.componentType = componentType;
    a.type = type;
    a.count = count;
    a.minValues = min;
    a.maxValues = max;
    model_.accessors.push_back(a);
    return static_cast<int>(model_.accessors.size() - 1);
  }

  void finish() {
    if (!buffer_.data.empty()) model_.buffers.push_back(std::move(buffer_));
  }

 private:
  tinygltf::Model& model_;
  tinygltf::Buffer buffer_;
};

// The host is little endian on every platform we build for; glTF buffers are little endian.
static_assert(std::endian::native == std::endian::little,
              "gltf_io.cpp writes buffers in host byte order");

tinygltf::Value intValue(size_t v) {
  return tinygltf::Value(static_cast<int>(v));
}

// A node placing a capsule between the segment's spheres: local +Y from sphere a (bottom) to
// sphere b (top). Returns false for a segment no KHR_implicit_shapes shape can describe.
bool capsuleFor(const Sphere& a, const Sphere& b, tinygltf::Node& node, tinygltf::Value& shape) {
  const glm::dvec3 ca(a.center), cb(b.center);
  const glm::dvec3 d = cb - ca;
  const double height = glm::length(d);
  tinygltf::Value::Object params;
  tinygltf::Value::Object s;
  const glm::dvec3 mid = 0.5 * (ca + cb);
  node.translation = {mid.x, mid.y, mid.z};
  if (height > 0 && (a.radius > 0 || b.radius > 0)) {
    const glm::dvec3 u = d / height;
    // Shortest-arc rotation taking +Y to u; half-turn about X when u is -Y.
    glm::dquat q = u.y < -1.0 + 1e-12
                       ? glm::dquat(0.0, 1.0, 0.0, 0.0)
                       : glm::normalize(glm::dquat(1.0 + u.y, glm::cross(glm::dvec3(0, 1, 0), u)));
    node.rotation = {q.x, q.y, q.z, q.w};
    params["height"] = tinygltf::Value(height);
    params["radiusBottom"] = tinygltf::Value(double(a.radius));
    params["radiusTop"] = tinygltf::Value(double(b.radius));
    s["type"] = tinygltf::Value(std::string("capsule"));
    s["capsule"] = tinygltf::Value(std::move(params));
  } else if (height == 0 && std::max(a.radius, b.radius) > 0) {
    // Coincident centres: the hull is the larger sphere.
    params["radius"] = tinygltf::Value(double(std::max(a.radius, b.radius)));
    s["type"] = tinygltf::Value(std::string("sphere"));
    s["sphere"] = tinygltf::Value(std::move(params));
  } else {
    return false;  // a bare line segment: no radius, prohibited as a degenerate shape
  }
  shape = tinygltf::Value(std::move(s));
  return true;
}

// ---- reading the sphere-mesh ----------------------------------------------------------------

int indexMember(const tinygltf::Value& ext, const char* key, const std::string& where) {
  if (!ext.Has(key)) return -1;
  const tinygltf::Value& v = ext.Get(key);
  if (!v.IsNumber() || v.GetNumberAsDouble() < 0 ||
      v.GetNumberAsDouble() != std::floor(v.GetNumberAsDouble()) ||
      v.GetNumberAsDouble() > double(std::numeric_limits<int>::max()))
    throw Error(where + ": \"" + key + "\" must be an accessor index");
  return v.GetNumberAsInt();
}

void readIndices(const tinygltf::Model& model, int accessor, size_t arity, const char* what,
                 size_t numSpheres, const std::string& where, std::vector<uint32_t>& out) {
  if (accessor < 0) return;
  AccessorView v =
      viewAccessor(model, accessor, TINYGLTF_TYPE_SCALAR,
                   {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                    TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT},
                   what, where);
  if (v.count % arity)
    throw Error(where + ": " + what + " accessor holds " + std::to_string(v.count) +
                " indices, not a multiple of " + std::to_string(arity));
  out.resize(v.count);
  for (size_t i = 0; i < v.count; ++i) {
    const double index = v.get(i, 0);
    if (index >= double(numSpheres))
      throw Error(where + ": " + what + " " + std::to_string(i / arity) + ": index " +
                  std::to_string(static_cast<uint64_t>(index)) + " out of range (" +
                  std::to_string(numSpheres) + " spheres)");
    out[i] = static_cast<uint32_t>(index);
  }
}

// ---- reading triangle meshes ----------------------------------------------------------------

glm::dmat4 localMatrix(const tinygltf::Node& node, size_t index, const std::string& name) {
  auto fail = [&](const char* what) {
    throw Error(name + ": node " + std::to_string(index) + ": " + what);
  };
  if (!node.matrix.empty()) {
    if (node.matrix.size() != 16) fail("matrix must have 16 numbers");
    glm::dmat4 m(1.0);
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) m[c][r] = node.matrix[size_t(c * 4 + r)];
    return m;
  }
  glm::dmat4 m(1.0);
  if (!node.translation.empty()) {
    if (node.translation.size() != 3) fail("translation must have 3 numbers");
    m[3] = glm::dvec4(node.translation[0], node.translation[1], node.translation[2], 1.0);
  }
  if (!node.rotation.empty()) {
    if (node.rotation.size() != 4) fail("rotation must have 4 numbers");
    glm::dquat q(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
    m = m * glm::mat4_cast(q);
  }
  if (!node.scale.empty()) {
    if (node.scale.size() != 3) fail("scale must have 3 numbers");
    m = m * glm::dmat4(glm::dvec4(node.scale[0], 0, 0, 0), glm::dvec4(0, node.scale[1], 0, 0),
                       glm::dvec4(0, 0, node.scale[2], 0), glm::dvec4(0, 0, 0, 1));
  }
  return m;
}

void appendPrimitive(const tinygltf::Model& model, const tinygltf::Primitive& prim,
                     const glm::dmat4& world, const std::string& where, TriangleMesh& out) {
  auto position = prim.attributes.find("POSITION");
  if (position == prim.attributes.end())
    throw Error(where + ": triangle primitive has no POSITION");
  AccessorView pos = viewAccessor(model, position->second, TINYGLTF_TYPE_VEC3,
                                  {TINYGLTF_COMPONENT_TYPE_FLOAT}, "POSITION", where);
  AccessorView idx;
  const bool indexed = prim.indices >= 0;
  if (indexed)
    idx =
        viewAccessor(model, prim.indices, TINYGLTF_TYPE_SCALAR,
                     {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                      TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT},
                     "indices", where);
  const size_t corners = indexed ? idx.count : pos.count;
  if (corners % 3)
    throw Error(where + ": " + std::to_string(corners) + " triangle corners, not a multiple of 3");
  if (out.positions.size() + pos.count > kMaxTriangleMeshElements ||
      out.triangles.size() + corners / 3 > kMaxTriangleMeshElements)
    throw Error(where + ": the scene expands to more than " +
                std::to_string(kMaxTriangleMeshElements) + " vertices or triangles");
  const size_t first = out.positions.size();
  out.positions.reserve(first + pos.count);
  for (size_t i = 0; i < pos.count; ++i) {
    glm::dvec4 p = world * glm::dvec4(pos.get(i, 0), pos.get(i, 1), pos.get(i, 2), 1.0);
    out.positions.emplace_back(float(p.x), float(p.y), float(p.z));
  }
  // A mirroring transform turns counter-clockwise faces clockwise: swap two corners back.
  const bool flip = glm::determinant(glm::dmat3(world)) < 0;
  out.triangles.reserve(out.triangles.size() + corners / 3);
  for (size_t t = 0; t < corners / 3; ++t) {
    uint32_t v[3];
    for (int k = 0; k < 3; ++k) {
      const size_t c = 3 * t + size_t(k);
      const double i = indexed ? idx.get(c, 0) : double(c);
      if (i >= double(pos.count))
        throw Error(where + ": index " + std::to_string(static_cast<uint64_t>(i)) +
                    " out of range (" + std::to_string(pos.count) + " vertices)");
      v[k] = static_cast<uint32_t>(first + static_cast<size_t>(i));
    }
    out.triangles.emplace_back(v[0], flip ? v[2] : v[1], flip ? v[1] : v[2]);
  }
}

}  // namespace

std::string formatSphereMeshGltf(const SphereMesh& mesh, const TriangleMesh* renderMesh,
                                 bool binary) {
  validateOrThrow(mesh);
  if (renderMesh) validateOrThrow(*renderMesh, "render mesh");
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "spheremesh";
  ModelBuilder builder(model);

  tinygltf::Node root;
  root.name = "sphere-mesh";
  tinygltf::Value::Object ext;
  if (!mesh.spheres.empty()) {
    std::vector<float> spheres;
    spheres.reserve(mesh.spheres.size() * 4);
    for (const Sphere& s : mesh.spheres)
      spheres.insert(spheres.end(), {s.center.x, s.center.y, s.center.z, s.radius});
    ext["spheres"] = intValue(builder.addAccessor(spheres, TINYGLTF_COMPONENT_TYPE_FLOAT,
                                                  TINYGLTF_TYPE_VEC4, mesh.spheres.size(), 0));
  }
  if (!mesh.triangles.empty()) {
    std::vector<uint32_t> indices;
    indices.reserve(mesh.triangles.size() * 3);
    for (const Triangle& t : mesh.triangles) indices.insert(indices.end(), {t.a, t.b, t.c});
    ext["triangles"] = intValue(builder.addAccessor(indices, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT,
                                                    TINYGLTF_TYPE_SCALAR, indices.size(), 0));
  }
  if (!mesh.segments.empty()) {
    std::vector<uint32_t> indices;
    indices.reserve(mesh.segments.size() * 2);
    for (const Segment& s : mesh.segments) indices.insert(indices.end(), {s.a, s.b});
    ext["segments"] = intValue(builder.addAccessor(indices, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT,
                                                   TINYGLTF_TYPE_SCALAR, indices.size(), 0));
  }
  root.extensions[kSphereMeshGltfExtension] = tinygltf::Value(std::move(ext));
  model.nodes.push_back(root);
  model.extensionsUsed.push_back(kSphereMeshGltfExtension);

  tinygltf::Value::Array shapes;
  for (size_t i = 0; i < mesh.segments.size(); ++i) {
    const Segment& seg = mesh.segments[i];
    tinygltf::Node node;
    node.name = "segment " + std::to_string(i);
    tinygltf::Value shape;
    if (capsuleFor(mesh.spheres[seg.a], mesh.spheres[seg.b], node, shape)) {
      tinygltf::Value::Object geometry, collider, body;
      geometry["shape"] = intValue(shapes.size());
      collider["geometry"] = tinygltf::Value(std::move(geometry));
      body["collider"] = tinygltf::Value(std::move(collider));
      node.extensions[kRigidBodies] = tinygltf::Value(std::move(body));
      shapes.push_back(std::move(shape));
    }
    model.nodes[0].children.push_back(static_cast<int>(model.nodes.size()));
    model.nodes.push_back(std::move(node));
  }
  if (!shapes.empty()) {
    tinygltf::Value::Object doc;
    doc["shapes"] = tinygltf::Value(std::move(shapes));
    model.extensions[kImplicitShapes] = tinygltf::Value(std::move(doc));
    model.extensionsUsed.push_back(kImplicitShapes);
    model.extensionsUsed.push_back(kRigidBodies);
  }

  tinygltf::Scene scene;
  scene.nodes.push_back(0);
  if (renderMesh) {
    std::vector<float> positions;
    positions.reserve(renderMesh->positions.size() * 3);
    std::vector<double> lo(3, INFINITY), hi(3, -INFINITY);
    for (const glm::vec3& p : renderMesh->positions)
      for (int k = 0; k < 3; ++k) {
        positions.push_back(p[k]);
        lo[size_t(k)] = std::min(lo[size_t(k)], double(p[k]));
        hi[size_t(k)] = std::max(hi[size_t(k)], double(p[k]));
      }
    std::vector<uint32_t> indices;
    indices.reserve(renderMesh->triangles.size() * 3);
    for (const glm::uvec3& t : renderMesh->triangles)
      indices.insert(indices.end(), {t.x, t.y, t.z});
    tinygltf::Primitive prim;
    // POSITION needs min and max (glTF 2.0, 3.6.2.4).
    prim.attributes["POSITION"] =
        builder.addAccessor(positions, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3,
                            renderMesh->positions.size(), TINYGLTF_TARGET_ARRAY_BUFFER, lo, hi);
    prim.indices =
        builder.addAccessor(indices, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR,
                            indices.size(), TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    tinygltf::Mesh gm;
    gm.name = "render mesh";
    gm.primitives.push_back(prim);
    model.meshes.push_back(gm);
    tinygltf::Node node;
    node.name = "render mesh";
    node.mesh = 0;
    scene.nodes.push_back(static_cast<int>(model.nodes.size()));
    model.nodes.push_back(node);
  }
  model.scenes.push_back(scene);
  model.defaultScene = 0;
  builder.finish();

  std::ostringstream out;
  tinygltf::TinyGLTF writer = makeLoader();
  if (!writer.WriteGltfSceneToStream(&model, out, /*prettyPrint=*/!binary, binary))
    throw Error("formatSphereMeshGltf: tinygltf could not serialise the model");
  return std::move(out).str();
}

SphereMesh parseSphereMeshGltf(std::string_view bytes, const std::string& name) {
  tinygltf::Model model = loadModel(bytes, name);
  size_t nodeIndex = model.nodes.size();
  for (size_t i = 0; i < model.nodes.size(); ++i)
    if (model.nodes[i].extensions.count(kSphereMeshGltfExtension)) {
      nodeIndex = i;
      break;
    }
  if (nodeIndex == model.nodes.size())
    throw Error(name + ": no node carries the " + std::string(kSphereMeshGltfExtension) +
                " extension, so there is no sphere-mesh in this glTF");
  const std::string where =
      name + ": node " + std::to_string(nodeIndex) + " " + kSphereMeshGltfExtension;
  const tinygltf::Value& ext = model.nodes[nodeIndex].extensions.at(kSphereMeshGltfExtension);
  if (!ext.IsObject()) throw Error(where + ": expected a JSON object");

  SphereMesh mesh;
  if (int acc = indexMember(ext, "spheres", where); acc >= 0) {
    AccessorView v = viewAccessor(model, acc, TINYGLTF_TYPE_VEC4, {TINYGLTF_COMPONENT_TYPE_FLOAT},
                                  "spheres", where);
    mesh.spheres.resize(v.count);
    for (size_t i = 0; i < v.count; ++i) {
      Sphere& s = mesh.spheres[i];
      s.center = glm::vec3(float(v.get(i, 0)), float(v.get(i, 1)), float(v.get(i, 2)));
      s.radius = float(v.get(i, 3));
    }
  }
  std::vector<uint32_t> indices;
  readIndices(model, indexMember(ext, "triangles", where), 3, "triangles", mesh.spheres.size(),
              where, indices);
  mesh.triangles.reserve(indices.size() / 3);
  for (size_t i = 0; i + 2 < indices.size(); i += 3)
    mesh.triangles.push_back({indices[i], indices[i + 1], indices[i + 2]});
  indices.clear();
  readIndices(model, indexMember(ext, "segments", where), 2, "segments", mesh.spheres.size(), where,
              indices);
  mesh.segments.reserve(indices.size() / 2);
  for (size_t i = 0; i + 1 < indices.size(); i += 2)
    mesh.segments.push_back({indices[i], indices[i + 1]});
  validateOrThrow(mesh, name);
  return mesh;
}

TriangleMesh parseTriangleMeshGltf(std::string_view bytes, const std::string& name) {
  tinygltf::Model model = loadModel(bytes, name);
  for (const std::string& required : model.extensionsRequired)
    if (required == "KHR_draco_mesh_compression" || required == "EXT_meshopt_compression")
      throw Error(name + ": compressed geometry (" + required + ") is not supported");

  std::vector<int> roots;
  if (!model.scenes.empty()) {
    const size_t scene = model.defaultScene >= 0 && size_t(model.defaultScene) < model.scenes.size()
                             ? size_t(model.defaultScene)
                             : 0;
    roots = model.scenes[scene].nodes;
  } else {
    std::vector<char> isChild(model.nodes.size(), 0);
    for (const tinygltf::Node& n : model.nodes)
      for (int c : n.children)
        if (c >= 0 && size_t(c) < model.nodes.size()) isChild[size_t(c)] = 1;
    for (size_t i = 0; i < model.nodes.size(); ++i)
      if (!isChild[i]) roots.push_back(static_cast<int>(i));
  }

  TriangleMesh out;
  // glTF nodes form a forest: each node is reached once, which also stops cycles.
  std::vector<char> seen(model.nodes.size(), 0);
  std::vector<std::pair<int, glm::dmat4>> stack;
  for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.emplace_back(*it, glm::dmat4(1.0));
  while (!stack.empty()) {
    auto [index, parent] = stack.back();
    stack.pop_back();
    if (index < 0 || size_t(index) >= model.nodes.size())
      throw Error(name + ": node index " + std::to_string(index) + " out of range (" +
                  std::to_string(model.nodes.size()) + " nodes)");
    if (seen[size_t(index)])
      throw Error(name + ": node " + std::to_string(index) +
                  " is reached twice; the node hierarchy must be a forest");
    seen[size_t(index)] = 1;
    const tinygltf::Node& node = model.nodes[size_t(index)];
    const glm::dmat4 world = parent * localMatrix(node, size_t(index), name);
    if (node.mesh >= 0) {
      if (size_t(node.mesh) >= model.meshes.size())
        throw Error(name + ": node " + std::to_string(index) + ": mesh " +
                    std::to_string(node.mesh) + " out of range");
      const tinygltf::Mesh& m = model.meshes[size_t(node.mesh)];
      for (size_t p = 0; p < m.primitives.size(); ++p)
        if (m.primitives[p].mode == TINYGLTF_MODE_TRIANGLES)
          appendPrimitive(
              model, m.primitives[p], world,
              name + ": mesh " + std::to_string(node.mesh) + " primitive " + std::to_string(p),
              out);
    }
    for (auto c = node.children.rbegin(); c != node.children.rend(); ++c)
      stack.emplace_back(*c, world);
  }
  if (out.triangles.empty())
    throw Error(name + ": no triangles (no mesh primitive of mode TRIANGLES in the scene)");
  validateOrThrow(out, name);
  return out;
}

}  // namespace spheremesh
