// The autosave/recovery file (autosave.h).
#include "spheremesh/editor/autosave.h"

#include <cstdio>
#include <exception>
#include <filesystem>
#include <utility>

#include "spheremesh/file_util.h"
#include "spheremesh/sphere_mesh_io.h"

namespace spheremesh::editor {

Autosave::Autosave(std::string path, double intervalSeconds)
    : path_(std::move(path)), interval_(intervalSeconds) {}

std::string Autosave::pathFor(const std::string& modelPath) {
  return modelPath + ".autosave";
}

bool Autosave::write(const Document& doc) {
  try {
    // Text regardless of the model's format: small, readable, exact (shortest round-trip
    // floats), and recognised by content when read back.
    writeFileAtomically(path_, formatSphereMeshText(doc.mesh()));
  } catch (const std::exception& e) {
    lastError_ = e.what();
    return false;
  }
  lastError_.clear();
  writtenRevision_ = doc.revision();
  lastWrite_ = std::chrono::steady_clock::now();
  everWritten_ = true;
  ++writes_;
  return true;
}

bool Autosave::update(const Document& doc) {
  if (!doc.modified()) {
    // The saved (or loaded) file is the state again: nothing to recover.
    if (writtenRevision_) remove();
    return false;
  }
  if (writtenRevision_ == doc.revision()) return false;
  if (everWritten_ && std::chrono::steady_clock::now() - lastWrite_ < interval_) return false;
  return write(doc);
}

bool Autosave::flush(const Document& doc) {
  if (!doc.modified() || writtenRevision_ == doc.revision()) return false;
  return write(doc);
}

void Autosave::remove() {
  std::error_code ec;
  std::filesystem::remove(path_, ec);
  writtenRevision_.reset();
  everWritten_ = false;
}

std::optional<Recovery> findRecovery(const std::string& modelPath, const SphereMesh& current) {
  const std::string path = Autosave::pathFor(modelPath);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return std::nullopt;
  try {
    Recovery r{path, readSphereMesh(path)};
    if (formatSphereMeshText(canonicalize(r.mesh)) == formatSphereMeshText(canonicalize(current)))
      return std::nullopt;
    return r;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace spheremesh::editor
