#include "job/thread_cpu.h"

#include <pthread.h>

#include <algorithm>
#include <cctype>
#include <ctime>
#include <filesystem>
#include <fstream>

namespace hedcut::job {
namespace {

// A thread's CPU clock from its id, as glibc's pthread_getcpuclockid builds it for its own
// threads (MAKE_THREAD_CPUCLOCK(tid, CPUCLOCK_SCHED)): the driver's threads have no
// pthread_t of ours.
clockid_t threadClock(pid_t tid) { return static_cast<clockid_t>((~static_cast<unsigned>(tid) << 3) | 6u); }

double clockMs(pid_t tid) {
  timespec ts{};
  if (clock_gettime(threadClock(tid), &ts) != 0) return 0.0;  // ended meanwhile
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

std::vector<std::pair<pid_t, std::string>> threads() {
  std::vector<std::pair<pid_t, std::string>> out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/proc/self/task", ec)) {
    const std::string id = e.path().filename().string();
    if (id.empty() || !std::all_of(id.begin(), id.end(), [](unsigned char c) { return std::isdigit(c); })) continue;
    std::ifstream comm(e.path() / "comm");
    std::string name;
    if (!std::getline(comm, name)) continue;
    out.emplace_back(static_cast<pid_t>(std::stol(id)), name);
  }
  std::sort(out.begin(), out.end());
  return out;
}

bool startsWithAny(const std::string& name, const std::vector<std::string>& prefixes) {
  return std::any_of(prefixes.begin(), prefixes.end(), [&](const std::string& p) { return name.rfind(p, 0) == 0; });
}

}  // namespace

double threadCpuMs(const std::vector<pid_t>& tids) {
  double ms = 0.0;
  for (pid_t t : tids) ms += clockMs(t);
  return ms;
}

std::vector<pid_t> threadsNotNamed(const std::vector<std::string>& prefixes) {
  std::vector<pid_t> out;
  for (const auto& [tid, name] : threads())
    if (!startsWithAny(name, prefixes)) out.push_back(tid);
  return out;
}

std::vector<std::pair<std::string, double>> threadCpuByPrefix(const std::vector<std::string>& prefixes,
                                                              const std::string& others) {
  std::vector<std::pair<std::string, double>> out;
  for (const std::string& p : prefixes) out.emplace_back(p, 0.0);
  out.emplace_back(others, 0.0);
  for (const auto& [tid, name] : threads()) {
    size_t k = 0;
    while (k < prefixes.size() && name.rfind(prefixes[k], 0) != 0) ++k;
    out[k].second += clockMs(tid);
  }
  return out;
}

void nameThisThread(const std::string& name) { pthread_setname_np(pthread_self(), name.substr(0, 15).c_str()); }

std::string thisThreadName() {
  char buf[16] = {0};
  pthread_getname_np(pthread_self(), buf, sizeof buf);
  return buf;
}

}  // namespace hedcut::job
