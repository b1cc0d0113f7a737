#pragma once
// Outputs are written under a temporary name beside them and renamed into place when
// whole, so an output name only ever holds a whole file: ".NAME.tmp-PID.EXT", a hidden
// sibling that keeps the extension last, so that encoders and muxers that choose their
// format by extension still see it.
//
// TempFile owns one such name: its destructor removes the file unless commit() renamed
// it into place. Every live TempFile is also listed where a signal handler can reach it
// (removeAllTemporaries, async-signal-safe), so a second Ctrl-C that ends the process at
// once leaves nothing behind; a run killed outright (SIGKILL) leaves its file, which
// removeStaleTemporaries clears on a later run for the same output once that process is
// gone.
#include <string>

namespace hedcut::io {

std::string temporarySibling(const std::string& path);

class TempFile {
 public:
  TempFile() = default;
  // Names (and lists) the temporary sibling of `finalPath`; creates nothing.
  explicit TempFile(const std::string& finalPath);
  ~TempFile();
  TempFile(TempFile&& other) noexcept;
  TempFile& operator=(TempFile&& other) noexcept;
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;

  const std::string& path() const { return tmp_; }
  const std::string& finalPath() const { return final_; }
  // Renames the file onto the final name; false (errno set) if that failed, and the
  // temporary is then still owned and removed later.
  bool commit();
  // Removes the file now (if it exists) and forgets it.
  void discard();

 private:
  void release();
  std::string final_, tmp_;
  int slot_ = -1;
};

// Held while a run writes `finalPath`: an exclusive flock on ".NAME.lock" beside it, so
// that a second run writing the same output at once is told and stops, instead of both
// succeeding and one result vanishing under the other's rename. The kernel drops the
// lock when its process dies, so a killed run blocks nothing; the file goes with the
// holder's end, and is listed for removeAllTemporaries as a TempFile is. contended(): another process holds it (its pid in holder(), if known); a
// folder where no lock file can be made contends nothing (the write will say why).
class OutputLock {
 public:
  explicit OutputLock(const std::string& finalPath);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;
  bool contended() const { return contended_; }
  const std::string& holder() const { return holder_; }

 private:
  std::string path_, holder_;
  int fd_ = -1;
  int slot_ = -1;
  bool contended_ = false;
};

// Unlinks every live TempFile's file and every held OutputLock's. Only async-signal-safe calls: for a signal handler
// that is about to _exit.
void removeAllTemporaries() noexcept;

// Removes ".NAME.tmp-PID.EXT" siblings of `finalPath` whose process no longer exists.
// Returns how many were removed.
int removeStaleTemporaries(const std::string& finalPath);

// True when `a` and `b` name the same existing file (same device and inode, symlinks
// followed).
bool sameFile(const std::string& a, const std::string& b);

}  // namespace hedcut::io
