// hedcut-probe: what the video tests need to know of a file, one fact a line:
//   streams N / video_frames N / size WxH / pts P0 P1 ... (video, in seconds x 1000,
//   rounded) / audio_packets N / audio_codec NAME / rotation DEG / color RANGE SPACE /
//   title T / creation_time T / language L / video_start MS / audio_start MS / audio_end MS (absolute
//   stream times, ms)
extern "C" {
#include <libavformat/avformat.h>
#include <libavutil/display.h>
#include <libavutil/pixdesc.h>
}

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  av_log_set_level(AV_LOG_QUIET);
  AVFormatContext* f = nullptr;
  if (avformat_open_input(&f, argv[1], nullptr, nullptr) < 0) {
    std::printf("error cannot open\n");
    return 1;
  }
  avformat_find_stream_info(f, nullptr);
  int video = av_find_best_stream(f, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  std::vector<long long> pts;
  long long audio = 0;
  double videoStart = 1e18, audioStart = 1e18, audioEnd = -1e18;
  const char* audioCodec = "none";
  AVPacket* p = av_packet_alloc();
  while (av_read_frame(f, p) >= 0) {
    const AVStream* s = f->streams[p->stream_index];
    if (p->stream_index == video && p->pts != AV_NOPTS_VALUE)
      pts.push_back(std::llround(1000.0 * static_cast<double>(p->pts - (s->start_time == AV_NOPTS_VALUE ? 0 : s->start_time)) * av_q2d(s->time_base)));
    const double t = p->pts == AV_NOPTS_VALUE ? 0.0 : 1000.0 * static_cast<double>(p->pts) * av_q2d(s->time_base);
    if (p->stream_index == video && p->pts != AV_NOPTS_VALUE) videoStart = std::min(videoStart, t);
    if (s->codecpar->codec_type == AVMEDIA_TYPE_AUDIO) {
      audioStart = std::min(audioStart, t);
      audioEnd = std::max(audioEnd, t + 1000.0 * static_cast<double>(p->duration) * av_q2d(s->time_base));
      ++audio;
      audioCodec = avcodec_get_name(s->codecpar->codec_id);
    }
    av_packet_unref(p);
  }
  std::sort(pts.begin(), pts.end());
  std::printf("streams %u\nvideo_frames %zu\n", f->nb_streams, pts.size());
  if (video >= 0) std::printf("size %dx%d\n", f->streams[video]->codecpar->width, f->streams[video]->codecpar->height);
  std::printf("pts");
  for (long long v : pts) std::printf(" %lld", v);
  std::printf("\naudio_packets %lld\naudio_codec %s\n", audio, audioCodec);
  if (video >= 0) {
    const AVStream* vs = f->streams[video];
    size_t n = 0;
    const uint8_t* m = av_stream_get_side_data(vs, AV_PKT_DATA_DISPLAYMATRIX, &n);
    // av_display_rotation_get gives counterclockwise degrees; printed clockwise.
    std::printf("rotation %ld\n", m && n >= 36 ? std::lround(-av_display_rotation_get(reinterpret_cast<const int32_t*>(m))) : 0L);
    std::printf("color %s %s\n", av_color_range_name(vs->codecpar->color_range), av_color_space_name(vs->codecpar->color_space));
    const AVDictionaryEntry* lang = av_dict_get(vs->metadata, "language", nullptr, 0);
    std::printf("language %s\n", lang ? lang->value : "none");
    std::printf("video_start %lld\n", std::llround(videoStart));
  }
  const AVDictionaryEntry* title = av_dict_get(f->metadata, "title", nullptr, 0);
  std::printf("title %s\n", title ? title->value : "none");
  const AVDictionaryEntry* created = av_dict_get(f->metadata, "creation_time", nullptr, 0);
  std::printf("creation_time %s\n", created ? created->value : "none");
  if (audio > 0) std::printf("audio_start %lld\naudio_end %lld\n", std::llround(audioStart), std::llround(audioEnd));
  av_packet_free(&p);
  avformat_close_input(&f);
  return 0;
}
