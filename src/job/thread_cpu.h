#pragma once
// CPU time of this process's threads, read from their own CPU clocks (Linux): what the
// frame loop's --timings reports beside each pass's wall time. On a software renderer the
// GPU's work is CPU work of the driver's threads (llvmpipe-N), so a pass's cost to a
// machine is the CPU time of the GL thread and those threads together, and the flow's
// and the codecs' costs are those of the threads that run them.
#include <sys/types.h>

#include <string>
#include <utility>
#include <vector>

namespace hedcut::job {

// Milliseconds of CPU time the threads have used so far (those that have ended count 0).
double threadCpuMs(const std::vector<pid_t>& tids);

// The ids of this process's threads whose name does not start with any of `prefixes`.
std::vector<pid_t> threadsNotNamed(const std::vector<std::string>& prefixes);

// Every live thread's CPU milliseconds so far, summed by the first of `prefixes` its name
// starts with, and the rest under `others`; in the order of `prefixes`, then `others`.
std::vector<std::pair<std::string, double>> threadCpuByPrefix(const std::vector<std::string>& prefixes,
                                                              const std::string& others);

// Names the calling thread (15 characters at most). Threads it starts later inherit the
// name, so a codec's or OpenCV's workers are counted with the thread that made them.
void nameThisThread(const std::string& name);
std::string thisThreadName();

}  // namespace hedcut::job
