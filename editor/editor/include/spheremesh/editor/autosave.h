#pragma once
/// @file autosave.h
/// The autosave/recovery file: after every edit the document is written, atomically, to
/// `<model>.autosave` (`.sphere-mesh` text), at most every interval seconds with the last
/// write never skipped, so a crash loses at most that interval; on start, an autosave that
/// differs from the model is offered for recovery.

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

#include "spheremesh/editor/document.h"

namespace spheremesh::editor {

/// Writes a document's mesh to its autosave file when it changed, throttled.
class Autosave {
 public:
  /// Autosaves to @p path, at most once per @p intervalSeconds (0: on every change).
  explicit Autosave(std::string path, double intervalSeconds = 0.5);

  /// The autosave path for a model file: @p modelPath + ".autosave".
  static std::string pathFor(const std::string& modelPath);

  /// Call after edits and once per frame: when @p doc has unsaved changes, writes them if they
  /// are not written yet and the interval has passed since the last write; when it has none
  /// (saved, or undone back to the file), removes the autosave. Returns true when it wrote.
  /// A failed write is reported in lastError() and retried on the next call.
  bool update(const Document& doc);
  /// Writes now if unsaved changes are unwritten (on exit, before a risky operation).
  bool flush(const Document& doc);
  /// Deletes the autosave file (after a save, or on a clean exit with nothing unsaved).
  void remove();
  /// The file written to.
  const std::string& path() const { return path_; }
  /// Number of writes so far.
  size_t writes() const { return writes_; }
  /// The last write's error ("" when it worked).
  const std::string& lastError() const { return lastError_; }

 private:
  bool write(const Document& doc);

  std::string path_;
  std::chrono::duration<double> interval_;
  std::chrono::steady_clock::time_point lastWrite_{};
  std::optional<uint64_t> writtenRevision_;
  bool everWritten_ = false;
  size_t writes_ = 0;
  std::string lastError_;
};

/// What findRecovery() found.
struct Recovery {
  std::string path;  ///< The autosave file.
  SphereMesh mesh;   ///< Its sphere-mesh.
};

/// The autosave of @p modelPath when it exists, reads as a sphere-mesh and differs from
/// @p current (the model as loaded); nothing otherwise (an unreadable autosave is ignored).
std::optional<Recovery> findRecovery(const std::string& modelPath, const SphereMesh& current);

}  // namespace spheremesh::editor
