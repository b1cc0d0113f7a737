// hedcut-convert-example IN OUT: a still (PNG or JPEG) through hedcut::Stylizer, or a clip
// through hedcut::job::convertVideo, with the paper's defaults and a progress count.
// Exits 3 when no GPU context can be made.
#include <hedcut/stylizer.h>
#include <hedcut/video.h>

#include <opencv2/imgcodecs.hpp>

#include <atomic>
#include <cstdio>
#include <exception>
#include <string>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s IN OUT\n", argv[0]);
    return 2;
  }
  const std::string in = argv[1], out = argv[2];
  try {
    if (hedcut::job::isVideoPath(in)) {
      hedcut::job::VideoJobOptions o;
      o.input = in;
      o.output = out;
      o.maxFrames = 10;
      std::atomic<bool> stop{false};
      hedcut::job::VideoJobCallbacks cb;
      cb.warn = [](const std::string& w) { std::fprintf(stderr, "warning: %s\n", w.c_str()); };
      cb.progress = [](const hedcut::job::VideoJobProgress& p) {
        std::fprintf(stderr, "frame %lld%s\n", static_cast<long long>(p.done), p.warm ? " (warm)" : "");
      };
      const auto r = hedcut::job::convertVideo(o, hedcut::PipelineParams{}, stop, cb);
      std::printf("%lld frames written\n", static_cast<long long>(r.framesWritten));
    } else {
      const cv::Mat picture = cv::imread(in, cv::IMREAD_COLOR);
      if (picture.empty()) {
        std::fprintf(stderr, "%s: cannot read\n", in.c_str());
        return 1;
      }
      hedcut::Stylizer s;
      std::printf("GPU: %s\n", s.renderer().c_str());
      if (!cv::imwrite(out, s.stylize(picture))) return 1;
    }
  } catch (const hedcut::GpuUnavailable& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
