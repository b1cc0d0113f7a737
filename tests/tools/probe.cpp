// hedcut-probe: what the video tests need to know of a file, one fact a line:
//   streams N / video_frames N / size WxH / pts P0 P1 ... (video, in seconds x 1000,
//   rounded) / audio_packets N / audio_codec NAME
extern "C" {
#include <libavformat/avformat.h>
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
  const char* audioCodec = "none";
  AVPacket* p = av_packet_alloc();
  while (av_read_frame(f, p) >= 0) {
    const AVStream* s = f->streams[p->stream_index];
    if (p->stream_index == video && p->pts != AV_NOPTS_VALUE)
      pts.push_back(std::llround(1000.0 * static_cast<double>(p->pts - (s->start_time == AV_NOPTS_VALUE ? 0 : s->start_time)) * av_q2d(s->time_base)));
    if (s->codecpar->codec_type == AVMEDIA_TYPE_AUDIO) {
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
  av_packet_free(&p);
  avformat_close_input(&f);
  return 0;
}
