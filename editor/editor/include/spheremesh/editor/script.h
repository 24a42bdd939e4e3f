#pragma once
/// @file script.h
/// Editing scripts: one operation per line, so a tweaking session can be replayed headless,
/// reproduced and tested. The format (blank lines and `#` comments ignored, words separated
/// by blanks):
///
///     select I J ...        select these spheres (replacing the selection)
///     select+ I J ...       add them to the selection
///     select none | all     clear the selection / select every sphere
///     move DX DY DZ         translate the selected spheres
///     moveto X Y Z          move the one selected sphere's centre to (X, Y, Z)
///     radius R | *F | +D | -D   set, scale, grow or shrink the selected radii
///     collapse              collapse the selected spheres (2 or more) into one (SQEM fit)
///     duplicate [DX DY DZ]  duplicate the selected spheres, joined by segments, offset
///     triangle [DX DY DZ]   new sphere between the 2 selected (+ offset), joined by a triangle
///     delete                delete the selected spheres and their elements
///     connect | disconnect  add / remove the segment (2 selected) or triangle (3 selected)
///     auto N                N more automatic SQEM collapses from the current state
///     undo [N] | redo [N]   undo / redo N steps (default 1)
///     load PATH             replace the sphere-mesh by the file's (any format; one undo step)
///     save PATH             write the sphere-mesh (format by extension, atomically)
///     print                 print the counts (and the selection)
///     assess [SAMPLES]      print both Hausdorff distances to the target (default 20000)
///     expect KEY V ...      fail unless each holds: spheres, segments, triangles, selected
///                           (exact counts); a2b, b2a (Hausdorff in % of the diagonal, <= V)
///
/// Errors name the script and line: `edit.txt:7: collapse needs 2 selected spheres, 1 selected`.

#include <cstddef>
#include <cstdint>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "spheremesh/editor/document.h"

namespace spheremesh::editor {

/// One parsed line of a script.
struct ScriptCommand {
  int line = 0;                   ///< 1-based line number in the script.
  std::string verb;               ///< The operation word ("select+", "radius", ...).
  std::vector<std::string> args;  ///< Its words, checked by parseScript().
};

/// A parsed script.
struct Script {
  std::string name;                     ///< File name, prefixes every error.
  std::vector<ScriptCommand> commands;  ///< In order.
};

/// Parses @p text; throws spheremesh::Error "NAME:LINE: ..." for an unknown operation, a wrong
/// number of arguments or a word that is not a number where one is needed (the whole script is
/// checked before anything runs).
Script parseScript(std::string_view text, const std::string& name);

/// Reads and parses the script file at @p path (errors as readFile() and parseScript()).
Script readScript(const std::string& path);

/// How runScript() reports and measures.
struct ScriptSettings {
  std::ostream* out = nullptr;   ///< Where print and assess write (null: nowhere).
  size_t assessSamples = 20000;  ///< Default samples per side for assess and expect a2b/b2a.
  bool echo = false;             ///< Write each line before running it.
};

/// Runs @p script on @p doc, line by line; throws spheremesh::Error "NAME:LINE: ..." at the
/// first line that fails (the lines before it stay applied, each an undo step).
void runScript(Document& doc, const Script& script, const ScriptSettings& settings = {});

}  // namespace spheremesh::editor
