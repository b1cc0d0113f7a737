// libFuzzer harness: the subcommands' command lines (metrics, diff, plan, run-segment,
// join), parsed by the same bindings the program has. The bytes are split at NUL into up
// to 24 arguments after "hedcut"; a parse error (CLI::Error) is the expected outcome of
// bad arguments, and anything else a finding. The commands themselves are not run: they
// read and write files.
#include <functional>

#include "app/segments.h"
#include "app/subcommands.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::vector<std::string> args = hedcut::fuzz::commandLine(data, size);
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  CLI::App app{"fuzz", "hedcut"};
  // Held for as long as the parse: each holds the options its subcommand is bound to.
  const std::function<int()> commands[] = {
      hedcut::app::addMetricsCommand(app), hedcut::app::addDiffCommand(app), hedcut::app::addPlanCommand(app),
      hedcut::app::addRunSegmentCommand(app),
      hedcut::app::addJoinCommand(app)};
  app.require_subcommand(0, 1);
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::Error&) {
    return 0;
  }
  return 0;
}
