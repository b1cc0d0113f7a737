#pragma once
// A long clip over many machines (docs/segments.md): `hedcut plan` cuts it into segments
// at scene cuts or key frames and writes a manifest, a Slurm job-array script and the
// GNU parallel command; `hedcut run-segment` converts one segment (its warm-up frames
// first, unwritten) into a part; `hedcut join` checks every part and joins them by
// stream copy, with the input's audio taken once, whole.
#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

namespace hedcut::app {

// Each adds its subcommand to `app`; after parsing, if it was chosen, the function
// returned runs it and gives its exit code (-1 when another command was chosen).
std::function<int()> addPlanCommand(CLI::App& app);
std::function<int()> addRunSegmentCommand(CLI::App& app);
std::function<int()> addJoinCommand(CLI::App& app);

}  // namespace hedcut::app
