// The `.sphere-mesh` text format of the seed paper's reference editor, format dispatch, and
// whole-file reading and atomic writing.
#include <signal.h>
#include <sys/resource.h>

#include <fstream>
#include <limits>
#include <sstream>

#include "io_test_support.h"
#include "spheremesh/file_util.h"
#include "spheremesh/sphere_mesh_io.h"

namespace spheremesh {
namespace {

using testing::expectError;
using testing::expectSameMesh;
using testing::randomMesh;
using testing::ScratchDir;

SphereMesh parse(std::string_view text) {
  return parseSphereMeshText(text, "bad.sphere-mesh");
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// As UserAssistedSphereMeshEditor's SphereMesh::saveTXT writes it: default ostream numbers
// (6 significant digits), Duration line, counts "Ns Nt Ne", 20 '=', spheres, triangles, edges.
constexpr const char* kReferenceFile =
    "Sphere Mesh 2.0\n"
    "Duration: 0.031245 seconds\n"
    "5 1 2\n"
    "====================\n"
    "0 0 0 1\n"
    "3 1.5 0 1.5\n"
    "3 -1.5 0 0.7\n"
    "6 3 -0.5 1\n"
    "6 -3 0.5 1.2\n"
    "0 1 2\n"
    "1 3\n"
    "2 4\n";

TEST(TextFormat, ReadsReferenceEditorFileWithKnownCounts) {
  double duration = -1;
  SphereMesh m = parseSphereMeshText(kReferenceFile, "ref.sphere-mesh", &duration);
  EXPECT_DOUBLE_EQ(duration, 0.031245);
  ASSERT_EQ(m.spheres.size(), 5u);
  ASSERT_EQ(m.triangles.size(), 1u);
  ASSERT_EQ(m.segments.size(), 2u);
  EXPECT_EQ(m.spheres[1].center, glm::vec3(3.0f, 1.5f, 0.0f));
  EXPECT_EQ(m.spheres[2].radius, 0.7f);
  EXPECT_EQ(m.spheres[4].center.z, 0.5f);
  EXPECT_EQ(m.triangles[0].a, 0u);
  EXPECT_EQ(m.triangles[0].b, 1u);
  EXPECT_EQ(m.triangles[0].c, 2u);
  EXPECT_EQ(m.segments[0].a, 1u);
  EXPECT_EQ(m.segments[0].b, 3u);
  EXPECT_EQ(m.segments[1].a, 2u);
  EXPECT_EQ(m.segments[1].b, 4u);
}

TEST(TextFormat, ReadsOlderEditorFilesWithoutDurationAndRule) {
  SphereMesh m = parse("Sphere Mesh 2.0\n2 0 1\n0 0 0 1\n1 0 0 1\n0 1\n");
  EXPECT_EQ(m.spheres.size(), 2u);
  EXPECT_EQ(m.segments.size(), 1u);
}

TEST(TextFormat, ToleratesCrlfExtraBlanksAndTrailingBlankLines) {
  SphereMesh m = parse(
      "\xEF\xBB\xBFSphere Mesh 2.0  \r\nDuration:   2.5 seconds\r\n  2  0   1 \r\n=====\r\n"
      "\t0 0 0 1\r\n\r\n 1e0  +2 -3.5E-1  0.25 \r\n0 1\r\n\r\n\n   \n");
  ASSERT_EQ(m.spheres.size(), 2u);
  EXPECT_EQ(m.spheres[1].center, glm::vec3(1.0f, 2.0f, -0.35f));
  EXPECT_EQ(m.spheres[1].radius, 0.25f);
  EXPECT_EQ(m.segments.size(), 1u);
}

TEST(TextFormat, WritesTheReferenceLayoutExactly) {
  SphereMesh m;
  m.spheres = {{glm::vec3(0, 0, 0), 1}, {glm::vec3(3, 1.5f, 0), 1.5f}, {glm::vec3(0.1f, -2, 7), 0}};
  m.triangles = {{0, 1, 2}};
  m.segments = {{1, 2}};
  EXPECT_EQ(formatSphereMeshText(m, 0.5),
            "Sphere Mesh 2.0\n"
            "Duration: 0.5 seconds\n"
            "3 1 1\n"
            "====================\n"
            "0 0 0 1\n"
            "3 1.5 0 1.5\n"
            "0.1 -2 7 0\n"
            "0 1 2\n"
            "1 2\n");
}

TEST(TextFormat, EmptyMeshWritesAndReadsBack) {
  std::string text = formatSphereMeshText(SphereMesh{});
  EXPECT_EQ(text, "Sphere Mesh 2.0\nDuration: 0 seconds\n0 0 0\n====================\n");
  EXPECT_TRUE(parse(text).empty());
}

TEST(TextFormat, RandomMeshesRoundTripBitExactly) {
  std::mt19937 rng(20240611);
  for (int i = 0; i < 60; ++i) {
    SphereMesh m = randomMesh(rng, 50, /*wildFloats=*/i % 2 == 1);
    const double duration = std::uniform_real_distribution<double>(0, 100)(rng);
    const std::string text = formatSphereMeshText(m, duration);
    double back = -1;
    SCOPED_TRACE(i);
    expectSameMesh(m, parseSphereMeshText(text, "rt.sphere-mesh", &back));
    EXPECT_EQ(back, duration);
    // Deterministic: the same mesh formats to the same bytes.
    EXPECT_EQ(text, formatSphereMeshText(m, duration));
  }
}

TEST(TextFormat, RandomCorruptionThrowsOnlyError) {
  std::mt19937 rng(7);
  const std::string text = formatSphereMeshText(randomMesh(rng, 12));
  testing::expectRobust(
      text, [](std::string_view s) { parse(s); }, 11);
}

// ---- malformed input ------------------------------------------------------------------------

TEST(TextFormatErrors, EmptyFile) {
  expectError([] { parse(""); }, {"bad.sphere-mesh", "empty file"});
  expectError([] { parse("\n  \r\n"); }, {"empty file"});
}

TEST(TextFormatErrors, WrongHeader) {
  expectError([] { parse("Sphere Mesh\n"); }, {"bad.sphere-mesh:1:", "Sphere Mesh 2.0"});
  expectError([] { parse("hello\n1 0 0\n"); }, {"bad.sphere-mesh:1:", "expected header"});
}

TEST(TextFormatErrors, WrongVersion) {
  expectError([] { parse("Sphere Mesh 3.1\n0 0 0\n"); }, {":1:", "unsupported version", "3.1"});
}

TEST(TextFormatErrors, MissingCounts) {
  expectError([] { parse("Sphere Mesh 2.0\nDuration: 1 seconds\n"); },
              {":3:", "unexpected end of file", "Ns Nt Ne"});
}

TEST(TextFormatErrors, BadCountsLine) {
  expectError([] { parse("Sphere Mesh 2.0\n1 2\n"); }, {":2:", "expected 3 counts"});
  expectError([] { parse("Sphere Mesh 2.0\n1 -2 0\n"); }, {":2:", "bad count \"-2\""});
  expectError([] { parse("Sphere Mesh 2.0\n5000000000 0 0\n"); }, {":2:", "bad count"});
}

TEST(TextFormatErrors, BadDuration) {
  expectError([] { parse("Sphere Mesh 2.0\nDuration: soon seconds\n0 0 0\n"); },
              {":2:", "bad duration"});
}

TEST(TextFormatErrors, TruncatedBody) {
  expectError([] { parse("Sphere Mesh 2.0\nDuration: 0 seconds\n3 0 0\n=====\n0 0 0 1\n"); },
              {"bad.sphere-mesh:6:", "unexpected end of file", "sphere 1 of 3"});
  expectError([] { parse("Sphere Mesh 2.0\n2 1 1\n0 0 0 1\n1 0 0 1\n0 1 1\n"); },
              {"bad.sphere-mesh:6:", "unexpected end of file", "segment 0 of 1"});
}

TEST(TextFormatErrors, TruncatedInTheSegments) {
  expectError([] { parse("Sphere Mesh 2.0\n3 0 2\n0 0 0 1\n1 0 0 1\n2 0 0 1\n0 1\n"); },
              {":7:", "unexpected end of file", "segment 1 of 2"});
}

TEST(TextFormatErrors, CountMismatchMoreLinesThanCounted) {
  expectError([] { parse("Sphere Mesh 2.0\n2 0 0\n0 0 0 1\n1 0 0 1\n2 0 0 1\n"); },
              {"bad.sphere-mesh:5:", "after the last record", "2 spheres"});
}

TEST(TextFormatErrors, CountMismatchSphereWhereTriangleExpected) {
  expectError([] { parse("Sphere Mesh 2.0\n1 1 0\n0 0 0 1\n0 0 0 1\n"); },
              {":4:", "expected 3 indices \"i j k\"", "got 4"});
}

TEST(TextFormatErrors, AbsurdSphereCountInA100ByteFile) {
  std::string text = "Sphere Mesh 2.0\nDuration: 0 seconds\n2000000000 0 0\n====\n0 0 0 1\n";
  text.resize(100, ' ');
  expectError([&] { parse(text); }, {"bad.sphere-mesh:3:", "2000000000 spheres", "remain"});
}

TEST(TextFormatErrors, AbsurdElementCounts) {
  expectError([] { parse("Sphere Mesh 2.0\n1 4000000000 4000000000\n0 0 0 1\n"); },
              {":2:", "need at least"});
}

TEST(TextFormatErrors, TooFewNumbersOnASphereLine) {
  expectError(
      [] {
        parse(
            "Sphere Mesh 2.0\nDuration: 0 seconds\n3 0 0\n====================\n0 0 0 1\n"
            "1 1 1 1\n2 2 2\n");
      },
      {"bad.sphere-mesh:7: expected 4 numbers \"x y z r\", got 3"});
}

TEST(TextFormatErrors, TooManyNumbersOnASphereLine) {
  expectError([] { parse("Sphere Mesh 2.0\n1 0 0\n0 0 0 1 5\n"); },
              {":3:", "expected 4 numbers", "got 5"});
}

TEST(TextFormatErrors, NonNumericCoordinate) {
  expectError([] { parse("Sphere Mesh 2.0\n1 0 0\n0 zero 0 1\n"); },
              {":3:", "sphere 0", "bad number \"zero\"", "y"});
  expectError([] { parse("Sphere Mesh 2.0\n1 0 0\n0 0 0 1,5\n"); }, {":3:", "bad number"});
}

TEST(TextFormatErrors, NaNCoordinate) {
  expectError([] { parse("Sphere Mesh 2.0\n2 0 0\n0 0 0 1\nnan 0 0 1\n"); },
              {":4:", "sphere 1", "x is NaN"});
}

TEST(TextFormatErrors, InfiniteOrOverflowingRadius) {
  expectError([] { parse("Sphere Mesh 2.0\n1 0 0\n0 0 0 inf\n"); }, {":3:", "radius is infinite"});
  expectError([] { parse("Sphere Mesh 2.0\n1 0 0\n0 0 0 1e39\n"); }, {":3:", "out of float range"});
  expectError([] { parse("Sphere Mesh 2.0\n1 0 0\n0 0 0 1e999\n"); }, {":3:", "bad number"});
}

TEST(TextFormatErrors, NegativeRadius) {
  expectError([] { parse("Sphere Mesh 2.0\n1 0 0\n0 0 0 -0.5\n"); },
              {"bad.sphere-mesh:3:", "negative radius -0.5"});
}

TEST(TextFormatErrors, IndexOutOfRange) {
  expectError([] { parse("Sphere Mesh 2.0\n3 1 0\n0 0 0 1\n1 0 0 1\n2 0 0 1\n0 1 3\n"); },
              {"bad.sphere-mesh:6:", "triangle 0", "index 3 out of range (3 spheres)"});
  expectError([] { parse("Sphere Mesh 2.0\n2 0 1\n0 0 0 1\n1 0 0 1\n0 7\n"); },
              {":5:", "segment 0", "index 7 out of range"});
}

TEST(TextFormatErrors, NegativeOrFractionalIndex) {
  expectError([] { parse("Sphere Mesh 2.0\n2 0 1\n0 0 0 1\n1 0 0 1\n-1 0\n"); },
              {":5:", "bad index \"-1\""});
  expectError([] { parse("Sphere Mesh 2.0\n2 0 1\n0 0 0 1\n1 0 0 1\n0 1.5\n"); },
              {":5:", "bad index \"1.5\""});
}

TEST(TextFormatErrors, TriangleNamingASphereTwice) {
  expectError([] { parse("Sphere Mesh 2.0\n3 1 0\n0 0 0 1\n1 0 0 1\n2 0 0 1\n0 1 1\n"); },
              {"bad.sphere-mesh", "triangle 0", "names a sphere twice"});
}

TEST(TextFormatErrors, DuplicateSegment) {
  expectError([] { parse("Sphere Mesh 2.0\n2 0 2\n0 0 0 1\n1 0 0 1\n0 1\n1 0\n"); },
              {"bad.sphere-mesh", "segment 1", "duplicates"});
}

TEST(TextFormatErrors, BinaryGarbage) {
  std::string junk("Sphere Mesh 2.0\n\x01\x02\xff\x00\x7f", 21);
  expectError([&] { parse(junk); }, {":2:"});
}

TEST(TextFormat, WriterRefusesAnInvalidMesh) {
  SphereMesh m;
  m.spheres = {{glm::vec3(0), std::numeric_limits<float>::quiet_NaN()}};
  expectError([&] { formatSphereMeshText(m); }, {"sphere 0", "not finite"});
}

// ---- dispatch and files ---------------------------------------------------------------------

TEST(SphereMeshFiles, FormatFromPathByExtension) {
  EXPECT_EQ(formatFromPath("a/b.sphere-mesh"), SphereMeshFormat::Text);
  EXPECT_EQ(formatFromPath("B.SM"), SphereMeshFormat::Text);
  EXPECT_EQ(formatFromPath("x.Ply"), SphereMeshFormat::PlyBinary);
  EXPECT_EQ(formatFromPath("x.gltf"), SphereMeshFormat::Gltf);
  EXPECT_EQ(formatFromPath("x.glb"), SphereMeshFormat::Glb);
  expectError([] { formatFromPath("mesh.obj"); }, {"mesh.obj", "\".obj\""});
  expectError([] { formatFromPath("noextension"); }, {"noextension", "(none)"});
}

TEST(SphereMeshFiles, ParseSphereMeshSniffsTheContent) {
  // Text content under a misleading name is still read as text.
  EXPECT_EQ(parseSphereMesh(kReferenceFile, "misnamed.ply").spheres.size(), 5u);
  expectError([] { parseSphereMesh("", "x.dat"); }, {"x.dat", "empty file"});
  expectError([] { parseSphereMesh("#!garbage", "x.dat"); }, {"x.dat", "not a sphere-mesh file"});
  expectError([] { parseSphereMesh("", "x.sphere-mesh"); }, {"x.sphere-mesh", "empty file"});
}

TEST(SphereMeshFiles, EveryFormatRoundTripsThroughFiles) {
  ScratchDir dir;
  std::mt19937 rng(99);
  const SphereMesh m = randomMesh(rng, 30);
  for (const char* file : {"a.sphere-mesh", "a.sm", "a.ply", "a.gltf", "a.glb"}) {
    SCOPED_TRACE(file);
    const std::string path = dir.file(file);
    writeSphereMesh(m, path);
    expectSameMesh(m, readSphereMesh(path));
  }
  WriteOptions ascii;
  ascii.binaryPly = false;
  writeSphereMesh(m, dir.file("ascii.ply"), ascii);
  EXPECT_EQ(slurp(dir.file("ascii.ply")).substr(0, 21), "ply\nformat ascii 1.0\n");
  expectSameMesh(m, readSphereMesh(dir.file("ascii.ply")));
  WriteOptions timed;
  timed.durationSeconds = 1.25;
  writeSphereMesh(m, dir.file("timed.sphere-mesh"), timed);
  EXPECT_NE(slurp(dir.file("timed.sphere-mesh")).find("Duration: 1.25 seconds\n"),
            std::string::npos);
}

TEST(SphereMeshFiles, ReadingAMissingFileNamesIt) {
  expectError([] { readSphereMesh("/nonexistent/dir/x.sphere-mesh"); },
              {"/nonexistent/dir/x.sphere-mesh", "no such file"});
}

TEST(SphereMeshFiles, ReadErrorsNameThePath) {
  ScratchDir dir;
  const std::string path = dir.file("bad.sphere-mesh");
  writeFileAtomically(path, "Sphere Mesh 2.0\n1 0 0\n0 0 0 -1\n");
  expectError([&] { readSphereMesh(path); }, {path + ":3:", "negative radius"});
}

TEST(SphereMeshFiles, WritingIntoAMissingDirectoryThrows) {
  SphereMesh m;
  m.spheres = {{glm::vec3(0), 1}};
  expectError([&] { writeSphereMesh(m, "/nonexistent/dir/x.sphere-mesh"); },
              {"/nonexistent/dir/x.sphere-mesh", "cannot write"});
}

TEST(SphereMeshFiles, WritingOverADirectoryThrows) {
  ScratchDir dir;
  std::filesystem::create_directory(dir.file("d.sphere-mesh"));
  SphereMesh m;
  m.spheres = {{glm::vec3(0), 1}};
  expectError([&] { writeSphereMesh(m, dir.file("d.sphere-mesh")); }, {"is a directory"});
}

TEST(SphereMeshFiles, UnknownExtensionIsRefusedBeforeWriting) {
  ScratchDir dir;
  SphereMesh m;
  m.spheres = {{glm::vec3(0), 1}};
  expectError([&] { writeSphereMesh(m, dir.file("x.obj")); }, {"x.obj", "unknown"});
  EXPECT_TRUE(dir.entries().empty());
}

TEST(SphereMeshFiles, ExistingFileSurvivesAnInvalidMeshWrite) {
  ScratchDir dir;
  const std::string path = dir.file("keep.sphere-mesh");
  writeFileAtomically(path, "original");
  SphereMesh bad;
  bad.spheres = {{glm::vec3(0), -1.0f}};
  expectError([&] { writeSphereMesh(bad, path); }, {path, "negative"});
  EXPECT_EQ(slurp(path), "original");
  EXPECT_EQ(dir.entries(), std::set<std::string>{"keep.sphere-mesh"});
}

// A write that fails half-way (the file-size limit stops it, as a full disk would) leaves the
// old file intact and no temporary behind.
TEST(SphereMeshFiles, ExistingFileSurvivesAWriteThatFailsMidway) {
  ScratchDir dir;
  const std::string path = dir.file("keep.sphere-mesh");
  writeFileAtomically(path, "original");
  std::mt19937 rng(5);
  SphereMesh m = randomMesh(rng, 200);
  while (m.spheres.size() < 100) m = randomMesh(rng, 200);
  rlimit old{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old), 0);
  auto oldHandler = signal(SIGXFSZ, SIG_IGN);
  rlimit small = old;
  small.rlim_cur = 256;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  bool threw = false;
  try {
    writeSphereMesh(m, path);
  } catch (const Error&) {
    threw = true;
  }
  setrlimit(RLIMIT_FSIZE, &old);
  signal(SIGXFSZ, oldHandler);
  EXPECT_TRUE(threw);
  EXPECT_EQ(slurp(path), "original");
  EXPECT_EQ(dir.entries(), std::set<std::string>{"keep.sphere-mesh"});
}

}  // namespace
}  // namespace spheremesh
