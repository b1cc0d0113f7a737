#pragma once
// hedcut's subcommands: `hedcut metrics` (quality and temporal-coherence figures as
// JSON) and `hedcut diff` (frame-diff of two stills or two clips, for regression tests).
#include <CLI/CLI.hpp>

#include <functional>

namespace hedcut::app {

// Adds the subcommand to `app`; after parsing, if it was chosen, `run` returns its exit
// code.
std::function<int()> addMetricsCommand(CLI::App& app);
std::function<int()> addDiffCommand(CLI::App& app);

}  // namespace hedcut::app
