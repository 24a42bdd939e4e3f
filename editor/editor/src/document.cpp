// The editor's document: operations on the selected spheres as whole-state transitions, with
// snapshot undo (see document.h for why snapshots).
#include "spheremesh/editor/document.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <glm/geometric.hpp>

#include "spheremesh/collapse.h"
#include "spheremesh/sphere_mesh_io.h"

namespace spheremesh::editor {
namespace {

std::string list(const std::vector<uint32_t>& v) {
  std::string s;
  for (uint32_t i : v) s += (s.empty() ? "" : ", ") + std::to_string(i);
  return s;
}

bool sameSet(std::vector<uint32_t> a, std::vector<uint32_t> b) {
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  return a == b;
}

// Drops sphere @p removed and every element that uses it; higher indices shift down.
void eraseSphere(SphereMesh& m, uint32_t removed) {
  auto uses = [&](std::initializer_list<uint32_t> ids) {
    return std::find(ids.begin(), ids.end(), removed) != ids.end();
  };
  auto remap = [&](uint32_t v) { return v > removed ? v - 1 : v; };
  std::erase_if(m.segments, [&](const Segment& s) { return uses({s.a, s.b}); });
  std::erase_if(m.triangles, [&](const Triangle& t) { return uses({t.a, t.b, t.c}); });
  for (Segment& s : m.segments) s = {remap(s.a), remap(s.b)};
  for (Triangle& t : m.triangles) t = {remap(t.a), remap(t.b), remap(t.c)};
  m.spheres.erase(m.spheres.begin() + removed);
}

}  // namespace

Document::Document(const SphereMesh& mesh) {
  state_.mesh = canonicalize(mesh);
  validateOrThrow(state_.mesh);
}

void Document::setTarget(std::shared_ptr<const FitTarget> target) {
  target_ = std::move(target);
}

void Document::changed() {
  ++revision_;
  ++selectionRevision_;
}

template <typename Change>
void Document::apply(const std::string& label, Change&& change) {
  EditState next = state_;
  change(next);
  next.mesh = canonicalize(next.mesh);
  if (auto issue = validate(next.mesh)) throw EditError(label + ": " + issue->message);
  if (!gesture_) {
    undo_.push_back({label, std::move(state_), stateId_});
    redo_.clear();
  }
  state_ = std::move(next);
  stateId_ = nextStateId_++;
  changed();
}

void Document::requireSelection(size_t least, const char* what) const {
  if (state_.selection.size() < least)
    throw EditError(std::string(what) + " needs " + std::to_string(least) + " selected sphere" +
                    (least == 1 ? "" : "s") + ", " + std::to_string(state_.selection.size()) +
                    " selected");
}

void Document::select(std::span<const uint32_t> spheres, bool add) {
  for (uint32_t i : spheres)
    if (i >= state_.mesh.spheres.size())
      throw EditError("select: sphere " + std::to_string(i) + " out of range (" +
                      std::to_string(state_.mesh.spheres.size()) + " spheres)");
  if (!add) state_.selection.clear();
  for (uint32_t i : spheres)
    if (std::find(state_.selection.begin(), state_.selection.end(), i) == state_.selection.end())
      state_.selection.push_back(i);
  ++selectionRevision_;
}

void Document::toggle(uint32_t sphere) {
  auto it = std::find(state_.selection.begin(), state_.selection.end(), sphere);
  if (it != state_.selection.end()) {
    state_.selection.erase(it);
    ++selectionRevision_;
  } else {
    select(std::span<const uint32_t>(&sphere, 1), true);
  }
}

void Document::selectAll() {
  state_.selection.resize(state_.mesh.spheres.size());
  for (uint32_t i = 0; i < state_.selection.size(); ++i) state_.selection[i] = i;
  ++selectionRevision_;
}

void Document::clearSelection() {
  state_.selection.clear();
  ++selectionRevision_;
}

void Document::translate(glm::vec3 delta) {
  requireSelection(1, "move");
  if (!std::isfinite(delta.x + delta.y + delta.z)) throw EditError("move: offset not finite");
  apply("move", [&](EditState& s) {
    for (uint32_t i : s.selection) s.mesh.spheres[i].center += delta;
  });
}

void Document::moveTo(glm::vec3 center) {
  if (state_.selection.size() != 1)
    throw EditError("move to needs exactly 1 selected sphere, " +
                    std::to_string(state_.selection.size()) + " selected");
  apply("move to", [&](EditState& s) { s.mesh.spheres[s.selection[0]].center = center; });
}

void Document::setRadius(float radius) {
  requireSelection(1, "radius");
  if (!(radius >= 0.0f) || !std::isfinite(radius))
    throw EditError("radius: " + std::to_string(radius) + " is not a radius (>= 0)");
  apply("radius", [&](EditState& s) {
    for (uint32_t i : s.selection) s.mesh.spheres[i].radius = radius;
  });
}

void Document::scaleRadius(float factor) {
  requireSelection(1, "radius");
  if (!(factor >= 0.0f) || !std::isfinite(factor))
    throw EditError("radius: scale factor must be >= 0");
  apply("radius", [&](EditState& s) {
    for (uint32_t i : s.selection) s.mesh.spheres[i].radius *= factor;
  });
}

void Document::addRadius(float delta) {
  requireSelection(1, "radius");
  if (!std::isfinite(delta)) throw EditError("radius: change not finite");
  apply("radius", [&](EditState& s) {
    for (uint32_t i : s.selection)
      s.mesh.spheres[i].radius = std::max(0.0f, s.mesh.spheres[i].radius + delta);
  });
}

void Document::collapse() {
  requireSelection(2, "collapse");
  apply("collapse", [&](EditState& s) {
    // Sorted, so the fit sums in index order and equals the automatic collapse of the pair.
    std::vector<uint32_t> group = s.selection;
    std::sort(group.begin(), group.end());
    Sphere merged;
    if (target_) {
      const SqemMinimum m =
          fitGroup(*target_, s.mesh, sphereQuadrics(*target_, s.mesh), group, fitSettings);
      merged = {glm::vec3(m.center), static_cast<float>(m.radius)};
    } else {
      // No quadrics without a target: the mean sphere is the neutral choice.
      glm::dvec3 c(0.0);
      double r = 0.0;
      for (uint32_t i : group)
        c += glm::dvec3(s.mesh.spheres[i].center), r += s.mesh.spheres[i].radius;
      merged = {glm::vec3(c / double(group.size())), float(r / double(group.size()))};
    }
    // Merge the others into the lowest one, highest first so lower indices stay put.
    const uint32_t kept = group[0];
    for (size_t k = group.size() - 1; k >= 1; --k)
      s.mesh = collapseSpheres(s.mesh, kept, group[k], merged);
    s.selection = {kept};
  });
}

void Document::duplicate(glm::vec3 offset) {
  requireSelection(1, "duplicate");
  apply("duplicate", [&](EditState& s) {
    std::vector<uint32_t> created;
    for (uint32_t i : s.selection) {
      const uint32_t k = static_cast<uint32_t>(s.mesh.spheres.size());
      Sphere copy = s.mesh.spheres[i];
      copy.center += offset;
      s.mesh.spheres.push_back(copy);
      s.mesh.segments.push_back({i, k});
      created.push_back(k);
    }
    s.selection = created;
  });
}

void Document::addTriangle(glm::vec3 offset) {
  if (state_.selection.size() != 2)
    throw EditError("triangle needs exactly 2 selected spheres, " +
                    std::to_string(state_.selection.size()) + " selected");
  apply("triangle", [&](EditState& s) {
    const uint32_t a = s.selection[0], b = s.selection[1];
    const Sphere& sa = s.mesh.spheres[a];
    const Sphere& sb = s.mesh.spheres[b];
    const uint32_t k = static_cast<uint32_t>(s.mesh.spheres.size());
    s.mesh.spheres.push_back(
        {0.5f * (sa.center + sb.center) + offset, 0.5f * (sa.radius + sb.radius)});
    s.mesh.triangles.push_back({a, b, k});
    s.selection = {k};
  });
}

void Document::deleteSelected() {
  requireSelection(1, "delete");
  apply("delete", [&](EditState& s) {
    std::vector<uint32_t> doomed = s.selection;
    std::sort(doomed.begin(), doomed.end(), std::greater<>());
    for (uint32_t i : doomed) eraseSphere(s.mesh, i);
    s.selection.clear();
  });
}

void Document::connect() {
  const std::vector<uint32_t>& sel = state_.selection;
  if (sel.size() != 2 && sel.size() != 3)
    throw EditError("connect needs 2 (segment) or 3 (triangle) selected spheres, " +
                    std::to_string(sel.size()) + " selected");
  const Counts before = countElements(state_.mesh);
  SphereMesh probe = state_.mesh;
  if (sel.size() == 2)
    probe.segments.push_back({sel[0], sel[1]});
  else
    probe.triangles.push_back({sel[0], sel[1], sel[2]});
  const Counts after = countElements(canonicalize(probe));
  if (after.segments == before.segments && after.triangles == before.triangles)
    throw EditError("connect: spheres " + list(sel) + " are already joined");
  apply(sel.size() == 2 ? "connect segment" : "connect triangle",
        [&](EditState& s) { s.mesh = probe; });
}

void Document::disconnect() {
  const std::vector<uint32_t>& sel = state_.selection;
  if (sel.size() != 2 && sel.size() != 3)
    throw EditError("disconnect needs 2 (segment) or 3 (triangle) selected spheres, " +
                    std::to_string(sel.size()) + " selected");
  SphereMesh m = state_.mesh;
  size_t removed = 0;
  if (sel.size() == 2)
    removed = std::erase_if(m.segments, [&](const Segment& s) { return sameSet({s.a, s.b}, sel); });
  else
    removed = std::erase_if(m.triangles, [&](const Triangle& t) {
      return sameSet({t.a, t.b, t.c}, sel);
    });
  if (removed == 0)
    throw EditError(std::string("disconnect: no ") + (sel.size() == 2 ? "segment" : "triangle") +
                    " joins spheres " + list(sel));
  apply(sel.size() == 2 ? "disconnect segment" : "disconnect triangle",
        [&](EditState& s) { s.mesh = m; });
}

size_t Document::autoCollapse(size_t count) {
  if (!target_) throw EditError("auto collapse needs a target mesh (--mesh)");
  if (count == 0) return 0;
  AutoCollapseResult r = editor::autoCollapse(*target_, state_.mesh, count, fitSettings);
  if (r.collapses == 0) throw EditError("auto collapse: no candidate pair left");
  apply("auto " + std::to_string(r.collapses), [&](EditState& s) {
    s.mesh = std::move(r.mesh);
    s.selection.clear();
  });
  return r.collapses;
}

void Document::replaceMesh(const SphereMesh& mesh, const std::string& label) {
  validateOrThrow(mesh);
  apply(label, [&](EditState& s) {
    s.mesh = mesh;
    s.selection.clear();
  });
}

bool Document::undo() {
  if (gesture_) endGesture();
  if (undo_.empty()) return false;
  Entry e = std::move(undo_.back());
  undo_.pop_back();
  redo_.push_back({e.label, std::move(state_), stateId_});
  state_ = std::move(e.state);
  stateId_ = e.stateId;
  changed();
  return true;
}

bool Document::redo() {
  if (gesture_) endGesture();
  if (redo_.empty()) return false;
  Entry e = std::move(redo_.back());
  redo_.pop_back();
  undo_.push_back({e.label, std::move(state_), stateId_});
  state_ = std::move(e.state);
  stateId_ = e.stateId;
  changed();
  return true;
}

void Document::beginGesture(const std::string& label) {
  if (gesture_) endGesture();
  gestureStart_ = {label, state_, stateId_};
  gesture_ = true;
}

void Document::endGesture() {
  if (!gesture_) return;
  gesture_ = false;
  if (stateId_ == gestureStart_.stateId) return;  // nothing changed: no step
  undo_.push_back(std::move(gestureStart_));
  redo_.clear();
}

void Document::cancelGesture() {
  if (!gesture_) return;
  gesture_ = false;
  if (stateId_ == gestureStart_.stateId) return;
  state_ = std::move(gestureStart_.state);
  stateId_ = gestureStart_.stateId;
  changed();
}

void Document::save(const std::string& path) {
  writeSphereMesh(state_.mesh, path);
  markSaved();
}

}  // namespace spheremesh::editor
