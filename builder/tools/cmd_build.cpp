// spheremesh build: triangle mesh in, sphere-mesh out (SQEM collapse), with an optional exact
// assessment of the result against the input.
#include <cstdio>

#include "cli.h"
#include "report.h"
#include "spheremesh/assessment.h"
#include "spheremesh/builder.h"
#include "spheremesh/error.h"
#include "spheremesh/mesh_input.h"
#include "spheremesh/optimize.h"
#include "spheremesh/sphere_mesh_io.h"

namespace spheremesh::cli {
namespace {

const char* kHelp =
    "usage: spheremesh build INPUT -o OUTPUT [options]\n"
    "\n"
    "Builds a sphere-mesh from a triangle mesh by spherical-quadric (SQEM) collapse (Thiery,\n"
    "Guy, Boubekeur 2013). INPUT: OBJ, OFF, PLY, STL, glTF or GLB. OUTPUT: .sphere-mesh, .ply,\n"
    ".gltf or .glb (by extension); a glTF output also carries INPUT as its render mesh.\n"
    "\n"
    "  -o, --output FILE   where to write the sphere-mesh (required)\n"
    "  --spheres N         stop when N spheres remain\n"
    "  --eps E             proximity pairs closer than E x bbox diagonal (default 0.04)\n"
    "  --max-error X       stop before a collapse costing more than X (relative quadric error)\n"
    "  --predecimate F     first decimate the input to about F faces (OpenMesh quadric)\n"
    "  --no-radius-bound   do not cap radii by the per-vertex bound\n"
    "  --optimize          after SQEM, optimise connectivity, centres and radii on the measured\n"
    "                      two-sided distance (collapse from 2x the target with measured cost,\n"
    "                      a topology search of element and split-merge moves, continuous\n"
    "                      fit); never worse than SQEM alone\n"
    "  --max-hausdorff P   the fewest spheres whose two-sided Hausdorff distance stays under\n"
    "                      P percent of the bounding-box diagonal (implies --optimize)\n"
    "  --seed S            seed of the optimiser's samples (default 1)\n"
    "  --assess            measure the result against INPUT (two-sided Hausdorff)\n"
    "  --samples N         samples each way for --assess (default 100000)\n"
    "  --ascii             write PLY as ASCII\n"
    "  --json              print the report as one JSON object\n"
    "\n"
    "Without --spheres or --max-error the build stops at 64 spheres (about the seed paper's\n"
    "automatic resolution); --spheres 1 collapses until no candidate pair is left.\n";

int run(const std::vector<std::string>& argv) {
  std::vector<std::string> args = argv;
  for (auto& a : args)
    if (a == "-o") a = "--output";
  Args parsed(args, {"--assess", "--no-radius-bound", "--ascii", "--json", "--optimize"},
              {"--output", "--spheres", "--eps", "--max-error", "--predecimate", "--samples",
               "--max-hausdorff", "--seed"});
  parsed.expectPositionals(1, 1, "spheremesh build INPUT -o OUTPUT [options]");
  auto output = parsed.value("--output");
  if (!output) throw UsageError("missing -o OUTPUT");
  formatFromPath(*output);  // an unknown output extension fails before the build
  const std::string& input = parsed.positionals()[0];

  BuildSettings settings;
  if (auto n = parsed.count("--spheres")) {
    if (*n == 0) throw UsageError("--spheres must be at least 1");
    settings.targetSpheres = static_cast<size_t>(*n);
  }
  if (auto e = parsed.number("--eps")) {
    if (*e < 0 || *e > 1) throw UsageError("--eps must be between 0 and 1");
    settings.eps = *e;
  }
  if (auto x = parsed.number("--max-error")) {
    if (*x < 0) throw UsageError("--max-error must be >= 0");
    settings.maxError = *x;
  }
  if (settings.targetSpheres == 0 && settings.maxError < 0) settings.targetSpheres = 64;
  if (auto f = parsed.count("--predecimate")) settings.predecimateFaces = static_cast<size_t>(*f);
  if (parsed.has("--no-radius-bound")) settings.radiusBound = false;
  size_t samples = 100000;
  if (auto s = parsed.count("--samples")) {
    if (*s == 0) throw UsageError("--samples must be at least 1");
    samples = static_cast<size_t>(*s);
  }
  const bool json = parsed.has("--json");
  OptimizeSettings optimizeSettings;
  bool optimize = parsed.has("--optimize");
  if (auto h = parsed.number("--max-hausdorff")) {
    if (!(*h > 0)) throw UsageError("--max-hausdorff must be > 0");
    optimizeSettings.maxHausdorffPercent = *h;
    optimize = true;
  }
  if (auto s = parsed.count("--seed")) optimizeSettings.seed = static_cast<uint64_t>(*s);

  InputOptions inputOptions;
  inputOptions.prepare = false;  // the builder prepares (and reports it) itself
  TriangleMesh mesh = readTriangleMesh(input, inputOptions);

  BuildResult result;
  OptimizeResult optimized;
  {
    ProgressBar bar("building");
    BuildCallbacks callbacks;
    callbacks.progress = [&](float f) { bar.update(f); };
    if (optimize) {
      optimized = buildOptimized(mesh, settings, optimizeSettings);
      result = optimized.build;
      bar.update(1.0f);
    } else {
      try {
        result = buildSphereMesh(mesh, settings, callbacks);
      } catch (const Error& e) {
        throw Error(input + ": " + e.what());  // the builder does not know the file's name
      }
    }
  }
  WriteOptions writeOptions;
  writeOptions.binaryPly = !parsed.has("--ascii");
  writeOptions.durationSeconds = result.report.totalMs / 1000.0;
  // A glTF output carries the input as its render mesh, beside the collision proxy.
  writeOptions.renderMesh = &mesh;
  writeSphereMesh(result.mesh, *output, writeOptions);

  const BuildReport& r = result.report;
  const bool inverse = optimizeSettings.maxHausdorffPercent > 0.0;
  // Not an error (the file holds the best result found), but not what was asked: said on
  // stderr, even with --json, so that a script sees it.
  if (inverse && !optimized.optimize.boundMet)
    std::fprintf(stderr,
                 "warning: no sphere-mesh found under %g%% (two-sided, of the diagonal); wrote "
                 "the best found: %.2f%% / %.2f%% with %zu spheres\n",
                 optimizeSettings.maxHausdorffPercent, optimized.optimize.abPercent,
                 optimized.optimize.baPercent, r.counts.spheres);
  AssessmentResult quality;
  if (parsed.has("--assess")) {
    AssessmentSettings as;
    as.meshSamples = as.boundarySamples = samples;
    as.threads = 0;
    quality = assess(mesh, result.mesh, as);
  }
  if (json) {
    std::printf(
        "{\"input\": %s, \"output\": %s, \"input_vertices\": %zu, \"input_faces\": %zu, "
        "\"prepared_faces\": %zu, \"spheres\": %zu, \"segments\": %zu, \"triangles\": %zu, "
        "\"isolated_spheres\": %zu, \"stop_reason\": %s, \"time_ms\": %.3f, "
        "\"final_error_relative\": %.9g",
        jsonString(input).c_str(), jsonString(*output).c_str(), r.inputVertices, r.inputFaces,
        r.preparedFaces, r.counts.spheres, r.counts.segments, r.counts.triangles, r.counts.isolated,
        jsonString(toString(r.stopReason)).c_str(), r.totalMs, r.finalErrorRelative);
    if (optimize) {
      const OptimizeReport& o = optimized.optimize;
      std::printf(
          ", \"optimize\": {\"start_spheres\": %zu, \"collapses\": %zu, "
          "\"connectivity_moves\": %zu, \"kept_sqem\": %s, \"sqem_ab_percent\": %.4f, "
          "\"sqem_ba_percent\": %.4f, \"ab_percent\": %.4f, \"ba_percent\": %.4f, "
          "\"time_ms\": %.3f",
          o.startSpheres, o.collapses, o.connectivityMoves, o.keptSqem ? "true" : "false",
          o.sqemAbPercent, o.sqemBaPercent, o.abPercent, o.baPercent, o.optimizeMs);
      if (inverse)
        std::printf(", \"max_hausdorff_percent\": %.4f, \"bound_met\": %s",
                    optimizeSettings.maxHausdorffPercent, o.boundMet ? "true" : "false");
      std::printf("}");
    }
    if (parsed.has("--assess"))
      std::printf(", \"assessment\": %s", assessmentJson(quality).c_str());
    std::printf("}\n");
    return 0;
  }
  std::printf("input      %s: %zu vertices, %zu faces", input.c_str(), r.inputVertices,
              r.inputFaces);
  if (r.preparedFaces != r.inputFaces || r.preparedVertices != r.inputVertices)
    std::printf(" (%zu vertices, %zu faces after preparation)", r.preparedVertices,
                r.preparedFaces);
  std::printf("\n");
  if (!r.note.empty()) std::printf("note       %s\n", r.note.c_str());
  std::printf("built      %zu spheres, %zu segments, %zu triangles (%zu isolated spheres)\n",
              r.counts.spheres, r.counts.segments, r.counts.triangles, r.counts.isolated);
  std::printf("stopped    %s after %zu collapses\n", toString(r.stopReason), r.collapses);
  std::printf("time       %.1f ms (prepare %.1f, set-up %.1f, collapse %.1f, output %.1f)\n",
              r.totalMs, r.prepareMs, r.setupMs, r.collapseMs, r.outputMs);
  if (optimize) {
    const OptimizeReport& o = optimized.optimize;
    std::printf("optimized  from %zu spheres: %zu measured collapses, %zu topology moves%s\n",
                o.startSpheres, o.collapses, o.connectivityMoves,
                o.keptSqem ? " (SQEM alone was better: kept)" : "");
    std::printf("           check %.2f%% / %.2f%% (SQEM alone %.2f%% / %.2f%%)\n", o.abPercent,
                o.baPercent, o.sqemAbPercent, o.sqemBaPercent);
    if (inverse && o.boundMet)
      std::printf("bound      under %g%%: %zu sphere%s\n", optimizeSettings.maxHausdorffPercent,
                  r.counts.spheres, r.counts.spheres == 1 ? "" : "s");
  }
  std::printf("wrote      %s\n", output->c_str());
  if (parsed.has("--assess")) {
    std::printf("accuracy   (%zu samples each way)\n", samples);
    printAssessment(quality);
  }
  return 0;
}

Register reg({"build", "build a sphere-mesh from a triangle mesh (SQEM collapse)", kHelp, run});

}  // namespace
}  // namespace spheremesh::cli
