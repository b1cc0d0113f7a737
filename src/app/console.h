#pragma once
// What the hedcut program says on stderr, and how it stops: the one error line, warnings,
// the log level, and the signals that end a run (a video's gracefully, with a playable
// file of the frames done; anything else at once, its temporary output removed).
#include <atomic>
#include <exception>
#include <functional>
#include <new>
#include <string>

#include "core/params.h"

#include <opencv2/core.hpp>

#include "hedcut/errors.h"
#include "gpu/gl.h"

namespace hedcut::app {

// --loglevel: what reaches stderr.
enum class LogLevel { Quiet, Error, Warning, Info };
LogLevel logLevel();
void setLogLevel(LogLevel level);
// "quiet", "error", "warning" or "info" (the option's choices; anything else is info).
LogLevel logLevelNamed(const std::string& name);

// Prints "hedcut: error: WHAT: WHY" (WHY's first line only; no empty WHAT field) and returns
// `code`.
int fail(const std::string& what, const std::string& why, int code = 1);
void warnLine(const std::string& message);
// "hedcut: hint: <message>", at --loglevel info: a suggestion, not a fault.
void hintLine(const std::string& message);
// The hint a mostly dark input gets (core::darkShare over core::kMostlyDark) unless
// --auto-levels is on: its hedcut would be mostly ink.
void darkHint(const std::string& input, double darkShare, const PipelineParams& params);

// SIGINT, SIGTERM and SIGHUP end the run; SIGXFSZ and SIGPIPE turn into write errors.
void installSignalHandlers();
// Set by the first signal while a video runs (graceful); the frame loop polls it.
const std::atomic<bool>& stopRequested();
// While one lives, the first signal asks the video in hand to stop instead of exiting.
struct GracefulStop {
  GracefulStop();
  ~GracefulStop();
  GracefulStop(const GracefulStop&) = delete;
  GracefulStop& operator=(const GracefulStop&) = delete;
};

// m:ss, or --:-- while unknown (the progress line's ETA).
std::string clockText(double seconds);

// Runs `body`, turning what it throws into the one error line: a file's error names the
// file (and, where a limit refused it, the option `optionOf` names for the limit's
// field), a GL error the GPU, anything else the input.
template <typename Body>
int guarded(const std::string& input, Body&& body,
            const std::function<std::string(const std::string&)>& optionOf = {}) {
  try {
    return body();
  } catch (const PathError& e) {
    if (!e.field().empty() && optionOf) return fail(e.path(), std::string(e.what()) + " (" + optionOf(e.field()) + ")");
    return fail(e.path(), e.what());
  } catch (const gpu::GlError& e) {
    return fail("GPU", e.what());
  } catch (const std::bad_alloc&) {
    return fail(input, "out of memory");
  } catch (const cv::Exception& e) {
    // OpenCV's own words without its file and line: what went wrong, in one line.
    return fail(input, e.err.empty() ? std::string(e.what()) : e.err);
  } catch (const std::exception& e) {
    return fail(input, e.what());
  }
}

}  // namespace hedcut::app
