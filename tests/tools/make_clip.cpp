// hedcut-make-clip: makes a test clip with known motion from a still: a window of
// WIDTH x HEIGHT panned over the image by (dx, dy) pixels a frame (and optionally
// zoomed), encoded with libx264 by its own small libav muxing code (not hedcut's
// VideoWriter, so that a writer bug cannot hide in the clips that test it), with an
// optional AAC sine track.
// The tests make their clips with it at test time; clips/ holds one made by it too.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <fstream>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/channel_layout.h>
}

#include <cmath>
#include <cstdio>
#include <numbers>

#include "video/av.h"
extern "C" {
#include <libavutil/display.h>
}
#include "video/reader.h"

using namespace hedcut::video;

namespace {

// Writes video (BGR frames) and, if asked, a mono AAC sine into one file.
// Metadata the clip carries, for the tests that check hedcut keeps it.
struct Tags {
  int rotate = 0;             // display matrix: a player turns the frames by this, clockwise
  bool fullRange = false;     // tagged full range (and BT.709)
  std::string sar;            // "N:D": the pixels' shape, width over height (anamorphic video)
  std::string title, language;
  double videoDelay = 0.0;    // video timestamps start this many seconds after the audio's
};

int makeClip(const std::string& out, const std::vector<cv::Mat>& frames, int fps, bool audio, int crf, bool vfr,
             bool audioOnly, bool pcm, const Tags& tags) {
  if (out.find('%') != std::string::npos) {  // an image sequence, any size
    for (size_t i = 0; i < frames.size(); ++i) {
      char name[4096];
      std::snprintf(name, sizeof name, out.c_str(), static_cast<int>(i + 1));
      if (!cv::imwrite(name, frames[i])) return 1;
    }
    return 0;
  }
  if (audioOnly) audio = true;
  AVFormatContext* raw = nullptr;
  if (avformat_alloc_output_context2(&raw, nullptr, nullptr, out.c_str()) < 0) return 1;
  OutputFormatPtr fmt(raw);
  const AVCodec* vc = avcodec_find_encoder_by_name("libx264");
  CodecContextPtr venc(avcodec_alloc_context3(vc));
  venc->width = frames[0].cols;
  venc->height = frames[0].rows;
  venc->pix_fmt = AV_PIX_FMT_YUV420P;
  venc->time_base = {1, fps};
  venc->framerate = {fps, 1};
  venc->gop_size = fps;
  if (tags.fullRange) {
    venc->color_range = AVCOL_RANGE_JPEG;
    venc->colorspace = AVCOL_SPC_BT709;
    venc->color_primaries = AVCOL_PRI_BT709;
    venc->color_trc = AVCOL_TRC_BT709;
  }
  if (!tags.sar.empty()) {
    const size_t colon = tags.sar.find(':');
    if (colon == std::string::npos) return 1;
    venc->sample_aspect_ratio = {std::stoi(tags.sar.substr(0, colon)), std::stoi(tags.sar.substr(colon + 1))};
  }
  if (fmt->oformat->flags & AVFMT_GLOBALHEADER) venc->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  AVDictionary* o = nullptr;
  av_dict_set(&o, "crf", std::to_string(crf).c_str(), 0);
  av_dict_set(&o, "preset", "medium", 0);
  if (avcodec_open2(venc.get(), vc, &o) < 0) return 1;
  av_dict_free(&o);
  AVStream* vs = nullptr;
  if (!audioOnly) {
    vs = avformat_new_stream(fmt.get(), nullptr);
    vs->time_base = venc->time_base;
    avcodec_parameters_from_context(vs->codecpar, venc.get());
    vs->sample_aspect_ratio = venc->sample_aspect_ratio;
    if (tags.rotate != 0) {
      auto* m = reinterpret_cast<int32_t*>(av_stream_new_side_data(vs, AV_PKT_DATA_DISPLAYMATRIX, 9 * sizeof(int32_t)));
      if (m) av_display_rotation_set(m, tags.rotate);  // takes clockwise degrees
    }
    if (!tags.language.empty()) av_dict_set(&vs->metadata, "language", tags.language.c_str(), 0);
  }
  if (!tags.title.empty()) {
    av_dict_set(&fmt->metadata, "title", tags.title.c_str(), 0);
    av_dict_set(&fmt->metadata, "creation_time", "2026-12-14T12:00:00.000000Z", 0);
  }

  CodecContextPtr aenc;
  AVStream* as = nullptr;
  if (audio) {
    const AVCodec* ac = avcodec_find_encoder(pcm ? AV_CODEC_ID_PCM_S16LE : AV_CODEC_ID_AAC);
    aenc.reset(avcodec_alloc_context3(ac));
    aenc->sample_fmt = pcm ? AV_SAMPLE_FMT_S16 : AV_SAMPLE_FMT_FLTP;
    aenc->sample_rate = 44100;
    av_channel_layout_default(&aenc->ch_layout, 1);
    aenc->bit_rate = 64000;
    aenc->time_base = {1, 44100};
    if (fmt->oformat->flags & AVFMT_GLOBALHEADER) aenc->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    if (avcodec_open2(aenc.get(), ac, nullptr) < 0) return 1;
    as = avformat_new_stream(fmt.get(), nullptr);
    as->time_base = aenc->time_base;
    avcodec_parameters_from_context(as->codecpar, aenc.get());
  }
  if (avio_open(&fmt->pb, out.c_str(), AVIO_FLAG_WRITE) < 0) return 1;
  if (avformat_write_header(fmt.get(), nullptr) < 0) return 1;

  PacketPtr pkt = makePacket();
  auto drain = [&](AVCodecContext* enc, AVStream* st) {
    while (avcodec_receive_packet(enc, pkt.get()) == 0) {
      if (pkt->duration <= 0 && enc->codec_type == AVMEDIA_TYPE_VIDEO) pkt->duration = 1;  // keeps MP4's last frame
      av_packet_rescale_ts(pkt.get(), enc->time_base, st->time_base);
      if (enc->codec_type == AVMEDIA_TYPE_VIDEO && tags.videoDelay > 0.0) {
        const int64_t d = std::llround(tags.videoDelay / av_q2d(st->time_base));
        if (pkt->pts != AV_NOPTS_VALUE) pkt->pts += d;
        if (pkt->dts != AV_NOPTS_VALUE) pkt->dts += d;
      }
      pkt->stream_index = st->index;
      av_interleaved_write_frame(fmt.get(), pkt.get());
    }
  };
  FramePtr vf = makeFrame();
  vf->format = AV_PIX_FMT_YUV420P;
  vf->width = venc->width;
  vf->height = venc->height;
  av_frame_get_buffer(vf.get(), 0);
  SwsPtr sws(sws_getContext(venc->width, venc->height, AV_PIX_FMT_BGR24, venc->width, venc->height, AV_PIX_FMT_YUV420P,
                            SWS_BILINEAR, nullptr, nullptr, nullptr));
  FramePtr af;
  int64_t samples = 0;
  if (audio) {
    af = makeFrame();
    af->format = aenc->sample_fmt;
    af->nb_samples = aenc->frame_size > 0 ? aenc->frame_size : 1024;
    av_channel_layout_copy(&af->ch_layout, &aenc->ch_layout);
    af->sample_rate = 44100;
    av_frame_get_buffer(af.get(), 0);
  }
  for (size_t i = 0; i < frames.size(); ++i) {
    av_frame_make_writable(vf.get());
    const uint8_t* src[1] = {frames[i].data};
    const int stride[1] = {static_cast<int>(frames[i].step)};
    sws_scale(sws.get(), src, stride, 0, venc->height, vf->data, vf->linesize);
    vf->pts = static_cast<int64_t>(vfr ? i + i / 3 : i);
    if (!audioOnly) {
      avcodec_send_frame(venc.get(), vf.get());
      drain(venc.get(), vs);
    }
    while (audio && samples * fps < (vf->pts + 1) * 44100) {
      av_frame_make_writable(af.get());
      for (int k = 0; k < af->nb_samples; ++k) {
        const double v = 0.2 * std::sin(2.0 * std::numbers::pi * 440.0 * static_cast<double>(samples + k) / 44100.0);
        if (pcm) reinterpret_cast<int16_t*>(af->data[0])[k] = static_cast<int16_t>(v * 32767.0);
        else reinterpret_cast<float*>(af->data[0])[k] = static_cast<float>(v);
      }
      af->pts = samples;
      samples += af->nb_samples;
      avcodec_send_frame(aenc.get(), af.get());
      drain(aenc.get(), as);
    }
  }
  if (!audioOnly) {
    avcodec_send_frame(venc.get(), nullptr);
    drain(venc.get(), vs);
  }
  if (audio) {
    avcodec_send_frame(aenc.get(), nullptr);
    drain(aenc.get(), as);
  }
  av_write_trailer(fmt.get());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string image, out;
  int width = 320, height = 240, count = 30, fps = 25, crf = 18;
  double spin = 0.0;
  double dx = 2.0, dy = 0.0, zoom = 0.0, x0 = 0.0, y0 = 0.0, fade = 0.0, scale = 1.0;
  bool audio = false, fromVideo = false, vfr = false, audioOnly = false, pcm = false;
  int skip = 0, cutAt = 0;
  std::string cutTo;
  CLI::App app{"hedcut-make-clip: a clip with known motion from a still", "hedcut-make-clip"};
  app.add_option("image", image)->required();
  app.add_option("output", out)->required();
  app.add_option("--width", width);
  app.add_option("--height", height);
  app.add_option("--frames", count);
  app.add_option("--fps", fps);
  app.add_option("--dx", dx, "pan per frame, pixels");
  app.add_option("--dy", dy);
  app.add_option("--zoom", zoom, "scale change per frame (0.01 = 1 %)");
  app.add_option("--spin", spin, "rotation per frame about the frame's centre, degrees (counter-clockwise)");
  app.add_option("--scale", scale, "magnify the still by this much (frame pixels per source pixel)")
      ->check(CLI::Range(0.01, 100.0));
  app.add_option("--x0", x0);
  app.add_option("--y0", y0);
  app.add_option("--crf", crf);
  app.add_flag("--audio", audio, "add a 440 Hz AAC track");
  app.add_flag("--video", fromVideo, "the input is a clip: take --frames frames after --skip, resized to the size");
  app.add_option("--skip", skip, "with --video: frames to skip first");
  app.add_flag("--vfr", vfr, "variable frame rate: every third frame lasts twice as long");
  app.add_flag("--audio-only", audioOnly, "write only the audio track (a file without video)");
  app.add_flag("--pcm", pcm, "with --audio: 16-bit PCM instead of AAC (for Matroska)");
  Tags tags;
  app.add_option("--rotate", tags.rotate, "display matrix: players turn the frames by this many degrees clockwise");
  app.add_flag("--full-range", tags.fullRange, "tag the video full range, BT.709");
  app.add_option("--sar", tags.sar, "the pixels' shape N:D, width over height (anamorphic video)");
  app.add_option("--title", tags.title, "container title (and a creation time)");
  app.add_option("--language", tags.language, "the video stream's language tag");
  app.add_option("--video-delay", tags.videoDelay, "video timestamps start this many seconds after the audio's");
  app.add_option("--cut-to", cutTo, "a scene cut: from frame --cut-at on, pan over this other image instead");
  app.add_option("--cut-at", cutAt, "with --cut-to: the first frame of the second shot");
  std::string motionOut;
  app.add_option("--motion", motionOut,
                 "also write the motion: a JSON file of each frame's 2 x 3 source-to-frame matrix, which `hedcut "
                 "metrics --motion` measures the output's dots against (stills only, not --video)");
  app.add_option("--fade", fade, "darken towards the last frame, which keeps 1 - FADE of the brightness (a fade to black)")
      ->check(CLI::Range(0.0, 1.0));
  CLI11_PARSE(app, argc, argv);
  // A fade to black: frame i keeps 1 - fade * i / (n - 1) of its brightness.
  const auto faded = [&](std::vector<cv::Mat>& fs) {
    for (size_t i = 0; fade > 0 && fs.size() > 1 && i < fs.size(); ++i)
      fs[i].convertTo(fs[i], -1, 1.0 - fade * static_cast<double>(i) / static_cast<double>(fs.size() - 1));
  };
  av_log_set_level(AV_LOG_ERROR);
  std::vector<cv::Mat> frames;
  if (fromVideo && !motionOut.empty()) {
    std::fprintf(stderr, "hedcut-make-clip: error: --motion: a clip's own motion is not known (not with --video)\n");
    return 1;
  }
  if (fromVideo) {
    hedcut::video::VideoReader r(image);
    hedcut::video::DecodedFrame f;
    std::vector<cv::Mat> src;
    for (int i = 0; r.read(f) && static_cast<int>(src.size()) < count; ++i) {
      if (i < skip) continue;
      cv::Mat sized;
      cv::resize(f.bgr, sized, cv::Size(width, height), 0, 0, cv::INTER_AREA);
      src.push_back(sized);
    }
    // A source shorter than --frames plays forwards, backwards, forwards...
    for (int i = 0; !src.empty() && static_cast<int>(frames.size()) < count; ++i) {
      const int n = static_cast<int>(src.size()), period = n > 1 ? 2 * n - 2 : 1;
      const int k = i % period;
      frames.push_back(src[static_cast<size_t>(k < n ? k : period - k)].clone());
    }
    faded(frames);
    return makeClip(out, frames, fps, audio, crf, vfr, audioOnly, pcm, tags);
  }
  const cv::Mat src = cv::imread(image, cv::IMREAD_COLOR);
  if (src.empty()) {
    std::fprintf(stderr, "hedcut-make-clip: error: %s: cannot read\n", image.c_str());
    return 1;
  }
  const cv::Mat second = cutTo.empty() ? cv::Mat() : cv::imread(cutTo, cv::IMREAD_COLOR);
  if (!cutTo.empty() && second.empty()) {
    std::fprintf(stderr, "hedcut-make-clip: error: %s: cannot read\n", cutTo.c_str());
    return 1;
  }
  std::vector<std::vector<double>> motion;
  for (int i = 0; i < count; ++i) {
    // Frame pixel (x, y) shows source pixel (x0 + i dx + x / s, y0 + i dy + y / s).
    const double s = (1.0 + zoom * i) * scale;
    cv::Mat m = (cv::Mat_<double>(2, 3) << s, 0, -s * (x0 + i * dx), 0, s, -s * (y0 + i * dy));
    if (spin != 0.0) {
      // Then turned about the frame's centre: the rotation composed after the pan and zoom.
      const cv::Mat r = cv::getRotationMatrix2D(cv::Point2f(0.5f * static_cast<float>(width), 0.5f * static_cast<float>(height)), spin * i, 1.0);
      cv::Mat r3 = cv::Mat::eye(3, 3, CV_64F), m3 = cv::Mat::eye(3, 3, CV_64F);
      r.copyTo(r3.rowRange(0, 2));
      m.copyTo(m3.rowRange(0, 2));
      const cv::Mat rm = r3 * m3;
      m = rm.rowRange(0, 2).clone();
    }
    if (!motionOut.empty()) {
      motion.push_back(std::vector<double>(6));
      for (int k = 0; k < 6; ++k) motion.back()[static_cast<size_t>(k)] = m.at<double>(k / 3, k % 3);
    }
    cv::Mat f;
    cv::warpAffine(!second.empty() && i >= cutAt ? second : src, f, m, cv::Size(width, height), cv::INTER_CUBIC,
                   cv::BORDER_REFLECT);
    frames.push_back(f);
  }
  if (!motionOut.empty()) {
    std::ofstream mf(motionOut);
    mf << nlohmann::json{{"width", width}, {"height", height}, {"source_to_frame", motion}}.dump() << "\n";
    if (!mf) {
      std::fprintf(stderr, "hedcut-make-clip: error: %s: cannot write\n", motionOut.c_str());
      return 1;
    }
  }
  faded(frames);
  return makeClip(out, frames, fps, audio, crf, vfr, audioOnly, pcm, tags);
}
