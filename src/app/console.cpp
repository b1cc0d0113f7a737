#include "app/console.h"

#include "core/levels.h"

#include <cmath>
#include <csignal>
#include <cstdio>

#include <signal.h>
#include <unistd.h>

#include "io/temp_name.h"

namespace hedcut::app {
namespace {

LogLevel gLog = LogLevel::Info;

// A signal handler can only reach globals.
std::atomic<bool> gStop{false};
std::atomic<bool> gGraceful{false};
std::atomic<int> gSignals{0};

extern "C" void onSignal(int) {
  if (gSignals.fetch_add(1) == 0 && gGraceful.load()) {
    gStop.store(true);
    return;
  }
  io::removeAllTemporaries();
  static const char msg[] = "hedcut: interrupted; the unfinished output removed\n";
  [[maybe_unused]] const ssize_t n = ::write(2, msg, sizeof msg - 1);
  ::_exit(130);
}

}  // namespace

LogLevel logLevel() { return gLog; }
void setLogLevel(LogLevel level) { gLog = level; }
LogLevel logLevelNamed(const std::string& name) {
  return name == "quiet" ? LogLevel::Quiet : name == "error" ? LogLevel::Error
         : name == "warning" ? LogLevel::Warning : LogLevel::Info;
}

int fail(const std::string& what, const std::string& why, int code) {
  // One line: a library's text may run on (OpenCV's ends in a newline), and a message
  // without a file or option to name has no empty field.
  const std::string line = why.substr(0, why.find('\n'));
  if (gLog >= LogLevel::Error) {
    if (what.empty()) std::fprintf(stderr, "hedcut: error: %s\n", line.c_str());
    else std::fprintf(stderr, "hedcut: error: %s: %s\n", what.c_str(), line.c_str());
  }
  return code;
}

void warnLine(const std::string& message) {
  if (gLog >= LogLevel::Warning) std::fprintf(stderr, "hedcut: warning: %s\n", message.c_str());
}

void hintLine(const std::string& message) {
  if (gLog >= LogLevel::Info) std::fprintf(stderr, "hedcut: hint: %s\n", message.c_str());
}

void darkHint(const std::string& input, double darkShare, const PipelineParams& params) {
  if (params.tone.autoLevels || darkShare <= core::kMostlyDark) return;
  hintLine(input + ": " + std::to_string(static_cast<int>(darkShare * 100.0 + 0.5)) +
           " % of it is darker than a quarter of white, so its hedcut is mostly ink: --auto-levels stretches its "
           "tone (or --gamma 1.8 lifts the mid-tones)");
}

void installSignalHandlers() {
  struct sigaction sa{};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaction(sig, &sa, nullptr);
  // A file-size limit (ulimit -f) would kill the process with SIGXFSZ mid-write and
  // leave the temporary file; ignored, the write fails with EFBIG and is reported.
  std::signal(SIGXFSZ, SIG_IGN);
  // A reader of `-o -` that goes away (| head) gives EPIPE on the write, reported, instead
  // of a silent kill.
  std::signal(SIGPIPE, SIG_IGN);
}

const std::atomic<bool>& stopRequested() { return gStop; }
GracefulStop::GracefulStop() { gGraceful.store(true); }
GracefulStop::~GracefulStop() { gGraceful.store(false); }

std::string clockText(double s) {
  if (!std::isfinite(s) || s < 0) return "--:--";
  const int t = static_cast<int>(s + 0.5);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%d:%02d", t / 60, t % 60);
  return buf;
}

}  // namespace hedcut::app
