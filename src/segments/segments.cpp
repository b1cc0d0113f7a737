#include "segments/segments.h"

#include <nlohmann/json.hpp>

extern "C" {
#include <libavutil/sha.h>
}

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>

#include "hedcut/errors.h"
#include "io/image_io.h"
#include "io/temp_name.h"
#include "job/video_job.h"
#include "video/av.h"
#include "video/reader.h"
#include "video/segment_media.h"
#include "video/writer.h"

namespace fs = std::filesystem;

namespace hedcut::segments {

using video::VideoError;

namespace {

constexpr int kManifestVersion = 1;

namespace {

// A manifest's key, read as T, or a PathError naming the manifest and the key ("segments[3].part")
// in place of the JSON library's words.
template <class T>
T key(const nlohmann::json& obj, const std::string& name, const std::string& where, const std::string& path) {
  const std::string shown = where.empty() ? name : where + "." + name;
  if (!obj.is_object() || !obj.contains(name)) throw PathError(path, "not a hedcut manifest: no key \"" + shown + "\"");
  const nlohmann::json& v = obj.at(name);
  if constexpr (std::is_integral_v<T>) {
    // A count or a time stamp: a whole number that T holds. (The JSON library converts a
    // number of any size or kind: 5e96 into an integer is undefined, which the manifest
    // fuzzer found.)
    if (!v.is_number_integer()) throw PathError(path, "not a hedcut manifest: \"" + shown + "\" is not a whole number");
    const bool fits = v.is_number_unsigned()
                          ? v.get<std::uint64_t>() <= static_cast<std::uint64_t>(std::numeric_limits<T>::max())
                          : v.get<std::int64_t>() >= static_cast<std::int64_t>(std::numeric_limits<T>::min()) &&
                                v.get<std::int64_t>() <= static_cast<std::int64_t>(std::numeric_limits<T>::max());
    if (!fits) throw PathError(path, "not a hedcut manifest: \"" + shown + "\" is out of range");
    return static_cast<T>(v.is_number_unsigned() ? static_cast<std::int64_t>(v.get<std::uint64_t>()) : v.get<std::int64_t>());
  }
  try {
    return v.get<T>();
  } catch (const nlohmann::json::exception&) {
    throw PathError(path, "not a hedcut manifest: \"" + shown + "\" is not " +
                              (std::is_same_v<T, std::string> ? "a string" : "a number"));
  }
}

// A file a manifest names, relative to its folder: confined to it (no absolute path, no
// "..", which could climb out and overwrite a file elsewhere), or a PathError.
std::string confined(const std::string& name, const std::string& shown, const std::string& path, bool optional) {
  if (name.empty()) {
    if (optional) return name;
    throw PathError(path, "not a hedcut manifest: \"" + shown + "\" is empty");
  }
  const fs::path p(name);
  bool climbs = p.is_absolute() || p.has_root_name() || p.has_root_directory();
  for (const auto& part : p.lexically_normal())
    if (part == "..") climbs = true;
  if (climbs) throw PathError(path, "\"" + shown + "\" names " + name + ", outside the plan's folder");
  return name;
}

}  // namespace
}  // namespace

Manifest loadManifest(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw PathError(path, std::string("cannot open: ") + std::strerror(errno));
  Manifest m;
  m.path = fs::absolute(path);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(f);
  } catch (const nlohmann::json::exception&) {
    throw PathError(path, "not a hedcut manifest: not valid JSON");
  }
  if (key<int>(j, "hedcut_manifest", "", path) != kManifestVersion)
    throw PathError(path, "a manifest of another hedcut version");
  m.input = key<std::string>(j, "input", "", path);
  m.inputBytes = key<int64_t>(j, "input_bytes", "", path);
  m.frames = key<int64_t>(j, "frames", "", path);
  const nlohmann::json size = j.contains("size") ? j.at("size") : nlohmann::json();
  if (!size.is_array() || size.size() != 2 || !size[0].is_number_integer() || !size[1].is_number_integer() ||
      size[0].get<std::int64_t>() < 1 || size[0].get<std::int64_t>() > 65536 || size[1].get<std::int64_t>() < 1 ||
      size[1].get<std::int64_t>() > 65536)
    throw PathError(path, "not a hedcut manifest: \"size\" is not [width, height] of 1 to 65536 px");
  m.width = static_cast<int>(size[0].get<std::int64_t>());
  m.height = static_cast<int>(size[1].get<std::int64_t>());
  if (!j.contains("segments") || !j.at("segments").is_array())
    throw PathError(path, "not a hedcut manifest: \"segments\" is not a list");
  for (const auto& s : j.at("segments")) {
    const std::string at = "segments[" + std::to_string(m.segments.size()) + "]";
    Segment g;
    g.startFrame = key<int64_t>(s, "start_frame", at, path);
    g.frames = key<int64_t>(s, "frames", at, path);
    g.warmup = key<int>(s, "warmup", at, path);
    g.cut = key<std::string>(s, "cut", at, path);
    g.part = confined(key<std::string>(s, "part", at, path), at + ".part", path, false);
    g.fadeIn = s.contains("fade_in") ? key<int>(s, "fade_in", at, path) : 0;
    g.tail = s.contains("tail") ? key<int>(s, "tail", at, path) : 0;
    g.head = confined(s.contains("head") ? key<std::string>(s, "head", at, path) : std::string(), at + ".head", path, true);
    g.tailFile = confined(s.contains("tail_file") ? key<std::string>(s, "tail_file", at, path) : std::string(),
                          at + ".tail_file", path, true);
    g.startPts = key<int64_t>(s, "start_pts", at, path);
    g.bodyStartPts = s.contains("body_start_pts") ? key<int64_t>(s, "body_start_pts", at, path) : g.startPts;
    g.startSeconds = key<double>(s, "start_seconds", at, path);
    if (g.frames < 0 || g.startFrame < 0 || g.warmup < 0 || g.tail < 0 || g.fadeIn < 0)
      throw PathError(path, "not a hedcut manifest: " + at + " has a negative count");
    m.segments.push_back(g);
  }
  if (m.segments.empty()) throw PathError(path, "the manifest lists no segments");
  const nlohmann::json enc = j.contains("encoder") ? j.at("encoder") : nlohmann::json();
  m.crf = key<int>(enc, "crf", "encoder", path);
  m.preset = key<std::string>(enc, "preset", "encoder", path);
  if (!j.contains("args") || !j.at("args").is_array()) throw PathError(path, "not a hedcut manifest: \"args\" is not a list");
  for (const auto& a : j.at("args")) {
    if (!a.is_string()) throw PathError(path, "not a hedcut manifest: \"args\" holds a value that is not a string");
    m.args.push_back(a.get<std::string>());
  }
  if (j.contains("input_sha256")) m.inputSha256 = key<std::string>(j, "input_sha256", "", path);
  return m;
}

namespace {

// SHA-256 of what `feed` gives it (a callback that calls its argument with each piece),
// as 64 hex digits.
template <class Feed>
std::string sha256Of(Feed feed) {
  std::unique_ptr<AVSHA, decltype(&av_free)> sha(av_sha_alloc(), &av_free);
  if (!sha) throw std::bad_alloc();
  av_sha_init(sha.get(), 256);
  feed([&](const void* data, size_t n) { av_sha_update(sha.get(), static_cast<const uint8_t*>(data), n); });
  uint8_t digest[32];
  av_sha_final(sha.get(), digest);
  char hex[65];
  for (int i = 0; i < 32; ++i) std::snprintf(hex + 2 * i, 3, "%02x", digest[i]);
  return hex;
}


std::string sha256File(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw PathError(path, std::string("cannot open: ") + std::strerror(errno));
  const std::string hex = sha256Of([&](auto update) {
    std::vector<char> buf(1 << 20);
    while (f) {
      f.read(buf.data(), static_cast<std::streamsize>(buf.size()));
      if (f.gcount() > 0) update(buf.data(), static_cast<size_t>(f.gcount()));
    }
  });
  if (f.bad()) throw PathError(path, "read error");
  return hex;
}

// What a segment's part is made from, beside the frames its check counts: the input, the
// conversion options and the encoder's, and the segment's place in the clip. A part is
// stamped with its hash when run-segment has made it (stampPath), and a part whose stamp
// differs from its manifest's (a folder planned again with other options, a part copied
// from another plan, or one made before stamps) is not whole: it is made again, and join
// refuses it, instead of mixing two conversions in one clip.
std::string segmentStamp(const Manifest& m, size_t i) {
  const Segment& s = m.segments[i];
  const nlohmann::json j{{"input", m.input},
                         {"input_bytes", m.inputBytes},
                         {"input_sha256", m.inputSha256},
                         {"args", m.args},
                         {"crf", m.crf},
                         {"preset", m.preset},
                         {"size", {m.width, m.height}},
                         {"start_frame", s.startFrame},
                         {"frames", s.frames},
                         {"warmup", s.warmup},
                         {"fade_in", s.fadeIn},
                         {"tail", s.tail},
                         {"start_seconds", s.startSeconds}};
  const std::string text = j.dump();
  return sha256Of([&](auto update) { update(text.data(), text.size()); });
}

fs::path stampPath(const Manifest& m, size_t i) {
  fs::path p = m.partPath(i);
  p += ".options";
  return p;
}

void writeTextAtomic(const fs::path& p, const std::string& text, bool executable = false) {
  io::writeBytesAtomic(p.string(), text.data(), text.size());
  if (executable) fs::permissions(p, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec, fs::perm_options::add);
}

// Shell quoting for the scripts plan writes.
std::string shq(const std::string& s) {
  std::string o = "'";
  for (char c : s) o += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return o + "'";
}

// --- a part's check ------------------------------------------------------------------------

FileCheck checked(const fs::path& file, int64_t frames, int width, int height, const std::vector<uint8_t>* extradata) {
  const video::PartCheck c = video::checkPart(file.string(), frames, width, height, extradata);
  return FileCheck{file, c.ok, false, c.why, c.extradata};
}

}  // namespace

std::vector<FileCheck> checkSegment(const Manifest& m, size_t i, const std::vector<uint8_t>* extradata) {
  const int w = m.width, h = m.height;
  const Segment& s = m.segments[i];
  std::vector<FileCheck> out;
  out.push_back(checked(m.partPath(i), s.bodyFrames(), w, h, extradata));
  if (FileCheck& c = out.back(); c.ok) {
    std::ifstream f(stampPath(m, i));
    std::string stamp;
    std::getline(f, stamp);
    if (stamp != segmentStamp(m, i)) {
      c.ok = false;
      c.stale = true;
      c.why = stamp.empty() ? "has no stamp of the options it was made with (made by another hedcut, or not by run-segment)"
                            : "was made with other conversion options, input or encoder settings than this manifest's";
    }
  }
  if (s.fadeIn > 0) out.push_back(checked(m.headPath(i), s.fadeIn, w, h, nullptr));
  if (s.tail > 0) out.push_back(checked(m.tailPath(i), s.tail, w, h, nullptr));
  return out;
}

bool whole(const std::vector<FileCheck>& files) {
  return std::all_of(files.begin(), files.end(), [](const FileCheck& f) { return f.ok; });
}

// The array indices "0,3,5-7" of the segments in `missing`.
std::string arrayList(const std::vector<size_t>& missing) {
  std::string s;
  for (size_t i = 0; i < missing.size();) {
    size_t j = i;
    while (j + 1 < missing.size() && missing[j + 1] == missing[j] + 1) ++j;
    if (!s.empty()) s += ",";
    s += std::to_string(missing[i]);
    if (j > i) {
      s += j == i + 1 ? ',' : '-';
      s += std::to_string(missing[j]);
    }
    i = j + 1;
  }
  return s;
}

std::vector<std::string> manifestFiles(const std::string& path) {
  const Manifest m = loadManifest(path);
  std::vector<std::string> files;
  for (const Segment& s : m.segments)
    for (const std::string* f : {&s.part, &s.head, &s.tailFile})
      if (!f->empty()) files.push_back(*f);
  return files;
}


// --- plan -----------------------------------------------------------------------------------

void checkConversionArgs(const std::vector<std::string>& args) {
  static const std::vector<std::string> own{"-o", "--output", "--start", "--frames", "--warmup", "--crf", "--x264-preset"};
  for (const auto& a : args)
    if (std::find(own.begin(), own.end(), a) != own.end())
      throw PathError(a, "is set by the plan for each segment; give it to plan itself, not after --");
}

PlanResult plan(const PlanOptions& o) {
  if (o.segments < 0 || (o.segments == 0 && !(o.segmentSeconds > 0.0)) || !std::isfinite(o.segmentSeconds))
    throw PathError("segments", "a count of segments, or their length in seconds");
  if (o.warmup < 0 || o.fade < 0) throw PathError(o.warmup < 0 ? "warmup" : "fade", "a count of frames");
  const std::string input = fs::absolute(o.input).lexically_normal().string();
  std::error_code ec;
  if (!fs::is_regular_file(input, ec)) throw PathError(o.input, "no such file");
  checkConversionArgs(o.args);
  const video::ClipScan clip = video::scanClip(input);
  const int64_t total = static_cast<int64_t>(clip.pts.size());
  const double rate = av_q2d(clip.frameRate) > 0 ? av_q2d(clip.frameRate) : 25.0;
  int n = o.segments > 0 ? o.segments
                          : std::max(1, static_cast<int>(std::llround(static_cast<double>(total) / rate / o.segmentSeconds)));
  n = static_cast<int>(std::min<int64_t>(n, total));

  // Each cut near its even share: at a scene cut within a quarter segment (and 5 s) of
  // it, which hides the seam (a cut starts cold anyway); else at a key frame there,
  // where decoding starts; else at that very frame.
  const int64_t even = total / n;
  const int64_t reach = std::max<int64_t>(0, std::min<int64_t>(even / 4, static_cast<int64_t>(5 * rate)));
  std::vector<int64_t> starts{0};
  std::vector<std::string> cuts{"start"};
  for (int k = 1; k < n; ++k) {
    const int64_t target = static_cast<int64_t>(std::llround(static_cast<double>(k) * static_cast<double>(total) / n));
    const int64_t lo = std::max<int64_t>(starts.back() + 1, target - reach), hi = std::min<int64_t>(total - 1, target + reach);
    if (lo > hi) continue;
    int64_t best = -1;
    std::string kind = "frame";
    if (hi > lo) {
      const std::vector<double> change = video::thumbnailChanges(input, clip, static_cast<size_t>(lo), static_cast<size_t>(hi + 1));
      std::vector<double> sorted(change.begin() + 1, change.end());
      std::sort(sorted.begin(), sorted.end());
      const double median = sorted.empty() ? 0.0 : sorted[sorted.size() / 2];
      for (int64_t f = lo + 1; f <= hi; ++f) {
        const double c = change[static_cast<size_t>(f - lo)];
        if (c > 0.08 && c > 4.0 * median && (best < 0 || std::llabs(f - target) < std::llabs(best - target))) best = f;
      }
      if (best >= 0) kind = "scene cut";
    }
    if (best < 0)
      for (int64_t f = lo; f <= hi; ++f)
        if (clip.key[static_cast<size_t>(f)] && (best < 0 || std::llabs(f - target) < std::llabs(best - target))) {
          best = f;
          kind = "key frame";
        }
    if (best < 0) best = std::clamp(target, lo, hi);
    starts.push_back(best);
    cuts.push_back(kind);
  }

  const fs::path dir = o.folder.empty() ? fs::path(input + ".segments") : fs::absolute(o.folder);
  fs::create_directories(dir / "parts", ec);
  if (ec) throw PathError(dir.string(), "cannot create folder: " + ec.message());
  // The fade into segment i: none into the first or at a scene cut (the picture changes
  // anyway), and never the whole segment.
  std::vector<int> fadeIn(starts.size(), 0);
  for (size_t i = 1; i < starts.size(); ++i) {
    const int64_t len = (i + 1 < starts.size() ? starts[i + 1] : total) - starts[i];
    if (cuts[i] != "scene cut") fadeIn[i] = static_cast<int>(std::min<int64_t>(o.fade, len - 1));
  }
  nlohmann::json segs = nlohmann::json::array();
  for (size_t i = 0; i < starts.size(); ++i) {
    const int64_t end = i + 1 < starts.size() ? starts[i + 1] : total;
    char part[64], head[64], tail[64];
    std::snprintf(part, sizeof part, "parts/part-%05zu.mp4", i);
    std::snprintf(head, sizeof head, "parts/part-%05zu.head.mkv", i);
    std::snprintf(tail, sizeof tail, "parts/part-%05zu.tail.mkv", i);
    const int warm = cuts[i] == "start" || cuts[i] == "scene cut" ? 0 : static_cast<int>(std::min<int64_t>(o.warmup, starts[i]));
    const int tailN = i + 1 < starts.size() ? fadeIn[i + 1] : 0;
    const size_t s0 = static_cast<size_t>(starts[i]);
    nlohmann::json g{{"index", i},
                     {"start_frame", starts[i]},
                     {"start_seconds", clip.seconds(s0)},
                     {"start_pts", clip.pts[s0] - clip.startTime},
                     {"body_start_pts", clip.pts[s0 + static_cast<size_t>(fadeIn[i])] - clip.startTime},
                     {"frames", end - starts[i]},
                     {"warmup", warm},
                     {"cut", cuts[i]},
                     {"fade_in", fadeIn[i]},
                     {"tail", tailN},
                     {"part", part}};
    if (fadeIn[i] > 0) g["head"] = head;
    if (tailN > 0) g["tail_file"] = tail;
    segs.push_back(g);
  }
  nlohmann::json m{{"hedcut_manifest", kManifestVersion},
                   {"input", input},
                   {"input_bytes", static_cast<int64_t>(fs::file_size(input))},
                   {"input_sha256", sha256File(input)},
                   {"frames", total},
                   {"frame_rate", std::to_string(clip.frameRate.num) + "/" + std::to_string(clip.frameRate.den)},
                   {"time_base", std::to_string(clip.timeBase.num) + "/" + std::to_string(clip.timeBase.den)},
                   {"size", {clip.width, clip.height}},
                   {"encoder", {{"codec", "libx264"}, {"crf", o.crf}, {"preset", o.preset}, {"b_frames", 0}}},
                   {"fade", o.fade},
                   {"args", o.args},
                   {"segments", segs}};
  writeTextAtomic(dir / "manifest.json", m.dump(2) + "\n");

  std::string self = o.program;
  if (self.empty()) {
    self = fs::read_symlink("/proc/self/exe", ec).string();
    if (ec || self.empty()) self = "hedcut";
  }
  const std::string manifest = (dir / "manifest.json").string();
  const size_t count = starts.size();
  std::ostringstream sb;
  sb << "#!/bin/bash\n"
     << "# A Slurm job array, one task per segment of " << input << " (hedcut plan).\n"
     << "#   sbatch " << shq((dir / "hedcut.sbatch").string()) << "\n"
     << "# then: hedcut join " << shq(manifest) << " -o OUT.mp4\n"
     << "#SBATCH --job-name=hedcut\n"
     << "#SBATCH --array=0-" << count - 1 << "\n"
     << "#SBATCH --ntasks=1\n"
     << "#SBATCH --cpus-per-task=2\n"
     << "#SBATCH --output=" << (dir / "parts" / "slurm-%A_%a.log").string() << "\n"
     << "exec " << shq(self) << " run-segment " << shq(manifest) << " --index \"$SLURM_ARRAY_TASK_ID\"\n";
  writeTextAtomic(dir / "hedcut.sbatch", sb.str(), true);
  std::ostringstream ps;
  ps << "#!/bin/sh\n"
     << "# Every segment of " << input << " on this machine with GNU parallel, JOBS at once\n"
     << "# (default 1: one conversion already uses every core), then the join into $1.\n"
     << "#   " << shq((dir / "parallel.sh").string()) << " OUT.mp4\n"
     << "set -e\n"
     << "out=${1:-}\n"
     << "[ -n \"$out\" ] || out=" << shq((dir / "joined.mp4").string()) << "\n"
     << "parallel -j \"${JOBS:-1}\" --halt now,fail=1 " << shq(self) << " run-segment " << shq(manifest)
     << " --index {} ::: $(seq 0 " << count - 1 << ")\n"
     << shq(self) << " join " << shq(manifest) << " -o \"$out\" -y\n";
  writeTextAtomic(dir / "parallel.sh", ps.str(), true);

  PlanResult r{input, manifest, (dir / "hedcut.sbatch").string(), (dir / "parallel.sh").string(), total, count};
  for (const auto& c : cuts) r.sceneCuts += c == "scene cut", r.keyFrames += c == "key frame";
  return r;
}

// --- one segment ----------------------------------------------------------------------------

void checkInput(const Manifest& m) {
  std::error_code ec;
  if (!fs::is_regular_file(m.input, ec)) throw PathError(m.input, "the manifest's input is not there");
  if (static_cast<int64_t>(fs::file_size(m.input, ec)) != m.inputBytes)
    throw PathError(m.input, "has changed since the plan (its size differs from the manifest's)");
}

job::VideoJobOptions segmentJob(const Manifest& m, size_t i, const job::VideoJobOptions& conversion) {
  if (i >= m.segments.size())
    throw PathError(m.path.string(), "has no segment " + std::to_string(i) + " (the last is " +
                                         std::to_string(m.segments.size() - 1) + ")");
  checkInput(m);
  std::error_code ec;
  const Segment& s = m.segments[i];
  const fs::path part = m.partPath(i);
  fs::remove(stampPath(m, i), ec);
  fs::create_directories(part.parent_path(), ec);
  job::VideoJobOptions v = conversion;
  v.input = m.input;
  v.output = part.string();
  v.noAudio = true;
  v.joinable = true;
  v.startSeconds = s.startSeconds;
  v.maxFrames = s.frames + s.tail;
  v.maxSeconds = -1.0;
  v.warmupFrames = s.warmup;
  v.crf = m.crf;
  v.preset = m.preset;
  v.segmentHeadFrames = s.fadeIn;
  v.segmentHeadPath = s.fadeIn > 0 ? m.headPath(i).string() : std::string();
  v.segmentTailFrames = s.tail;
  v.segmentTailPath = s.tail > 0 ? m.tailPath(i).string() : std::string();
  return v;
}

void finishSegment(const Manifest& m, size_t i) {
  writeTextAtomic(stampPath(m, i), segmentStamp(m, i) + "\n");
  for (const FileCheck& c : checkSegment(m, i))
    if (!c.ok) throw PathError(c.file.string(), "written but not whole: " + c.why);
}

// --- join -----------------------------------------------------------------------------------

std::vector<size_t> brokenSegments(const Manifest& m, const std::function<void(size_t, const FileCheck&)>& report) {
  std::vector<size_t> bad;
  std::vector<uint8_t> extradata;
  for (size_t i = 0; i < m.segments.size(); ++i) {
    bool ok = true;
    for (const FileCheck& c : checkSegment(m, i, extradata.empty() ? nullptr : &extradata)) {
      if (c.ok && extradata.empty() && c.file == m.partPath(i)) extradata = c.extradata;
      if (!c.ok && report) report(i, c);
      ok = ok && c.ok;
    }
    if (!ok) bad.push_back(i);
  }
  return bad;
}

int64_t join(const Manifest& m, const std::string& output, bool overwrite,
             const std::function<void(const std::string&)>& warn) {
  const std::string ext = io::lowerExtension(output);
  if (ext != ".mp4" && ext != ".mkv" && ext != ".mov") throw PathError(output, "join writes .mp4, .mkv or .mov");
  std::error_code ec;
  if (fs::exists(output, ec) && !overwrite) throw PathError(output, "exists (-y replaces it)");
  if (!fs::is_regular_file(m.input, ec)) throw PathError(m.input, "the manifest's input (for its audio) is not there");
  if (!m.inputSha256.empty() && sha256File(m.input) != m.inputSha256)
    throw PathError(m.input, "has changed since the plan (its SHA-256 differs from the manifest's)");
  // The parts' common codec set-up, which every fade must share to join by copy (read
  // only when there is a fade to encode).
  const bool fading = std::any_of(m.segments.begin(), m.segments.end(), [](const Segment& g) { return g.fadeIn > 0; });
  const std::vector<uint8_t> extradata = fading ? checkSegment(m, 0).front().extradata : std::vector<uint8_t>();

  io::removeStaleTemporaries(output);  // a killed join's
  io::TempFile tmp(output);
  // The cross-fades, encoded as the parts are (the same settings give the same codec
  // set-up, so they join by copy): into a temporary file each, beside the parts.
  // Each fade's file is a temporary of the registry (io/temp_name.h), never committed:
  // it goes when the join ends, whole or not, and a signal's handler removes it too.
  std::vector<io::TempFile> fades(m.segments.size());
  {
    const video::VideoReader src(m.input);
    const video::ClipScan clip = video::scanClip(m.input);
    job::VideoJobOptions jo;
    jo.crf = m.crf;
    jo.preset = m.preset;
    jo.joinable = true;
    auto configFor = [&](bool colour) {
      video::WriterConfig wc = job::writerConfig(jo, src, colour);
      wc.ptsOffset = 0;
      return wc;
    };
    for (size_t k = 1; k < m.segments.size(); ++k) {
      const Segment& g = m.segments[k];
      if (g.fadeIn <= 0) continue;
      char name[64];
      std::snprintf(name, sizeof name, "fade-%05zu.mp4", k);
      fades[k] = io::TempFile((m.folder() / "parts" / name).string());
      std::vector<int64_t> pts;
      for (int j = 0; j < g.fadeIn; ++j)
        pts.push_back(clip.pts[static_cast<size_t>(g.startFrame + j)] - clip.pts[static_cast<size_t>(g.startFrame)]);
      video::writeCrossFade(m.tailPath(k - 1).string(), m.headPath(k).string(), pts, configFor, fades[k].path());
      if (const video::PartCheck c = video::checkPart(fades[k].path(), g.fadeIn, m.width, m.height, &extradata); !c.ok)
        throw PathError(fades[k].path(), "the fade cannot join the parts by copy: " + c.why);
    }
  }
  // The video: per segment its fade (if any), then its part, each shifted to where its
  // first frame is in the input; the input's audio by the conversion's own policy.
  std::vector<video::ConcatPiece> pieces;
  for (size_t k = 0; k < m.segments.size(); ++k) {
    if (m.segments[k].fadeIn > 0) pieces.push_back({fades[k].path(), m.segments[k].startPts});
    pieces.push_back({m.partPath(k).string(), m.segments[k].bodyStartPts});
  }
  const int64_t written = video::concatenate(pieces, m.input, tmp.path(), output, warn);
  if (written != m.frames)
    throw VideoError(output, std::to_string(written) + " frames joined, the manifest lists " + std::to_string(m.frames));
  if (!tmp.commit()) throw PathError(output, std::string("cannot rename into place: ") + std::strerror(errno));
  return written;
}

}  // namespace hedcut::segments
