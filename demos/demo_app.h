#pragma once
/// @file demo_app.h
/// The program around a demo scene (scenes.h): command line, headless run (per-frame timing,
/// final state hash, optional state file and offscreen screenshot) and the real-time window.

namespace spheremesh::demo {

/// Which demo program is running.
enum class Program { Cloth, Rigid };

/// Runs the demo program @p program with its command line; returns the exit status.
int runDemo(Program program, int argc, char** argv);

}  // namespace spheremesh::demo
