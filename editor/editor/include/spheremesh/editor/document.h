#pragma once
/// @file document.h
/// The editor's document: a sphere-mesh, the selected spheres and the target triangle mesh,
/// with every editing operation of the seed paper (section 4, Figure 2) and unbounded
/// undo/redo. GL-free: the window is a thin layer over this.
///
/// Undo keeps whole snapshots (sphere-mesh + selection) rather than commands: a sphere-mesh
/// of a few hundred spheres is a few kilobytes, and a snapshot restores bit for bit with no
/// inverse to get wrong. Selection changes alone are not undo steps, but each step restores
/// the selection it was made with.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "spheremesh/editor/fit.h"
#include "spheremesh/error.h"
#include "spheremesh/sphere_mesh.h"

namespace spheremesh::editor {

/// An operation that cannot apply to the current document (wrong selection, nothing to
/// undo, ...); what() says why in one line. The document is left unchanged.
class EditError : public Error {
 public:
  /// Builds an error whose what() is @p message.
  explicit EditError(const std::string& message) : Error(message) {}
};

/// What an undo step restores: the sphere-mesh and the selection (sphere indices, in the
/// order they were selected, no repeats).
struct EditState {
  SphereMesh mesh;                  ///< Canonical sphere-mesh (see canonicalize()).
  std::vector<uint32_t> selection;  ///< Selected spheres, in selection order.
};

/// The edited sphere-mesh with its history. Every operation either applies completely (one
/// undo step, canonical result, revision() bumped) or throws EditError and changes nothing.
class Document {
 public:
  /// An empty document.
  Document() = default;
  /// A document holding canonicalize(@p mesh) (validated: throws spheremesh::Error).
  explicit Document(const SphereMesh& mesh);

  /// Sets the target mesh used by collapse and autoCollapse (null: none, collapses fall back
  /// to interpolation). Not an undo step.
  void setTarget(std::shared_ptr<const FitTarget> target);
  /// The target, or null.
  const std::shared_ptr<const FitTarget>& target() const { return target_; }
  /// How collapses are fitted.
  FitSettings fitSettings;

  /// The current sphere-mesh (canonical).
  const SphereMesh& mesh() const { return state_.mesh; }
  /// The selected spheres, in selection order.
  const std::vector<uint32_t>& selection() const { return state_.selection; }
  /// The current state (mesh + selection).
  const EditState& state() const { return state_; }
  /// Bumped on every change of the mesh (operations, undo, redo, load), never on selection
  /// changes: a cheap "did the geometry change" test for views and background figures.
  uint64_t revision() const { return revision_; }
  /// Bumped on every change of the selection (and of the mesh).
  uint64_t selectionRevision() const { return selectionRevision_; }

  /// Replaces the selection by @p spheres (or adds them when @p add); throws EditError for an
  /// index out of range.
  void select(std::span<const uint32_t> spheres, bool add = false);
  /// Adds @p sphere to the selection, or removes it when selected (shift+click).
  void toggle(uint32_t sphere);
  /// Selects every sphere.
  void selectAll();
  /// Selects nothing.
  void clearSelection();

  /// Moves every selected sphere by @p delta.
  void translate(glm::vec3 delta);
  /// Moves the one selected sphere to @p center.
  void moveTo(glm::vec3 center);
  /// Sets the radius of every selected sphere to @p radius (>= 0).
  void setRadius(float radius);
  /// Multiplies the radius of every selected sphere by @p factor (>= 0).
  void scaleRadius(float factor);
  /// Adds @p delta to the radius of every selected sphere, clamped at 0.
  void addRadius(float delta);
  /// Collapses the selected spheres (two or more) into one, at the lowest index: centre and
  /// radius minimise their summed quadrics (fitGroup(); with no target, the mean sphere), the
  /// elements merge as collapseSpheres() merges them. Selects the merged sphere.
  void collapse();
  /// Duplicates each selected sphere into a new one (appended, offset by @p offset) joined to
  /// it by a segment; selects the new spheres (so a drag moves them next).
  void duplicate(glm::vec3 offset = glm::vec3(0.0f));
  /// For the two selected spheres, appends a sphere at their midpoint (+ @p offset) with their
  /// mean radius and a triangle joining the three; selects the new sphere.
  void addTriangle(glm::vec3 offset = glm::vec3(0.0f));
  /// Deletes the selected spheres with every element that uses them; selects nothing.
  void deleteSelected();
  /// Joins the two selected spheres by a segment or the three by a triangle.
  void connect();
  /// Removes the segment joining the two selected spheres or the triangle of the three.
  void disconnect();
  /// Continues the automatic SQEM collapse from the current state for @p count more collapses
  /// (autoCollapse(); needs a target). Returns how many were done; selects nothing.
  size_t autoCollapse(size_t count);
  /// Replaces the whole sphere-mesh (e.g. a file loaded), as one undo step labelled @p label.
  void replaceMesh(const SphereMesh& mesh, const std::string& label = "load");

  /// True when there is something to undo.
  bool canUndo() const { return !undo_.empty(); }
  /// True when there is something to redo.
  bool canRedo() const { return !redo_.empty(); }
  /// Label of the step undo() would revert ("" when none).
  std::string undoLabel() const { return undo_.empty() ? "" : undo_.back().label; }
  /// Label of the step redo() would reapply ("" when none).
  std::string redoLabel() const { return redo_.empty() ? "" : redo_.back().label; }
  /// Steps that can be undone.
  size_t undoDepth() const { return undo_.size(); }
  /// Steps that can be redone.
  size_t redoDepth() const { return redo_.size(); }
  /// Reverts the last step (mesh and selection exactly as before it); false when none.
  bool undo();
  /// Reapplies the last undone step; false when none.
  bool redo();

  /// Starts an interactive gesture (a drag): until endGesture(), translate() and the radius
  /// operations change the mesh without making undo steps; endGesture() makes one.
  void beginGesture(const std::string& label);
  /// Ends the gesture: one undo step when the mesh changed, none otherwise.
  void endGesture();
  /// Ends the gesture restoring the mesh as it was at beginGesture() (Esc during a drag).
  void cancelGesture();
  /// True while a gesture is open.
  bool inGesture() const { return gesture_; }

  /// True when the mesh differs from the one last marked saved (or loaded).
  bool modified() const { return stateId_ != savedStateId_; }
  /// Marks the current mesh as saved.
  void markSaved() { savedStateId_ = stateId_; }
  /// Writes the mesh to @p path in the format its extension names, atomically
  /// (writeSphereMesh()), and marks it saved. Throws spheremesh::Error naming the path.
  void save(const std::string& path);

 private:
  struct Entry {
    std::string label;
    EditState state;
    uint64_t stateId;
  };
  // Applies @p change to a copy of the state; on success the copy (canonicalised) becomes the
  // state and the old one an undo step (or, in a gesture, is simply replaced).
  template <typename Change>
  void apply(const std::string& label, Change&& change);
  void requireSelection(size_t least, const char* what) const;
  void changed();

  EditState state_;
  std::shared_ptr<const FitTarget> target_;
  std::vector<Entry> undo_, redo_;
  uint64_t revision_ = 0, selectionRevision_ = 0;
  uint64_t stateId_ = 0, savedStateId_ = 0, nextStateId_ = 1;
  bool gesture_ = false;
  Entry gestureStart_;
};

}  // namespace spheremesh::editor
