#include "io/temp_name.h"

#include "io/sequence_name.h"

#include <array>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdint>
#include <cstring>
#include <filesystem>

#include <signal.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

namespace hedcut::io {
namespace {

// The signal handler's view of the live temporaries: fixed storage, no allocation. A
// slot is claimed by compare-exchange on its flag, filled, then published.
constexpr int kSlots = 64;
constexpr size_t kPathMax = 4096;
struct Slot {
  std::atomic<int> state{0};  // 0 free, 1 being filled, 2 live
  char path[kPathMax];
};
std::array<Slot, kSlots> gSlots;

int claim(const std::string& path) {
  if (path.size() >= kPathMax) return -1;
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (gSlots[i].state.compare_exchange_strong(expected, 1)) {
      std::memcpy(gSlots[i].path, path.c_str(), path.size() + 1);
      gSlots[i].state.store(2);
      return i;
    }
  }
  return -1;  // more than kSlots at once: still removed by the destructor
}

// The stem a temporary of `path` carries: the output's own, or, where the temporary's
// name (".STEM.tmp-PID.EXT") would pass the folder's limit on a name, as much of it as
// fits with a hash of the whole after it: an output name at the limit is still written,
// its temporary shortened, never the output.
std::string temporaryStem(const std::filesystem::path& p) {
  const std::string stem = p.stem().string(), ext = p.extension().string();
  const std::filesystem::path dir = p.parent_path().empty() ? std::filesystem::path(".") : p.parent_path();
  long limit = ::pathconf(dir.c_str(), _PC_NAME_MAX);
  if (limit <= 0) limit = 255;
  // ".", ".tmp-", a pid of at most 10 digits, the extension.
  const size_t fixed = 1 + 5 + 10 + ext.size();
  if (stem.size() + fixed <= static_cast<size_t>(limit)) return stem;
  std::uint32_t h = 2166136261u;  // FNV-1a: the same stem, the same short name
  for (unsigned char c : stem) h = (h ^ c) * 16777619u;
  char hash[16];
  std::snprintf(hash, sizeof hash, "~%08x", h);
  const size_t keep = static_cast<size_t>(limit) > fixed + 9 ? static_cast<size_t>(limit) - fixed - 9 : 0;
  return stem.substr(0, keep) + hash;
}

}  // namespace

std::string temporarySibling(const std::string& path) {
  const std::filesystem::path p(path);
  std::string name = ".";
  name += temporaryStem(p);
  name += ".tmp-";
  name += std::to_string(::getpid());
  name += p.extension().string();
  return (p.parent_path() / name).string();
}

TempFile::TempFile(const std::string& finalPath) : final_(finalPath), tmp_(temporarySibling(finalPath)) {
  slot_ = claim(tmp_);
}

TempFile::~TempFile() { discard(); }

TempFile::TempFile(TempFile&& o) noexcept : final_(std::move(o.final_)), tmp_(std::move(o.tmp_)), slot_(o.slot_) {
  o.tmp_.clear();
  o.slot_ = -1;
}

TempFile& TempFile::operator=(TempFile&& o) noexcept {
  if (this != &o) {
    discard();
    final_ = std::move(o.final_);
    tmp_ = std::move(o.tmp_);
    slot_ = o.slot_;
    o.tmp_.clear();
    o.slot_ = -1;
  }
  return *this;
}

void TempFile::release() {
  if (slot_ >= 0) gSlots[slot_].state.store(0);
  slot_ = -1;
  tmp_.clear();
}

bool TempFile::commit() {
  if (tmp_.empty()) return false;
  if (std::rename(tmp_.c_str(), final_.c_str()) != 0) return false;
  release();
  return true;
}

void TempFile::discard() {
  if (tmp_.empty()) return;
  ::unlink(tmp_.c_str());
  release();
}

OutputLock::OutputLock(const std::string& finalPath) {
  const std::filesystem::path p(finalPath);
  std::string name = ".";
  name += temporaryStem(p);
  name += p.extension().string();
  name += ".lock";
  path_ = (p.parent_path() / name).string();
  const int fd = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    return;  // no lock file can be made (a read-only folder): the write itself will say why
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    char buf[32] = {};
    const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
    holder_ = n > 0 ? std::string(buf, static_cast<size_t>(n)) : std::string();
    contended_ = true;
    ::close(fd);
    return;
  }
  const std::string pid = std::to_string(::getpid());
  if (::ftruncate(fd, 0) == 0) [[maybe_unused]] const ssize_t w = ::pwrite(fd, pid.data(), pid.size(), 0);
  fd_ = fd;
  slot_ = claim(path_);  // an interrupt that ends the run at once removes it too
}

OutputLock::~OutputLock() {
  if (fd_ < 0) return;
  ::unlink(path_.c_str());  // before the unlock: a run waiting on it makes a fresh one
  if (slot_ >= 0) gSlots[slot_].state.store(0);
  ::close(fd_);
}

void removeAllTemporaries() noexcept {
  for (auto& s : gSlots)
    if (s.state.load() == 2) ::unlink(s.path);
}

int removeStaleTemporaries(const std::string& finalPath) {
  namespace fs = std::filesystem;
  const fs::path p(finalPath);
  std::string prefix = ".";  // built by appending: GCC 12 warns falsely on "." + string
  prefix += temporaryStem(p);
  prefix += ".tmp-";
  const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  int removed = 0;
  for (const auto& [digits, file] : numberedFiles(dir, prefix, p.extension().string(), 9)) {
    const pid_t pid = static_cast<pid_t>(std::stol(digits));
    if (pid == ::getpid()) continue;
    // Another live run of the same output keeps its file; a gone one's is stale.
    if (pid > 0 && ::kill(pid, 0) != 0 && errno == ESRCH) {
      std::error_code rmEc;
      if (fs::remove(file, rmEc)) ++removed;
    }
  }
  return removed;
}

bool sameFile(const std::string& a, const std::string& b) {
  struct stat sa{}, sb{};
  if (::stat(a.c_str(), &sa) != 0 || ::stat(b.c_str(), &sb) != 0) return false;
  return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

}  // namespace hedcut::io
