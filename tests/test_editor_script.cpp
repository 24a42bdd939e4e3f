// Editing scripts: every operation and undo/redo through the script format, errors with the
// file and line, parse-before-run, save round trips; the autosave file (throttled, atomic,
// removed when nothing is unsaved, offered for recovery) and the live figures (background
// result equals the direct measurement).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "spheremesh/assessment.h"
#include "spheremesh/editor/autosave.h"
#include "spheremesh/editor/figures.h"
#include "spheremesh/editor/script.h"
#include "spheremesh/sphere_mesh_io.h"

using namespace spheremesh;
using namespace spheremesh::editor;

namespace {

// Four spheres: triangle (0, 1, 2), segment (2, 3).
SphereMesh small() {
  SphereMesh m;
  m.spheres = {{{0, 0, 0}, 0.3f}, {{1, 0, 0}, 0.2f}, {{0, 1, 0}, 0.25f}, {{0, 2, 0}, 0.1f}};
  m.triangles = {{0, 1, 2}};
  m.segments = {{2, 3}};
  return m;
}

// A closed box [-1, 1] x [-0.5, 0.5] x [-0.5, 0.5], 12 outward triangles.
TriangleMesh box() {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.positions.push_back({i & 1 ? 1.0f : -1.0f, i & 2 ? 0.5f : -0.5f, i & 4 ? 0.5f : -0.5f});
  const unsigned f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                             {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (auto& t : f) m.triangles.push_back({t[0], t[1], t[2]});
  return m;
}

std::string run(Document& d, const std::string& text, const std::string& name = "s.txt") {
  std::ostringstream out;
  ScriptSettings s;
  s.out = &out;
  s.assessSamples = 2000;
  runScript(d, parseScript(text, name), s);
  return out.str();
}

std::string errorOf(Document& d, const std::string& text) {
  try {
    run(d, text);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

std::string tmp(const std::string& name) {
  return ::testing::TempDir() + "/" + name;
}

}  // namespace

TEST(EditorScript, EveryOperationWithExpectations) {
  Document d(small());
  const std::string out = run(d, R"(# every operation once
select 3
duplicate 0 0.5 0        # new sphere 4, segment (3, 4)
expect spheres 5 segments 2 selected 1
select 0 1
triangle 0 -1 0          # sphere 5 at (0.5, -1, 0)
expect spheres 6 triangles 2
select 3 4
disconnect
expect segments 1
connect
expect segments 2
select 1 2 3
connect
expect triangles 3 segments 1
select 5
move 1 0 0
moveto 2 2 2
radius 0.5
radius *2
radius +0.25
radius -0.5
delete
expect spheres 5 selected 0
select 3 4
collapse
expect spheres 4 selected 1
select none
expect selected 0
select all
expect selected 4
undo 3
redo
print
)");
  EXPECT_NE(out.find("spheres"), std::string::npos);
  // undo 3 reverted collapse, delete and radius -0.5; redo reapplied the radius.
  EXPECT_EQ(d.mesh().spheres.size(), 6u);
  EXPECT_EQ(d.redoLabel(), "delete");
}

TEST(EditorScript, RadiusForms) {
  Document d(small());
  run(d, "select 0\nradius *2\n");
  EXPECT_FLOAT_EQ(d.mesh().spheres[0].radius, 0.6f);
  run(d, "radius -0.1\n");
  EXPECT_FLOAT_EQ(d.mesh().spheres[0].radius, 0.5f);
  run(d, "radius +1\n");
  EXPECT_FLOAT_EQ(d.mesh().spheres[0].radius, 1.5f);
  run(d, "radius 0.125\n");
  EXPECT_FLOAT_EQ(d.mesh().spheres[0].radius, 0.125f);
}

TEST(EditorScript, UndoEverythingRestoresTheStart) {
  Document d(small());
  const std::string start = formatSphereMeshText(d.mesh());
  run(d, "select 0 1\ncollapse\nselect 0\nduplicate 1 1 1\nselect 0 2\ntriangle\nundo 3\n");
  EXPECT_EQ(formatSphereMeshText(d.mesh()), start);
  run(d, "redo 3\nexpect spheres 5\n");
  EXPECT_NE(errorOf(d, "redo\n"), "");
}

TEST(EditorScript, ParseErrorsNameTheLineAndRunNothing) {
  Document d(small());
  const uint64_t rev = d.revision();
  EXPECT_EQ(errorOf(d, "select 0\nmove 1 0 0\nfrobnicate\n")
                .rfind("s.txt:3: unknown operation 'frobnicate'", 0),
            0u);
  EXPECT_EQ(d.revision(), rev);  // line 2 never ran
  EXPECT_EQ(errorOf(d, "move 1 x 0\n"), "s.txt:1: move: 'x' is not a number");
  EXPECT_EQ(errorOf(d, "\n\nmove 1 0\n"),
            "s.txt:3: move expects 3 numbers (X Y Z), got 2 arguments");
  EXPECT_EQ(errorOf(d, "select -1\n"), "s.txt:1: select: '-1' is not a sphere index");
  EXPECT_EQ(errorOf(d, "radius *x\n"), "s.txt:1: radius: '*x' is not R, *F, +D or -D");
  EXPECT_EQ(errorOf(d, "auto\n"), "s.txt:1: auto expects a count N, got 0 arguments");
  EXPECT_EQ(errorOf(d, "expect colour 3\n").rfind("s.txt:1: expect: unknown key 'colour'", 0), 0u);
  EXPECT_EQ(errorOf(d, "collapse now\n"), "s.txt:1: collapse expects no arguments, got 1 argument");
}

TEST(EditorScript, RunErrorsNameTheLine) {
  Document d(small());
  EXPECT_EQ(errorOf(d, "# comment\nselect 1\ncollapse\n"),
            "s.txt:3: collapse needs 2 selected spheres, 1 selected");
  EXPECT_EQ(errorOf(d, "select 9\n"), "s.txt:1: select: sphere 9 out of range (4 spheres)");
  EXPECT_EQ(errorOf(d, "select 0 1\nexpect spheres 3\n"), "s.txt:2: expected spheres 3, got 4");
  EXPECT_EQ(errorOf(d, "auto 2\n"), "s.txt:1: auto collapse needs a target mesh (--mesh)");
  EXPECT_EQ(errorOf(d, "assess\n"), "s.txt:1: assess needs a target mesh (--mesh)");
  EXPECT_EQ(errorOf(d, "save /nonexistent-dir/x.sphere-mesh\n").rfind("s.txt:1: ", 0), 0u);
  EXPECT_EQ(errorOf(d, "save x.unknown\n").rfind("s.txt:1: ", 0), 0u);
  Document e(small());
  EXPECT_EQ(errorOf(e, "undo\n"), "s.txt:1: nothing to undo");
}

TEST(EditorScript, SaveEveryFormat) {
  Document d(small());
  for (const char* ext : {".sphere-mesh", ".ply", ".gltf", ".glb"}) {
    const std::string path = tmp(std::string("script_save") + ext);
    run(d, "save " + path + "\n");
    EXPECT_EQ(formatSphereMeshText(canonicalize(readSphereMesh(path))),
              formatSphereMeshText(d.mesh()));
  }
}

TEST(EditorScript, LoadReplacesTheMeshAsOneUndoStep) {
  Document d(small());
  SphereMesh other;
  other.spheres = {{{0, 0, 0}, 1.0f}, {{3, 0, 0}, 0.5f}};
  other.segments = {{0, 1}};
  const std::string path = tmp("script_load.ply");
  writeSphereMesh(other, path);
  const SphereMesh before = d.mesh();
  run(d, "select 0\nload " + path + "\nexpect spheres 2 segments 1 selected 0\n");
  EXPECT_EQ(formatSphereMeshText(d.mesh()), formatSphereMeshText(canonicalize(other)));
  run(d, "undo\n");
  EXPECT_EQ(formatSphereMeshText(d.mesh()), formatSphereMeshText(before));
  // A missing or bad file: the line's error names the file, nothing changes.
  try {
    run(d, "load " + tmp("no_such_file.sphere-mesh") + "\n");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_file.sphere-mesh"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find(":1:"), std::string::npos) << e.what();
  }
  EXPECT_EQ(formatSphereMeshText(d.mesh()), formatSphereMeshText(before));
}

TEST(EditorScript, AssessAndExpectWithTarget) {
  Document d(small());
  d.setTarget(std::make_shared<const FitTarget>(box()));
  const std::string out = run(d, "assess\nexpect a2b 1000 b2a 1000\n");
  EXPECT_NE(out.find("A->B"), std::string::npos);
  EXPECT_NE(errorOf(d, "expect a2b 0.0001\n").find("s.txt:1: expected a2b <= 0.0001%"),
            std::string::npos);
  run(d, "select 0 1\ncollapse\nauto 1\nexpect spheres 2\n");
}

TEST(EditorScript, ReadScriptNamesTheFile) {
  const std::string path = tmp("bad_script.txt");
  std::ofstream(path) << "select 0\nradius\n";
  try {
    readScript(path);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              path + ":2: radius expects one of R, *F, +D, -D, got 0 arguments");
  }
  EXPECT_THROW(readScript(tmp("no_such_script.txt")), Error);
}

TEST(EditorAutosave, WritesThrottledRemovesWhenSavedAndRecovers) {
  const std::string model = tmp("auto_model.sphere-mesh");
  writeSphereMesh(small(), model);
  std::filesystem::remove(Autosave::pathFor(model));
  Document d(readSphereMesh(model));
  Autosave a(Autosave::pathFor(model), 3600.0);  // an hour: only the first write goes through
  EXPECT_FALSE(a.update(d));                     // nothing unsaved
  EXPECT_FALSE(std::filesystem::exists(a.path()));
  d.select(std::vector<uint32_t>{0});
  d.translate({1, 0, 0});
  EXPECT_TRUE(a.update(d));
  EXPECT_TRUE(std::filesystem::exists(a.path()));
  d.translate({1, 0, 0});
  EXPECT_FALSE(a.update(d));  // throttled
  EXPECT_TRUE(a.flush(d));    // but never lost
  EXPECT_EQ(formatSphereMeshText(readSphereMesh(a.path())), formatSphereMeshText(d.mesh()));
  // No temporaries left beside it (atomic writes).
  for (const auto& f : std::filesystem::directory_iterator(::testing::TempDir()))
    EXPECT_EQ(f.path().filename().string().find("auto_model.sphere-mesh.autosave."),
              std::string::npos)
        << f.path();

  std::optional<Recovery> r = findRecovery(model, readSphereMesh(model));
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(formatSphereMeshText(canonicalize(r->mesh)), formatSphereMeshText(d.mesh()));
  EXPECT_FALSE(findRecovery(model, d.mesh()).has_value());  // same as what is loaded

  d.undo();
  d.undo();  // back to the file: nothing to recover
  Autosave b(Autosave::pathFor(model), 0.0);
  EXPECT_FALSE(b.update(d));
  d.redo();
  EXPECT_TRUE(b.update(d));
  d.save(model);
  EXPECT_FALSE(b.update(d));
  EXPECT_FALSE(std::filesystem::exists(b.path()));
}

TEST(EditorFigures, BackgroundEqualsDirectMeasurement) {
  auto target = std::make_shared<const FitTarget>(box());
  Document d(small());
  const Figures direct = measure(*target, d.mesh(), 3000, true, 7);
  ASSERT_TRUE(direct.error.empty()) << direct.error;
  EXPECT_EQ(direct.vertexDistances.size(), 8u);
  LiveFigures live(target, 3000);
  EXPECT_FALSE(live.updating());
  // Superseded requests: only the newest has to be measured, and it is.
  SphereMesh other = small();
  other.spheres[0].radius = 0.9f;
  live.request(other, 5, false);
  live.request(d.mesh(), 7, true);
  live.wait();
  EXPECT_FALSE(live.updating());
  std::optional<Figures> f = live.latest();
  ASSERT_TRUE(f.has_value());
  EXPECT_EQ(f->revision, 7u);
  EXPECT_EQ(f->a2b, direct.a2b);
  EXPECT_EQ(f->b2a, direct.b2a);
  EXPECT_EQ(f->vertexDistances, direct.vertexDistances);
  EXPECT_FALSE(measure(*target, SphereMesh{}, 100).error.empty());
}

TEST(EditorFigures, CancelledAssessmentStopsAndSaysSo) {
  const TriangleMesh target = box();
  std::atomic<bool> cancel{true};
  AssessmentSettings s{.meshSamples = 200000, .boundarySamples = 200000};
  s.cancel = &cancel;
  const AssessmentResult r = assess(target, small(), s);
  EXPECT_TRUE(r.cancelled);
  cancel = false;
  s.meshSamples = s.boundarySamples = 2000;
  EXPECT_FALSE(assess(target, small(), s).cancelled);
  const Figures f = measure(FitTarget(target), small(), 1000, false, 1, &cancel);
  EXPECT_TRUE(f.error.empty());
}

TEST(EditorFigures, ABurstOfEditsCancelsStaleRunsAndEndsOnTheNewest) {
  auto target = std::make_shared<const FitTarget>(box());
  // Big enough that each measurement takes a while, so the burst lands while one runs.
  LiveFigures live(target, 200000);
  SphereMesh m = small();
  live.request(m, 1, false);
  live.wait();  // the shown figures are fresh: the next requests may cancel
  for (uint64_t rev = 2; rev <= 6; ++rev) {
    m.spheres[0].radius = 0.5f + 0.05f * float(rev);
    live.request(m, rev, false);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  live.wait();
  std::optional<Figures> f = live.latest();
  ASSERT_TRUE(f.has_value());
  EXPECT_EQ(f->revision, 6u);
  EXPECT_TRUE(f->error.empty()) << f->error;
  EXPECT_EQ(f->a2b, measure(*target, m, 200000).a2b);
  EXPECT_GE(live.cancelledRuns(), 1u);
}
