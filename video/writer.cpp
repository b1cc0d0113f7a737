#include "writer.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

extern "C" {
#include <libavutil/opt.h>
}

#include "reader.h"

namespace hedcut::video {

namespace {
std::string temporaryName(const std::string& path) {
  const std::filesystem::path p(path);
  std::string name = ".";
  name += p.stem().string();
  name += ".tmp-";
  name += std::to_string(::getpid());
  name += p.extension().string();  // the muxer is chosen by the extension
  return (p.parent_path() / name).string();
}
}  // namespace

VideoWriter::VideoWriter(const std::string& path, const WriterConfig& config, const VideoReader* audioSource,
                         std::function<void(const std::string&)> warn)
    : path_(path), config_(config), warn_(std::move(warn)) {
  imageSequence_ = path.find('%') != std::string::npos;
  tmpPath_ = imageSequence_ ? path : temporaryName(path);
  AVFormatContext* raw = nullptr;
  int r = avformat_alloc_output_context2(&raw, nullptr, nullptr, tmpPath_.c_str());
  if (r < 0 || !raw) throw VideoError(path, "unsupported output type (use .mp4, .mkv, or a pattern such as %04d.png)");
  fmt_.reset(raw);

  // yuv420p needs even sizes: pad by one pixel (edge replicated).
  padW_ = config.width + (config.width % 2);
  padH_ = config.height + (config.height % 2);
  const AVCodec* codec = nullptr;
  AVPixelFormat pixFmt = AV_PIX_FMT_YUV420P;
  if (imageSequence_) {
    codec = avcodec_find_encoder(AV_CODEC_ID_PNG);
    pixFmt = AV_PIX_FMT_GRAY8;
    padW_ = config.width;
    padH_ = config.height;
  } else {
    codec = avcodec_find_encoder_by_name("libx264");
    if (!codec) throw VideoError(path, "libx264 encoder not available in this libavcodec");
    if (padded() && warn_)
      warn_("odd frame size " + std::to_string(config.width) + "x" + std::to_string(config.height) +
            ": padded to " + std::to_string(padW_) + "x" + std::to_string(padH_) + " for yuv420p");
  }
  if (!codec) throw VideoError(path, "no encoder for this output");
  enc_.reset(avcodec_alloc_context3(codec));
  enc_->width = padW_;
  enc_->height = padH_;
  enc_->pix_fmt = pixFmt;
  enc_->time_base = config.timeBase;
  enc_->framerate = config.frameRate;
  enc_->sample_aspect_ratio = {1, 1};
  if (fmt_->oformat->flags & AVFMT_GLOBALHEADER) enc_->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  AVDictionary* opts = nullptr;
  if (!imageSequence_) {
    av_dict_set(&opts, "crf", std::to_string(config.crf).c_str(), 0);
    av_dict_set(&opts, "preset", config.preset.c_str(), 0);
    enc_->thread_count = 2;
  }
  r = avcodec_open2(enc_.get(), codec, &opts);
  av_dict_free(&opts);
  if (r < 0) throw VideoError(path, "cannot open the encoder: " + averr(r));

  videoStream_ = avformat_new_stream(fmt_.get(), nullptr);
  if (!videoStream_) throw std::bad_alloc();
  videoStream_->time_base = enc_->time_base;
  videoStream_->avg_frame_rate = config.frameRate;
  r = avcodec_parameters_from_context(videoStream_->codecpar, enc_.get());
  if (r < 0) throw VideoError(path, "encoder parameters: " + averr(r));

  if (audioSource && !imageSequence_) {
    const AVFormatContext* in = audioSource->format();
    streamMap_.assign(in->nb_streams, -1);
    inputTimeBases_.resize(in->nb_streams);
    for (unsigned i = 0; i < in->nb_streams; ++i) {
      const AVStream* s = in->streams[i];
      inputTimeBases_[i] = s->time_base;
      if (s->codecpar->codec_type != AVMEDIA_TYPE_AUDIO) continue;
      if (avformat_query_codec(fmt_->oformat, s->codecpar->codec_id, FF_COMPLIANCE_NORMAL) != 1) {
        if (warn_)
          warn_(std::string("audio stream ") + std::to_string(i) + " (" + avcodec_get_name(s->codecpar->codec_id) +
                ") cannot be copied into this container; left out");
        continue;
      }
      AVStream* o = avformat_new_stream(fmt_.get(), nullptr);
      if (!o) throw std::bad_alloc();
      r = avcodec_parameters_copy(o->codecpar, s->codecpar);
      if (r < 0) throw VideoError(path, "audio parameters: " + averr(r));
      o->codecpar->codec_tag = 0;
      o->time_base = s->time_base;
      av_dict_copy(&o->metadata, s->metadata, 0);
      streamMap_[i] = o->index;
    }
  }

  if (!(fmt_->oformat->flags & AVFMT_NOFILE)) {
    r = avio_open(&fmt_->pb, tmpPath_.c_str(), AVIO_FLAG_WRITE);
    if (r < 0) throw VideoError(path, "cannot write: " + averr(r));
  }
  r = avformat_write_header(fmt_.get(), nullptr);
  if (r < 0) throw VideoError(path, "cannot write the header: " + averr(r));
  frame_ = makeFrame();
  pkt_ = makePacket();
  frame_->format = pixFmt;
  frame_->width = padW_;
  frame_->height = padH_;
  r = av_frame_get_buffer(frame_.get(), 0);
  if (r < 0) throw VideoError(path, "frame buffer: " + averr(r));
}

VideoWriter::~VideoWriter() {
  if (!finished_ && !imageSequence_) {
    fmt_.reset();
    std::remove(tmpPath_.c_str());
  }
}

void VideoWriter::write(const cv::Mat& in, int64_t pts) {
  CV_Assert(in.cols == config_.width && in.rows == config_.height);
  CV_Assert(in.type() == CV_8UC1 || in.type() == CV_8UC3);
  cv::Mat img = in;
  if (padded()) cv::copyMakeBorder(in, img, 0, padH_ - in.rows, 0, padW_ - in.cols, cv::BORDER_REPLICATE);
  const AVPixelFormat src = in.type() == CV_8UC1 ? AV_PIX_FMT_GRAY8 : AV_PIX_FMT_BGR24;
  if (!sws_ || swsFormat_ != src) {
    sws_.reset(sws_getContext(padW_, padH_, src, padW_, padH_, static_cast<AVPixelFormat>(frame_->format),
                              SWS_BILINEAR, nullptr, nullptr, nullptr));
    if (!sws_) throw VideoError(path_, "cannot convert frames for the encoder");
    swsFormat_ = src;
  }
  int r = av_frame_make_writable(frame_.get());
  if (r < 0) throw VideoError(path_, "frame buffer: " + averr(r));
  const uint8_t* srcData[1] = {img.data};
  const int srcStride[1] = {static_cast<int>(img.step)};
  sws_scale(sws_.get(), srcData, srcStride, 0, padH_, frame_->data, frame_->linesize);
  int64_t p = pts - config_.ptsOffset;
  if (lastPts_ != AV_NOPTS_VALUE && p <= lastPts_) p = lastPts_ + 1;  // encoders need rising pts
  frame_->pts = p;
  lastPts_ = p;
  r = avcodec_send_frame(enc_.get(), frame_.get());
  while (r == AVERROR(EAGAIN)) {  // the encoder wants its output read first
    drain(false);
    r = avcodec_send_frame(enc_.get(), frame_.get());
  }
  if (r < 0) throw VideoError(path_, "encoding failed: " + averr(r));
  drain(false);
  ++frames_;
}

void VideoWriter::drain(bool flush) {
  for (;;) {
    const int r = avcodec_receive_packet(enc_.get(), pkt_.get());
    if (r == AVERROR(EAGAIN) && !flush) return;
    if (r == AVERROR_EOF || r == AVERROR(EAGAIN)) return;
    if (r < 0) throw VideoError(path_, "encoding failed: " + averr(r));
    // Without a duration the MP4 muxer's edit list ends at the last frame's start, and
    // demuxers then drop that frame; the nominal frame duration keeps it.
    if (pkt_->duration <= 0) pkt_->duration = std::max<int64_t>(1, av_rescale_q(1, av_inv_q(config_.frameRate), enc_->time_base));
    av_packet_rescale_ts(pkt_.get(), enc_->time_base, videoStream_->time_base);
    pkt_->stream_index = videoStream_->index;
    const int w = av_interleaved_write_frame(fmt_.get(), pkt_.get());
    if (w < 0) throw VideoError(path_, "write failed: " + averr(w));
  }
}

void VideoWriter::writeOtherPacket(const AVPacket& in) {
  if (in.stream_index < 0 || in.stream_index >= static_cast<int>(streamMap_.size())) return;
  const int out = streamMap_[static_cast<size_t>(in.stream_index)];
  if (out < 0) return;
  const AVRational itb = inputTimeBases_[static_cast<size_t>(in.stream_index)];
  // With --start, audio before it is dropped and the rest shifted to begin at 0. Without,
  // everything is kept: AAC's first packet has a negative pts (encoder priming).
  const int64_t start = static_cast<int64_t>(std::llround(config_.startSeconds / av_q2d(itb)));
  if (config_.startSeconds > 0.0 && in.pts != AV_NOPTS_VALUE && in.pts < start) return;
  PacketPtr p(av_packet_clone(&in));
  if (!p) throw std::bad_alloc();
  if (p->pts != AV_NOPTS_VALUE) p->pts -= start;
  if (p->dts != AV_NOPTS_VALUE) p->dts -= start;
  av_packet_rescale_ts(p.get(), itb, fmt_->streams[out]->time_base);
  p->stream_index = out;
  p->pos = -1;
  const int r = av_interleaved_write_frame(fmt_.get(), p.get());
  if (r < 0 && warn_) warn_("an audio packet could not be written: " + averr(r));
}

void VideoWriter::finish() {
  if (finished_) return;
  int r = avcodec_send_frame(enc_.get(), nullptr);
  if (r < 0 && r != AVERROR_EOF) throw VideoError(path_, "flushing the encoder: " + averr(r));
  drain(true);
  r = av_write_trailer(fmt_.get());
  if (r < 0) throw VideoError(path_, "cannot write the trailer: " + averr(r));
  if (fmt_->pb && !(fmt_->oformat->flags & AVFMT_NOFILE)) {
    avio_flush(fmt_->pb);
    if (fmt_->pb->error < 0) throw VideoError(path_, "write failed: " + averr(fmt_->pb->error));
    avio_closep(&fmt_->pb);
  }
  if (!imageSequence_ && std::rename(tmpPath_.c_str(), path_.c_str()) != 0)
    throw VideoError(path_, "cannot rename the finished file into place");
  finished_ = true;
}

}  // namespace hedcut::video
