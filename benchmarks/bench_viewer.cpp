// bench_viewer: frame time of the viewer's renderers (issue 7, "Speed"), offscreen, with
// glFinish around every frame so the time is the GL's work and not only the queueing of it.
//
//   xvfb-run -a -s "-screen 0 1280x800x24" build/benchmarks/bench_viewer [--frames N]
//       [--budget S] [--section all|scenes|edit] [--width W] [--height H] [--mesh FILE]
//
// Scenes: sphere-meshes of about 10, 100 and 1000 primitives built by SQEM from the CGAL camel
// (data/meshes/camel.off, else ../shared/meshes/camel-reference-4040.obj), in boundary and in
// structure mode, each alone and under the semi-transparent camel; a 100k-point cloud of the
// 1000-primitive model's boundary as splats; and an edit loop (move one sphere, re-sample and
// re-upload, draw), which is what the editor does on every frame of a drag.
//
// Per scene it prints the median (and min, max) over N frames (fewer when N would take over
// --budget seconds, at least one) of clear + draw + glFinish at the given size, and what one frame
// makes the GL do, counted by the driver (ARB_pipeline_statistics_query: vertex and fragment shader
// invocations; occlusion query: fragments that passed the depth test). The "GPU estimate" column
// turns those counts into time with the assumptions stated at kGpuOpsPerSecond below; it is not a
// measurement.
//
// Not Google Benchmark: a frame's time only means something with glFinish around it, and one
// frame of the big scenes takes up to a minute under software GL, so a bounded count of frames
// and their median is both simpler and more honest than an adaptive iteration count. Exits 0 with a
// "skip:" line when there is no display or no GL 3.3 context, or no camel mesh.

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>

#include "mesh_fixtures.h"
#include "spheremesh/builder.h"
#include "spheremesh/error.h"
#include "spheremesh/sampling.h"
#include "spheremesh/shape.h"
#include "spheremesh/viewer/camera.h"
#include "spheremesh/viewer/frame.h"
#include "spheremesh/viewer/mesh_renderer.h"
#include "spheremesh/viewer/point_renderer.h"
#include "spheremesh/viewer/sampling.h"
#include "spheremesh/viewer/sphere_mesh_view.h"
#include "spheremesh/viewer/sphere_renderer.h"
#include "spheremesh/viewer/view_options.h"
#include "spheremesh/viewer/window.h"

namespace sm = spheremesh;
namespace vw = spheremesh::viewer;

namespace {

// The GPU estimate's assumptions (see benchmarks/README.md, "Viewer frame time"):
// - every vertex or fragment shader invocation costs about kOpsPerInvocation scalar operations:
//   a hand count of sphere_impostor.frag.glsl (ray set-up with a normalize, three dot
//   products, length, sqrt, one projection row, the shading's three dots, two normalizes and a
//   pow: about 70), taken for every invocation, so the mesh's and the splats' cheaper shaders
//   are counted high;
// - an entry-level discrete GPU sustains kGpuOpsPerSecond of them: half the 2.98 TFLOPS FP32
//   peak of a GeForce GTX 1650 (896 shader cores x 2 x 1.665 GHz, NVIDIA's published figures).
// Left out: fixed per-draw and per-frame costs (tens of microseconds), rasterisation and
// blending limits (far from reached at these fragment counts), and early depth rejection,
// which a GPU does for the impostors (their conservative-depth layout keeps it valid) and
// llvmpipe's invocation count does not reflect, so the estimate is high rather than low.
constexpr double kOpsPerInvocation = 70.0;
constexpr double kGpuOpsPerSecond = 0.5 * 2.98e12;

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

struct Stats {
  double median = 0, min = 0, max = 0;
  int frames = 0;
};

Stats summarize(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  Stats s;
  s.min = v.front();
  s.max = v.back();
  size_t n = v.size();
  s.median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  s.frames = int(n);
  return s;
}

// What one frame made the GL do.
struct Work {
  uint64_t vertexInvocations = 0, fragmentInvocations = 0, samplesPassed = 0;
  bool counted = false;  // false: the driver has no pipeline statistics query
};

bool hasExtension(const char* name) {
  GLint n = 0;
  glGetIntegerv(GL_NUM_EXTENSIONS, &n);
  for (GLint i = 0; i < n; ++i)
    if (std::strcmp(reinterpret_cast<const char*>(glGetStringi(GL_EXTENSIONS, GLuint(i))), name) ==
        0)
      return true;
  return false;
}

template <typename Draw>
Work countWork(bool statistics, Draw&& draw) {
  Work w;
  GLuint q[3] = {0, 0, 0};
  glGenQueries(3, q);
  glBeginQuery(GL_SAMPLES_PASSED, q[0]);
  if (statistics) {
    glBeginQuery(GL_VERTEX_SHADER_INVOCATIONS_ARB, q[1]);
    glBeginQuery(GL_FRAGMENT_SHADER_INVOCATIONS_ARB, q[2]);
  }
  draw();
  glEndQuery(GL_SAMPLES_PASSED);
  if (statistics) {
    glEndQuery(GL_VERTEX_SHADER_INVOCATIONS_ARB);
    glEndQuery(GL_FRAGMENT_SHADER_INVOCATIONS_ARB);
  }
  GLuint64 v = 0;
  glGetQueryObjectui64v(q[0], GL_QUERY_RESULT, &v);
  w.samplesPassed = v;
  if (statistics) {
    glGetQueryObjectui64v(q[1], GL_QUERY_RESULT, &v);
    w.vertexInvocations = v;
    glGetQueryObjectui64v(q[2], GL_QUERY_RESULT, &v);
    w.fragmentInvocations = v;
    w.counted = true;
  }
  glDeleteQueries(3, q);
  return w;
}

// How many frames to time: @p wanted, fewer when a frame takes @p frameMs (the first one seen)
// and @p wanted of them would overrun @p budgetMs, but at least one. Software GL takes over a
// minute for the biggest boundary-mode frame, so a fixed count would take hours.
int framesWithin(int wanted, double budgetMs, double frameMs) {
  return std::clamp(int(budgetMs / std::max(frameMs, 1e-3)), 1, wanted);
}

// Frame times of @p frames calls of @p draw, each between glFinish calls, after @p warmUp
// untimed frames (first-use costs: shader variants, buffer placement).
template <typename Draw>
Stats timeFrames(int frames, int warmUp, Draw&& draw) {
  for (int i = 0; i < warmUp; ++i) draw();
  glFinish();
  std::vector<double> ms;
  for (int i = 0; i < frames; ++i) {
    auto t0 = Clock::now();
    draw();
    glFinish();
    ms.push_back(msSince(t0));
  }
  return summarize(ms);
}

// One scene: the first frame counted (it also samples and uploads, so it is not timed), then as
// many timed frames as @p wanted and the budget allow (warm-up only when frames are quick).
template <typename Draw>
std::pair<Work, Stats> measureScene(bool statistics, int wanted, double budgetMs, Draw&& draw) {
  auto t0 = Clock::now();
  Work w = countWork(statistics, draw);
  glFinish();
  const double firstMs = msSince(t0);
  return {w, timeFrames(framesWithin(wanted, budgetMs, firstMs), firstMs < 1000 ? 2 : 0, draw)};
}

std::string millions(uint64_t n) {
  char b[32];
  if (n >= 100'000)
    std::snprintf(b, sizeof b, "%.2f M", double(n) * 1e-6);
  else
    std::snprintf(b, sizeof b, "%.1f k", double(n) * 1e-3);
  return b;
}

void printRow(const std::string& scene, size_t primitives, size_t instances, const Stats& t,
              const Work& w) {
  std::string gpu = "n/a";
  if (w.counted) {
    double ms = 1e3 * kOpsPerInvocation * double(w.vertexInvocations + w.fragmentInvocations) /
                kGpuOpsPerSecond;
    char b[32];
    std::snprintf(b, sizeof b, "%.3f ms", ms);
    gpu = b;
  }
  std::printf("| %s | %zu | %s | %.1f ms (%.1f-%.1f), %d | %s | %s | %s | %s |\n", scene.c_str(),
              primitives, millions(instances).c_str(), t.median, t.min, t.max, t.frames,
              w.counted ? millions(w.vertexInvocations).c_str() : "n/a",
              w.counted ? millions(w.fragmentInvocations).c_str() : "n/a",
              millions(w.samplesPassed).c_str(), gpu.c_str());
  std::fflush(stdout);
}

size_t primitiveCount(const sm::SphereMesh& m) {
  return sm::Shape(m).primitives().size();
}

// The SQEM build of @p mesh whose primitive count is nearest @p target (bisection on the
// sphere count: primitives grow with spheres, not strictly, so the nearest seen is kept).
sm::SphereMesh buildWithPrimitives(const sm::TriangleMesh& mesh, size_t target) {
  size_t lo = 1, hi = std::max<size_t>(2, mesh.positions.size());
  sm::SphereMesh best;
  size_t bestError = SIZE_MAX;
  while (lo <= hi) {
    size_t mid = (lo + hi) / 2;
    sm::BuildSettings s;
    s.targetSpheres = mid;
    sm::SphereMesh m = sm::buildSphereMesh(mesh, s).mesh;
    size_t p = primitiveCount(m);
    size_t err = p > target ? p - target : target - p;
    if (err < bestError) {
      bestError = err;
      best = m;
    }
    if (p == target) break;
    if (p < target)
      lo = mid + 1;
    else
      hi = mid - 1;
  }
  return best;
}

struct Args {
  int frames = 15, width = 1280, height = 720;
  double budgetS = 20;          // per scene, see framesWithin()
  std::string section = "all";  // all, scenes (the first table) or edit (the second)
  std::string mesh;
};

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    std::string f = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw vw::OptionError(f + " needs a value");
      return argv[++i];
    };
    if (f == "--frames")
      a.frames = vw::parseNumber(f, value(), 1, 100000);
    else if (f == "--width")
      a.width = vw::parseNumber(f, value(), 16, 8192);
    else if (f == "--height")
      a.height = vw::parseNumber(f, value(), 16, 8192);
    else if (f == "--budget")
      a.budgetS = vw::parseNumber(f, value(), 0.0, 1e5);
    else if (f == "--section") {
      a.section = value();
      if (a.section != "all" && a.section != "scenes" && a.section != "edit")
        throw vw::OptionError("--section expects all, scenes or edit, got '" + a.section + "'");
    } else if (f == "--mesh")
      a.mesh = value();
    else
      throw vw::OptionError(
          "unknown option '" + f +
          "' (bench_viewer [--frames N] [--budget S] [--section all|scenes|edit] [--width W] "
          "[--height H] [--mesh FILE])");
  }
  return a;
}

int run(const Args& args) {
  std::vector<std::string> candidates = {args.mesh};
  if (args.mesh.empty())
    candidates = {SPHEREMESH_SOURCE_DIR "/data/meshes/camel.off",
                  SPHEREMESH_SHARED_MESHES "/camel-reference-4040.obj"};
  sm::TriangleMesh camel;
  std::string camelPath;
  for (const std::string& p : candidates) {
    camel = fixtures::readMesh(p);
    if (!camel.triangles.empty()) {
      camelPath = p;
      break;
    }
  }
  if (camel.triangles.empty()) {
    std::printf("skip: no camel mesh (scripts/quickstart.sh unpacks data/meshes/; or --mesh)\n");
    return 0;
  }

  vw::WindowSettings ws;
  ws.width = 64;
  ws.height = 64;
  ws.visible = false;
  ws.samples = 0;
  ws.vsync = false;
  ws.title = "bench_viewer";
  std::optional<vw::GlWindow> window;
  try {
    window.emplace(ws);
  } catch (const sm::Error& e) {
    std::printf("skip: %s\n", e.what());
    return 0;
  }
  vw::OffscreenTarget target(args.width, args.height);
  const vw::Viewport vp = target.size();
  const bool statistics = hasExtension("GL_ARB_pipeline_statistics_query");

  std::printf(
      "# bench_viewer: %dx%d offscreen, median of up to %d frames (clear + draw + "
      "glFinish), fewer where they would take over %g s\n",
      vp.width, vp.height, args.frames, args.budgetS);
  std::printf("# GL: %s; mesh %s (%zu triangles)%s\n", window->renderer().c_str(),
              camelPath.c_str(), camel.triangles.size(),
              statistics ? "" : "; no ARB_pipeline_statistics_query: invocations not counted");

  std::vector<sm::SphereMesh> models;
  for (size_t target : {10, 100, 1000}) models.push_back(buildWithPrimitives(camel, target));

  vw::MeshRenderer meshRenderer;
  meshRenderer.upload(camel);
  vw::MeshStyle meshStyle;  // the viewer's defaults: opacity 0.35, nearest layer only

  sm::Bounds bounds = sm::solidBounds(models.back());
  for (const glm::vec3& p : camel.positions)
    bounds = {glm::min(bounds.min, p), glm::max(bounds.max, p)};
  vw::Camera camera;
  vw::ViewOptions view;  // the viewer's default direction (yaw 30, pitch -20), fitted
  view.frame(camera, bounds, vp.aspect());

  if (args.section != "edit") {
    std::printf(
        "\n| scene | primitives | instances | frame, Mesa: median (min-max), frames | "
        "vertex invocations | fragment invocations | fragments passed | GPU estimate |\n");
    std::printf("|---|---|---|---|---|---|---|---|\n");
  }

  const double budgetMs = 1e3 * args.budgetS;
  target.bind();
  for (const sm::SphereMesh& model : models) {
    if (args.section == "edit") break;
    const size_t prims = primitiveCount(model);
    for (float blend : {0.0f, 1.0f}) {
      vw::SphereMeshView spheres;
      spheres.setMesh(model);
      spheres.style.blend = blend;
      for (bool withMesh : {false, true}) {
        auto frame = [&] {
          vw::clearViewport(vp, glm::vec4(0.15f, 0.16f, 0.19f, 1.0f));
          spheres.update(camera, vp);
          vw::Frame f = vw::makeFrame(camera, vp);
          spheres.draw(f);
          if (withMesh) meshRenderer.draw(f, meshStyle);
        };
        // The first frame samples and uploads (a still view does not re-sample after it); it
        // is counted, not timed.
        const auto [w, t] = measureScene(statistics, args.frames, budgetMs, frame);
        printRow(
            std::string(blend == 0.0f ? "boundary" : "structure") + (withMesh ? " + mesh" : ""),
            prims, spheres.instanceCount(), t, w);
      }
    }
  }

  // 100k boundary samples of the 1000-primitive model, as `spheremesh sample` writes them.
  if (args.section != "edit") {
    sm::Shape shape(models.back());
    std::vector<sm::SurfacePoint> samples = sm::sampleBoundary(shape, 100'000, 1);
    std::vector<glm::vec3> positions, normals;
    for (const sm::SurfacePoint& s : samples) {
      positions.push_back(s.position);
      normals.push_back(s.normal);
    }
    vw::PointRenderer points;
    points.upload(positions, normals);
    vw::PointStyle style;
    style.radius = vw::defaultSplatRadius(glm::length(bounds.max - bounds.min), positions.size());
    auto frame = [&] {
      vw::clearViewport(vp, glm::vec4(0.15f, 0.16f, 0.19f, 1.0f));
      points.draw(vw::makeFrame(camera, vp), style);
    };
    const auto [w, t] = measureScene(statistics, args.frames, budgetMs, frame);
    printRow("point cloud (splats)", 0, positions.size(), t, w);
  }

  // The editor's drag: every frame one sphere moves, the view re-samples the whole sphere-mesh
  // and re-uploads its instances (SphereMeshView::setMesh + update), then the frame is drawn.
  if (args.section == "scenes") return 0;
  std::printf(
      "\n| edit, boundary + mesh | primitives | instances | still frame | edit frame | "
      "re-sample + upload | of it, in glFinish | sampling alone (CPU) | upload alone (GL) "
      "|\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (const sm::SphereMesh& model : models) {
    vw::SphereMeshView spheres;
    spheres.setMesh(model);
    auto draw = [&] {
      vw::clearViewport(vp, glm::vec4(0.15f, 0.16f, 0.19f, 1.0f));
      spheres.update(camera, vp);
      vw::Frame f = vw::makeFrame(camera, vp);
      spheres.draw(f);
      meshRenderer.draw(f, meshStyle);
      glFinish();
    };
    auto t0 = Clock::now();
    draw();  // the first sampling and upload
    const double firstMs = msSince(t0);
    sm::SphereMesh edited = model;
    const float step = 0.002f * glm::length(bounds.max - bounds.min);
    // Still and edit frames alternate, so both see the same load on a shared machine.
    std::vector<double> stillMs, editMs, resampleMs, finishMs;
    const int pairs = framesWithin(args.frames, budgetMs, 2 * firstMs);
    const int warmUp = firstMs < 1000 ? 1 : 0;
    for (int i = 0; i < warmUp + pairs; ++i) {
      t0 = Clock::now();
      draw();
      double still = msSince(t0);
      // Back and forth, so the sampling keeps its size frame after frame.
      edited.spheres[0].center.x += (i % 2 ? -step : step);
      t0 = Clock::now();
      spheres.setMesh(edited);
      spheres.update(camera, vp);
      double cpu = msSince(t0);  // sampling, and the upload as far as the driver does it now
      glFinish();
      double resample = msSince(t0);
      draw();
      double edit = msSince(t0);
      if (i < warmUp) continue;
      stillMs.push_back(still);
      editMs.push_back(edit);
      resampleMs.push_back(resample);
      finishMs.push_back(resample - cpu);
    }
    // The two halves of a re-sample: the CPU sampling, and the upload of its instances.
    vw::SamplingSettings ss;
    ss.tolerance = spheres.tolerance();
    ss.thinRadius = spheres.thinRadius();
    ss.blendLow = 0.0f;
    ss.blendHigh = 0.1f;  // what SphereMeshView samples for at blend 0 (it keeps a slack)
    std::vector<double> sampleMs, uploadMs;
    std::vector<vw::SphereInstance> instances;
    vw::SphereRenderer renderer;
    const vw::Frame frame = vw::makeFrame(camera, vp);
    vw::SphereStyle style;
    style.thinRadius = spheres.thinRadius();
    for (int i = 0; i < 5; ++i) {
      t0 = Clock::now();
      instances = vw::sampleSphereMesh(edited, ss);
      sampleMs.push_back(msSince(t0));
      // Into a buffer the last frame drew from, as in the editor (the driver must not make
      // the upload wait for that draw: SphereRenderer orphans the buffer).
      // (A one-pixel scissor keeps that draw from costing a minute of software shading.)
      glEnable(GL_SCISSOR_TEST);
      glScissor(0, 0, 1, 1);
      renderer.draw(frame, style);
      glDisable(GL_SCISSOR_TEST);
      glFinish();
      t0 = Clock::now();
      renderer.upload(instances);
      glFinish();
      uploadMs.push_back(msSince(t0));
    }
    Stats still = summarize(stillMs), edit = summarize(editMs), resample = summarize(resampleMs);
    std::printf(
        "| | %zu | %s | %.1f ms | %.1f ms | %.1f ms (%.1f-%.1f), %d | %.1f ms | %.1f ms | "
        "%.1f ms |\n",
        primitiveCount(model), millions(spheres.instanceCount()).c_str(), still.median, edit.median,
        resample.median, resample.min, resample.max, resample.frames, summarize(finishMs).median,
        summarize(sampleMs).median, summarize(uploadMs).median);
    std::fflush(stdout);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(parse(argc, argv));
  } catch (const vw::OptionError& e) {
    std::fprintf(stderr, "bench_viewer: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_viewer: %s\n", e.what());
    return 1;
  }
}
