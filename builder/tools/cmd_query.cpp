// spheremesh query: exact point and ray queries against a sphere-mesh, for scripting and for
// cross-checking against other tools. The whole input file is parsed before anything is printed,
// so a bad line gives one error (file:line) and no partial output.
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "cli.h"
#include "spheremesh/error.h"
#include "spheremesh/file_util.h"
#include "spheremesh/raycast.h"
#include "spheremesh/shape.h"
#include "spheremesh/sphere_mesh_io.h"

namespace spheremesh::cli {
namespace {

const char* kHelp =
    "usage: spheremesh query MODEL (--points FILE | --rays FILE) [--json]\n"
    "\n"
    "Exact queries against the sphere-mesh MODEL (.sphere-mesh, .ply, .gltf, .glb).\n"
    "\n"
    "  --points FILE  one 'x y z' per line; prints per point: signed distance (negative\n"
    "                 inside), closest boundary point, outward normal there, primitive index\n"
    "  --rays FILE    one 'ox oy oz dx dy dz' per line (direction of any non-zero length);\n"
    "                 prints per ray: hit distance along the unit direction, hit point,\n"
    "                 outward normal, primitive index and 'enter' or 'exit' (a ray starting\n"
    "                 inside reports where it leaves the solid), or 'miss'\n"
    "  --json         one JSON object on stdout instead of the table\n"
    "\n"
    "Blank lines and lines starting with '#' are skipped; output lines follow input lines.\n"
    "Exit status: 0 done, 1 unreadable model or input (FILE:LINE: reason on stderr), 2 usage.\n";

// The numbers of each data line of @p path, exactly @p want per line (throws Error naming
// file:line otherwise).
struct Row {
  size_t line;
  std::vector<float> v;
};

std::vector<Row> readRows(const std::string& path, size_t want, const char* what) {
  // readFile names the problem (no such file, a directory, unreadable) as every command does.
  std::istringstream in(readFile(path));
  std::vector<Row> rows;
  std::string line;
  for (size_t lineNo = 1; std::getline(in, line); ++lineNo) {
    size_t start = line.find_first_not_of(" \t\r");
    if (start == std::string::npos || line[start] == '#') continue;
    std::vector<float> row;
    const char* p = line.c_str() + start;
    for (;;) {
      while (*p == ' ' || *p == '\t' || *p == '\r' || *p == ',') ++p;
      if (*p == '\0') break;
      char* end = nullptr;
      errno = 0;
      float v = std::strtof(p, &end);
      if (end == p) {
        std::string token(p, std::strcspn(p, " \t\r,"));
        throw Error(path + ":" + std::to_string(lineNo) + ": '" + token + "' is not a number");
      }
      if (!std::isfinite(v) || errno == ERANGE)
        throw Error(path + ":" + std::to_string(lineNo) + ": number out of range or not finite");
      row.push_back(v);
      p = end;
    }
    if (row.size() != want)
      throw Error(path + ":" + std::to_string(lineNo) + ": expected " + std::to_string(want) +
                  " numbers (" + what + "), got " + std::to_string(row.size()));
    if (want == 6 && row[3] == 0.0f && row[4] == 0.0f && row[5] == 0.0f)
      throw Error(path + ":" + std::to_string(lineNo) + ": the ray direction is zero");
    rows.push_back({lineNo, std::move(row)});
  }
  return rows;
}

int run(const std::vector<std::string>& argv) {
  Args args(argv, {"--json"}, {"--points", "--rays"});
  const char* usage = "spheremesh query MODEL (--points FILE | --rays FILE) [--json]";
  args.expectPositionals(1, 1, usage);
  const bool points = args.value("--points").has_value(), rays = args.value("--rays").has_value();
  if (points == rays)
    throw UsageError(std::string("give exactly one of --points and --rays; usage: ") + usage);
  const bool json = args.has("--json");
  const std::string model = args.positionals()[0];
  const std::string input = points ? *args.value("--points") : *args.value("--rays");
  // Parse everything first (input errors before the possibly slower model compile).
  const auto rows = readRows(input, points ? 3 : 6, points ? "x y z" : "ox oy oz dx dy dz");
  const Shape shape(readSphereMesh(model));

  std::string out;
  char buf[256];
  if (json) out += "{\"model\": " + jsonString(model) + ", \"results\": [";
  for (size_t i = 0; i < rows.size(); ++i) {
    const std::vector<float>& r = rows[i].v;
    if (json && i) out += ", ";
    if (points) {
      ShapeClosest c = shape.closest({r[0], r[1], r[2]});
      if (json)
        std::snprintf(buf, sizeof buf,
                      "{\"distance\": %.9g, \"closest\": [%.9g, %.9g, %.9g], "
                      "\"normal\": [%.9g, %.9g, %.9g], \"primitive\": %u}",
                      c.distance, c.point.x, c.point.y, c.point.z, c.normal.x, c.normal.y,
                      c.normal.z, c.primitive);
      else
        std::snprintf(buf, sizeof buf, "%.9g  %.9g %.9g %.9g  %.9g %.9g %.9g  %u\n", c.distance,
                      c.point.x, c.point.y, c.point.z, c.normal.x, c.normal.y, c.normal.z,
                      c.primitive);
      out += buf;
      continue;
    }
    const glm::vec3 d(r[3], r[4], r[5]);
    std::optional<RayHit> h = raycast(shape, Ray{{r[0], r[1], r[2]}, d});
    if (!h) {
      out += json ? "{\"hit\": false}" : "miss\n";
      continue;
    }
    if (json)
      std::snprintf(buf, sizeof buf,
                    "{\"hit\": true, \"distance\": %.9g, \"point\": [%.9g, %.9g, %.9g], "
                    "\"normal\": [%.9g, %.9g, %.9g], \"primitive\": %u, \"exit\": %s}",
                    h->distance, h->point.x, h->point.y, h->point.z, h->normal.x, h->normal.y,
                    h->normal.z, h->primitive, h->exit ? "true" : "false");
    else
      std::snprintf(buf, sizeof buf, "%.9g  %.9g %.9g %.9g  %.9g %.9g %.9g  %u %s\n", h->distance,
                    h->point.x, h->point.y, h->point.z, h->normal.x, h->normal.y, h->normal.z,
                    h->primitive, h->exit ? "exit" : "enter");
    out += buf;
  }
  if (json) out += "]}\n";
  std::fwrite(out.data(), 1, out.size(), stdout);
  return 0;
}

Register reg({"query", "exact signed distances and ray hits against a sphere-mesh", kHelp, run});

}  // namespace
}  // namespace spheremesh::cli
