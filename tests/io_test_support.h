#pragma once
// Helpers for the sphere-mesh file format tests (test_io_*.cpp): seeded random meshes, bitwise
// comparison, error-message expectations and a scratch folder.

#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "spheremesh/error.h"
#include "spheremesh/sphere_mesh.h"

namespace spheremesh::testing {

// A finite float from random bits, so round trips meet every exponent and odd mantissa.
inline float randomBitsFloat(std::mt19937& rng) {
  for (;;) {
    // Tested on the exponent bits: comparing a NaN would raise the trapped FE_INVALID.
    const uint32_t bits = static_cast<uint32_t>(rng());
    if (((bits >> 23) & 0xffu) != 0xffu) return std::bit_cast<float>(bits);
  }
}

// A random valid sphere-mesh: up to @p maxSpheres spheres, distinct triangles and segments.
// With @p wildFloats the numbers come from random bit patterns, else from [-10, 10].
inline SphereMesh randomMesh(std::mt19937& rng, int maxSpheres = 40, bool wildFloats = false) {
  SphereMesh m;
  std::uniform_int_distribution<int> count(1, maxSpheres);
  std::uniform_real_distribution<float> coord(-10.0f, 10.0f), radius(0.0f, 2.0f);
  const int n = count(rng);
  for (int i = 0; i < n; ++i) {
    Sphere s;
    if (wildFloats) {
      s.center = glm::vec3(randomBitsFloat(rng), randomBitsFloat(rng), randomBitsFloat(rng));
      s.radius = std::fabs(randomBitsFloat(rng));
    } else {
      s.center = glm::vec3(coord(rng), coord(rng), coord(rng));
      s.radius = radius(rng);
    }
    m.spheres.push_back(s);
  }
  if (n >= 3) {
    std::uniform_int_distribution<uint32_t> pick(0, uint32_t(n - 1));
    std::set<std::vector<uint32_t>> seen;
    const int nt = std::uniform_int_distribution<int>(0, n)(rng);
    for (int i = 0; i < nt; ++i) {
      uint32_t a = pick(rng), b = pick(rng), c = pick(rng);
      if (a == b || b == c || a == c) continue;
      std::vector<uint32_t> key{a, b, c};
      std::sort(key.begin(), key.end());
      if (seen.insert(key).second) m.triangles.push_back({a, b, c});
    }
  }
  if (n >= 2) {
    std::uniform_int_distribution<uint32_t> pick(0, uint32_t(n - 1));
    std::set<std::pair<uint32_t, uint32_t>> seen;
    const int ne = std::uniform_int_distribution<int>(0, n)(rng);
    for (int i = 0; i < ne; ++i) {
      uint32_t a = pick(rng), b = pick(rng);
      if (a == b) continue;
      if (seen.insert(std::minmax(a, b)).second) m.segments.push_back({a, b});
    }
  }
  return m;
}

// Expects @p a and @p b to hold the same spheres bit for bit and the same elements in order.
inline void expectSameMesh(const SphereMesh& a, const SphereMesh& b) {
  ASSERT_EQ(a.spheres.size(), b.spheres.size());
  ASSERT_EQ(a.triangles.size(), b.triangles.size());
  ASSERT_EQ(a.segments.size(), b.segments.size());
  for (size_t i = 0; i < a.spheres.size(); ++i) {
    const Sphere &s = a.spheres[i], &t = b.spheres[i];
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(std::bit_cast<uint32_t>(s.center[k]), std::bit_cast<uint32_t>(t.center[k]))
          << "sphere " << i << " coordinate " << k << ": " << s.center[k] << " vs " << t.center[k];
    EXPECT_EQ(std::bit_cast<uint32_t>(s.radius), std::bit_cast<uint32_t>(t.radius))
        << "sphere " << i << " radius: " << s.radius << " vs " << t.radius;
  }
  for (size_t i = 0; i < a.triangles.size(); ++i) {
    EXPECT_EQ(a.triangles[i].a, b.triangles[i].a) << "triangle " << i;
    EXPECT_EQ(a.triangles[i].b, b.triangles[i].b) << "triangle " << i;
    EXPECT_EQ(a.triangles[i].c, b.triangles[i].c) << "triangle " << i;
  }
  for (size_t i = 0; i < a.segments.size(); ++i) {
    EXPECT_EQ(a.segments[i].a, b.segments[i].a) << "segment " << i;
    EXPECT_EQ(a.segments[i].b, b.segments[i].b) << "segment " << i;
  }
}

// The message of the spheremesh::Error that @p f throws ("" and a failure when none).
inline std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected spheremesh::Error";
  return {};
}

// Expects @p f to throw spheremesh::Error whose one-line message holds every one of @p parts.
inline void expectError(const std::function<void()>& f, const std::vector<std::string>& parts) {
  try {
    f();
    ADD_FAILURE() << "no spheremesh::Error thrown";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << "message is not one line: " << what;
    for (const std::string& p : parts)
      EXPECT_NE(what.find(p), std::string::npos) << "message lacks \"" << p << "\": " << what;
  }
}

// Calls @p parse on every prefix of @p bytes (stepping by @p step) and on @p flips copies
// with random bytes changed: each must return or throw spheremesh::Error, never crash or throw
// anything else.
template <class Parse>
void expectRobust(const std::string& bytes, Parse parse, uint32_t seed, size_t step = 1,
                  int flips = 300) {
  for (size_t n = 0; n < bytes.size(); n += step) {
    try {
      parse(std::string_view(bytes).substr(0, n));
    } catch (const Error&) {
    }
  }
  std::mt19937 rng(seed);
  for (int i = 0; i < flips; ++i) {
    std::string copy = bytes;
    const int changes = 1 + int(rng() % 4);
    for (int k = 0; k < changes; ++k) copy[rng() % copy.size()] = static_cast<char>(rng());
    try {
      parse(std::string_view(copy));
    } catch (const Error&) {
    }
  }
}

// A fresh scratch folder per test, removed afterwards.
class ScratchDir {
 public:
  ScratchDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() /
            ("spheremesh_io_" + std::to_string(::getpid()) + "_" + info->test_suite_name() + "_" +
             info->name());
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  // Path of @p file inside the folder.
  std::string file(const std::string& file) const { return (path_ / file).string(); }
  // Names of the entries in the folder (to check no temporary is left behind).
  std::set<std::string> entries() const {
    std::set<std::string> out;
    for (const auto& e : std::filesystem::directory_iterator(path_))
      out.insert(e.path().filename().string());
    return out;
  }

 private:
  std::filesystem::path path_;
};

}  // namespace spheremesh::testing
