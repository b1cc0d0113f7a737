#include "app/segments.h"

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "app/console.h"
#include "app/convert.h"
#include "app/run_options.h"
#include "hedcut/errors.h"
#include "segments/segments.h"

namespace fs = std::filesystem;

namespace hedcut::app {

// --- hedcut plan ---------------------------------------------------------------------------

std::function<int()> addPlanCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "plan",
      "cut a clip into segments for many machines: writes DIR/manifest.json, a Slurm job-array script "
      "(DIR/hedcut.sbatch) and the GNU parallel command (DIR/parallel.sh); options after -- are the conversion's "
      "(hedcut run-segment passes them on)");
  using Opts = segments::PlanOptions;
  auto o = std::make_shared<Opts>();
  // One row an option (app/option_table.h), as the main command's.
  static const std::vector<OptionRow<Opts>> optionRows{
      plainRow<Opts>(kAll, [](auto& x) -> auto& { return x.input; }, [](CLI::App& c, auto& v) {
        return c.add_option("input", v, "the clip")->required();
      }),
      plainRow<Opts>(kAll, [](auto& x) -> auto& { return x.folder; }, [](CLI::App& c, auto& v) {
        return c.add_option("-o,--output", v, "the folder for the manifest, the scripts and the parts (default: INPUT.segments)");
      }),
      plainRow<Opts>(kAll, [](auto& x) -> auto& { return x.segments; }, [](CLI::App& c, auto& v) {
        return c.add_option("--segments", v, "how many segments")->check(range(1, 100000));
      }),
      plainRow<Opts>(kAll, [](auto& x) -> auto& { return x.segmentSeconds; }, [](CLI::App& c, auto& v) {
        return c.add_option("--segment-seconds", v, "or: segments of about this length")
      ->check(finite())->check(range(0.1, 1e7))->excludes(c.get_option("--segments"));
      }),
      plainRow<Opts>(kAll, [](auto& x) -> auto& { return x.warmup; }, [](CLI::App& c, auto& v) {
        return c.add_option("--warmup", v,
                  "frames before each segment stylised to prime its grid, not written (none at a scene cut)")
      ->check(range(0, 1000))->capture_default_str();
      }),
      plainRow<Opts>(kAll, [](auto& x) -> auto& { return x.fade; }, [](CLI::App& c, auto& v) {
        return c.add_option("--fade", v,
                  "frames over which each cut within a shot cross-fades from one segment's render to the next's "
                  "(0 = a hard cut)")
      ->check(range(0, 1000))->capture_default_str();
      }),
      plainRow<Opts>(kAll, [](auto& x) -> auto& { return x.crf; }, [](CLI::App& c, auto& v) {
        return c.add_option("--crf", v, "libx264 quality of every part")->check(range(0, 51))->capture_default_str();
      }),
      plainRow<Opts>(kAll, [](auto& x) -> auto& { return x.preset; }, [](CLI::App& c, auto& v) {
        return c.add_option("--x264-preset", v, "libx264 preset of every part")
      ->transform(oneOf(kX264Presets))
      ->capture_default_str();
      }),
      plainRow<Opts>(kAll, [](auto& x) -> auto& { return x.program; }, [](CLI::App& c, auto& v) {
        return c.add_option("--hedcut", v, "the hedcut program the scripts run (default: this one's full path)");
      }),
      plainRow<Opts>(kAll, [](auto& x) -> auto& { return x.args; }, [](CLI::App& c, auto& v) {
        return c.add_option("args", v, "conversion options, after --");
      }),
  };
  bindRows(*cmd, *o, optionRows, kAll);
  return [cmd, o]() -> int {
    if (!cmd->parsed()) return -1;
    if (o->segments == 0 && o->segmentSeconds <= 0) throw PathError("--segments", "give --segments N or --segment-seconds S");
    // The conversion options are checked now, not by 64 tasks failing one after another.
    {
      CLI::App check{"hedcut"};
      RunOptions ro;
      std::vector<std::string> line{o->input, "-o", "check.mp4"};
      line.insert(line.end(), o->args.begin(), o->args.end());
      segments::checkConversionArgs(o->args);
      try {
        parseRunOptions(check, ro, line);
      } catch (const CLI::ParseError& e) {
        std::fprintf(stderr, "hedcut: error: plan: a conversion option after --: %s\n", e.what());
        return 2;  // a usage error, as on the conversion's own command line
      }
    }
    const segments::PlanResult r = segments::plan(*o);
    std::fprintf(stderr, "hedcut: %s: %lld frames in %zu segments (%d cuts at scene cuts, %d at key frames, the rest at frames)\n",
                 r.input.c_str(), static_cast<long long>(r.frames), r.segments, r.sceneCuts, r.keyFrames);
    std::printf("%s\n%s\n%s\n", r.manifest.c_str(), r.sbatch.c_str(), r.parallel.c_str());
    return 0;
  };
}

// --- hedcut run-segment --------------------------------------------------------------------

std::function<int()> addRunSegmentCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "run-segment",
      "convert one segment of a plan into its part (its warm-up frames first, unwritten); a part already whole is "
      "not made again. The index is SLURM_ARRAY_TASK_ID in a Slurm job array");
  struct Opts {
    std::string manifest;
    int index = -1;
    bool force = false, quiet = false;
    std::vector<std::string> extra;
  };
  auto o = std::make_shared<Opts>();
  // One row an option (app/option_table.h), as the main command's.
  static const std::vector<OptionRow<Opts>> optionRows{
      plainRow<Opts>(kAll, [](auto& x) -> auto& { return x.manifest; }, [](CLI::App& c, auto& v) {
        return c.add_option("manifest", v, "the plan's manifest.json")->required();
      }),
      plainRow<Opts>(kAll, [](auto& x) -> auto& { return x.index; }, [](CLI::App& c, auto& v) {
        return c.add_option("--index", v, "the segment, from 0")->required()->check(range(0, 1 << 30));
      }),
      plainRow<Opts>(kAll, [](auto& x) -> auto& { return x.force; }, [](CLI::App& c, auto& v) {
        return c.add_flag("--force", v, "make the part again even if it is whole");
      }),
      plainRow<Opts>(kAll, [](auto& x) -> auto& { return x.quiet; }, [](CLI::App& c, auto& v) {
        return c.add_flag("--quiet", v, "no progress display");
      }),
      plainRow<Opts>(kAll, [](auto& x) -> auto& { return x.extra; }, [](CLI::App& c, auto& v) {
        return c.add_option("args", v, "more conversion options after -- (--loglevel, --progress), added to the plan's");
      }),
  };
  bindRows(*cmd, *o, optionRows, kAll);
  return [cmd, o]() -> int {
    if (!cmd->parsed()) return -1;
    const segments::Manifest m = segments::loadManifest(o->manifest);
    if (o->index >= static_cast<int>(m.segments.size()))
      throw PathError("--index", std::to_string(o->index) + " is past the last segment (" +
                                     std::to_string(m.segments.size() - 1) + ")");
    segments::checkInput(m);
    const size_t i = static_cast<size_t>(o->index);
    const fs::path part = m.partPath(i);
    if (!o->force) {
      const auto checks = segments::checkSegment(m, i);
      if (segments::whole(checks)) {
        std::fprintf(stderr, "hedcut: %s: already whole (%lld frames); not made again\n", part.c_str(),
                     static_cast<long long>(m.segments[i].frames));
        return 0;
      }
      // Said when a part that plays is made again for its options: a rerun that takes
      // minutes should say why.
      if (!o->quiet && checks.front().stale)
        std::fprintf(stderr, "hedcut: %s: %s; made again\n", part.c_str(), checks.front().why.c_str());
    }
    // The plan's conversion options and the run's own (after --) through the main
    // command's table, then the segment's own settings filled in by the library.
    RunOptions ro;
    CLI::App conversion{"hedcut"};
    std::vector<BoundOption> bound;
    std::vector<std::string> line = m.args;
    line.insert(line.end(), o->extra.begin(), o->extra.end());
    try {
      bound = parseRunOptions(conversion, ro, line);
    } catch (const CLI::ParseError& e) {
      std::fprintf(stderr, "hedcut: error: run-segment: a conversion option: %s\n", e.what());
      return 2;
    }
    if (!ro.inputs.empty() || !ro.output.empty())
      throw PathError(o->manifest, "its conversion options name an input or an output; plan again");
    ro.video = segments::segmentJob(m, i, ro.video);
    ro.inputs = {ro.video.input};
    ro.output = ro.video.output;
    ro.overwrite = true;
    if (o->quiet) ro.video.quiet = true;
    applyLogLevel(ro);
    const int rc = runJobs(ro, bound);
    if (rc != 0) return rc;
    segments::finishSegment(m, i);
    return 0;
  };
}

// --- hedcut join ---------------------------------------------------------------------------

std::function<int()> addJoinCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "join",
      "check every part of a plan and join them by stream copy, with the input's audio taken once, whole; a missing "
      "or broken part is named and nothing is written");
  struct Opts {
    std::string manifest, output;
    bool resume = false, overwrite = false;
  };
  auto o = std::make_shared<Opts>();
  // One row an option (app/option_table.h), as the main command's.
  static const std::vector<OptionRow<Opts>> optionRows{
      plainRow<Opts>(kAll, [](auto& x) -> auto& { return x.manifest; }, [](CLI::App& c, auto& v) {
        return c.add_option("manifest", v, "the plan's manifest.json")->required();
      }),
      plainRow<Opts>(kAll, [](auto& x) -> auto& { return x.output; }, [](CLI::App& c, auto& v) {
        return c.add_option("-o,--output", v, "the joined clip (.mp4 or .mkv)");
      }),
      plainRow<Opts>(kAll, [](auto& x) -> auto& { return x.resume; }, [](CLI::App& c, auto& v) {
        return c.add_flag("--resume", v, "if parts are missing or broken, print the Slurm command that reruns only those");
      }),
      plainRow<Opts>(kAll, [](auto& x) -> auto& { return x.overwrite; }, [](CLI::App& c, auto& v) {
        return c.add_flag("-y,--overwrite", v, "replace an existing output");
      }),
  };
  bindRows(*cmd, *o, optionRows, kAll);
  return [cmd, o]() -> int {
    if (!cmd->parsed()) return -1;
    const segments::Manifest m = segments::loadManifest(o->manifest);
    if (o->output.empty() && !o->resume) throw PathError("--output", "missing (hedcut join MANIFEST -o OUT.mp4)");
    // Every part, checked before anything is written.
    const std::vector<size_t> bad = segments::brokenSegments(m, [](size_t i, const segments::FileCheck& c) {
      std::fprintf(stderr, "hedcut: error: %s: segment %zu: %s\n", c.file.c_str(), i, c.why.c_str());
    });
    if (!bad.empty()) {
      std::fprintf(stderr, "hedcut: %zu of %zu parts missing or broken; nothing joined\n", bad.size(), m.segments.size());
      if (o->resume)
        std::printf("sbatch --array=%s %s\n", segments::arrayList(bad).c_str(), (m.folder() / "hedcut.sbatch").c_str());
      return 1;
    }
    if (o->output.empty()) {
      std::fprintf(stderr, "hedcut: every part is whole; give -o to join them\n");
      return 0;
    }
    const int64_t written = segments::join(m, o->output, o->overwrite, warnLine);
    std::fprintf(stderr, "hedcut: %s: %lld frames from %zu parts\n", o->output.c_str(), static_cast<long long>(written),
                 m.segments.size());
    return 0;
  };
}

}  // namespace hedcut::app
