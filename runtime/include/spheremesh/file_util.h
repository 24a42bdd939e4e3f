#pragma once
/// @file file_util.h
/// Whole-file reading with clear errors, and atomic writing (temporary file, then rename), so a
/// failed write never leaves a partial file nor damages an existing one.

#include <string>

namespace spheremesh {

/// Reads all of @p path; throws spheremesh::Error ("<path>: no such file", "<path>: is a
/// directory", "<path>: cannot read: <reason>") on failure. @p maxBytes guards against absurd
/// inputs (throws when the file is larger).
std::string readFile(const std::string& path, size_t maxBytes = size_t(1) << 32);

/// Writes @p bytes to @p path atomically: to a temporary in the same folder, flushed, then
/// renamed over @p path. On any failure the temporary is removed, @p path is untouched, and
/// spheremesh::Error names the problem.
void writeFileAtomically(const std::string& path, const std::string& bytes);

/// Lower-case extension of @p path without the dot ("obj" for "a/B.OBJ"), or "" when none.
std::string fileExtension(const std::string& path);

}  // namespace spheremesh
