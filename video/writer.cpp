#include "writer.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

extern "C" {
#include <libavutil/opt.h>
}

#include "audio_convert.h"
#include "io/temp_name.h"
#include "reader.h"
#include "io/image_io.h"
#include "io/sequence_name.h"

namespace hedcut::video {

namespace {

// ".mp4, .mkv, .mov, .gif, or a pattern such as %04d.png": what an error advises.
std::string offeredTypes() {
  std::string offered;
  for (const std::string& t : kClipOutputTypes) offered += "." + t + ", ";
  return offered + "or a pattern such as %04d.png";
}

}  // namespace

VideoWriter::VideoWriter(const std::string& path, const WriterConfig& config, const VideoReader* audioSource,
                         std::function<void(const std::string&)> warn)
    : path_(path), config_(config), warn_(std::move(warn)) {
  imageSequence_ = io::isSequencePattern(path);
  if (imageSequence_) {
    // Said here rather than at the first frame, before any work.
    const std::filesystem::path dir = std::filesystem::path(path).parent_path();
    std::error_code ec;
    if (!dir.empty() && !std::filesystem::is_directory(dir, ec))
      throw VideoError(path, "folder " + dir.string() + " does not exist");
    // Each frame is a picture of its own, encoded as a still is (io::writeImageAtomic):
    // its extension picks the format, and a frame file is whole or absent. (The image2
    // muxer wrote PNG bytes under any name, a .jpg's too.)
    if (!io::isRasterOutputPath(path))
      throw VideoError(path, "a sequence's frames are written as " + io::rasterOutputList() + ", not " +
                                 io::lowerExtension(path));
    padW_ = config.width;
    padH_ = config.height;
    return;
  }
  tmp_ = io::TempFile(path);
  tmpPath_ = tmp_.path();
  AVFormatContext* raw = nullptr;
  if (const std::string why = formatLibraryError(); !why.empty()) throw VideoError(path, why);
  int r = avformat_alloc_output_context2(&raw, nullptr, nullptr, tmpPath_.c_str());
  if (r < 0 || !raw) throw VideoError(path, "unsupported output type (use " + offeredTypes() + ")");
  fmt_.reset(raw);
  gif_ = std::strcmp(fmt_->oformat->name, "gif") == 0;
  if (!gif_ && avformat_query_codec(fmt_->oformat, AV_CODEC_ID_H264, FF_COMPLIANCE_NORMAL) != 1)
    throw VideoError(path, std::string("the ") + fmt_->oformat->name + " container cannot hold H.264 video (use " +
                               offeredTypes() + ")");

  // yuv420p needs even sizes: pad by one pixel (edge replicated).
  padW_ = config.width + (config.width % 2);
  padH_ = config.height + (config.height % 2);
  const AVCodec* codec = nullptr;
  AVPixelFormat pixFmt = AV_PIX_FMT_YUV420P;
  if (gif_) {
    // Palette indices of the ink-to-paper ramp: exact for every frame of the hedcut style,
    // whose pixels are mixes of the two (a quantiser would dither them).
    codec = avcodec_find_encoder(AV_CODEC_ID_GIF);
    pixFmt = AV_PIX_FMT_PAL8;
    if (config.colour) {
      gifInk_ = config.ink;
      gifPaper_ = config.paper;
    }
    makeGifPalette();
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
  if (!gif_) {
    enc_->color_range = config.colorRange == AVCOL_RANGE_JPEG ? AVCOL_RANGE_JPEG : AVCOL_RANGE_MPEG;
    const bool hd = config.height > 576;
    enc_->colorspace = config.colorSpace != AVCOL_SPC_UNSPECIFIED ? config.colorSpace
                                                                   : (hd ? AVCOL_SPC_BT709 : AVCOL_SPC_SMPTE170M);
    enc_->color_primaries = config.colorPrimaries != AVCOL_PRI_UNSPECIFIED ? config.colorPrimaries
                                                                           : (hd ? AVCOL_PRI_BT709 : AVCOL_PRI_SMPTE170M);
    enc_->color_trc = config.colorTransfer != AVCOL_TRC_UNSPECIFIED ? config.colorTransfer
                                                                    : (hd ? AVCOL_TRC_BT709 : AVCOL_TRC_SMPTE170M);
  }
  if (fmt_->oformat->flags & AVFMT_GLOBALHEADER) enc_->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  AVDictionary* opts = nullptr;
  if (!gif_) {
    av_dict_set(&opts, "crf", std::to_string(config.crf).c_str(), 0);
    av_dict_set(&opts, "preset", config.preset.c_str(), 0);
    // x264 holds its rate-control lookahead of frames (30 or more with most presets);
    // 10 keeps the encoder's share of memory small and reached within the first frames.
    av_dict_set(&opts, "rc-lookahead", "10", 0);
    if (config.noBFrames) av_dict_set(&opts, "bf", "0", 0);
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
  if (audioSource) {
    // Title, creation time, language and the like stay with the clip. The source's
    // rotation is not copied: the reader turned the frames upright.
    const AVFormatContext* in = audioSource->format();
    av_dict_copy(&fmt_->metadata, in->metadata, 0);
    av_dict_copy(&videoStream_->metadata, in->streams[audioSource->videoStreamIndex()]->metadata, 0);
    for (const char* key : {"rotate", "encoder", "handler_name", "vendor_id"}) av_dict_set(&videoStream_->metadata, key, nullptr, 0);
    av_dict_set(&fmt_->metadata, "encoder", nullptr, 0);  // the muxer writes its own
  }

  if (audioSource && gif_) {
    const AVFormatContext* in = audioSource->format();
    for (unsigned i = 0; i < in->nb_streams; ++i)
      if (in->streams[i]->codecpar->codec_type == AVMEDIA_TYPE_AUDIO) {
        if (warn_) warn_("a GIF holds no sound: the audio is left out");
        break;
      }
  }
  if (audioSource && !gif_) {
    const AVFormatContext* in = audioSource->format();
    streamMap_.assign(in->nb_streams, -1);
    inputTimeBases_.resize(in->nb_streams);
    for (unsigned i = 0; i < in->nb_streams; ++i) {
      const AVStream* s = in->streams[i];
      inputTimeBases_[i] = s->time_base;
      if (s->codecpar->codec_type != AVMEDIA_TYPE_AUDIO) continue;
      const AudioPlan plan = audioPlan(fmt_->oformat, s->codecpar->codec_id);
      if (plan == AudioPlan::LeaveOut) {
        if (warn_) warn_(std::string("audio stream ") + std::to_string(i) + " (" + avcodec_get_name(s->codecpar->codec_id) +
                         ") fits neither as it is nor as AAC in this container; left out");
        continue;
      }
      if (plan == AudioPlan::ToAac) {
        // The container cannot hold this codec: convert to AAC.
        transcodes_.emplace_back(static_cast<int>(i), std::make_unique<AacConverter>(fmt_.get(), *s, path));
        if (warn_)
          warn_(std::string("audio stream ") + std::to_string(i) + " (" + avcodec_get_name(s->codecpar->codec_id) +
                ") cannot be copied into this container; converting it to AAC");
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

// fmt_ (closing the file) goes before tmp_, which removes it unless finish() renamed it.
VideoWriter::~VideoWriter() = default;

void VideoWriter::write(const cv::Mat& in, int64_t pts) {
  CV_Assert(in.cols == config_.width && in.rows == config_.height);
  CV_Assert(in.type() == CV_8UC1 || in.type() == CV_8UC3);
  if (imageSequence_) {
    // Numbered from 1, as ffmpeg's image2 muxer numbers them; a colour sequence's frames
    // all colour, a grey one among them too.
    cv::Mat frame = in;
    if (config_.colour && in.type() == CV_8UC1) cv::cvtColor(in, frame, cv::COLOR_GRAY2BGR);
    io::writeImageAtomic(io::sequenceFrame(path_, frames_ + 1), frame);
    ++frames_;
    return;
  }
  if (gif_) {
    // A GIF times its frames in whole hundredths of a second, and browsers play a frame of
    // under 2/100 s for 1/10 s: so a frame closer than that to the last one written is left
    // out (60 fps becomes 30), rather than the clip crawling at a tenth of its speed.
    const int64_t cs = static_cast<int64_t>(std::llround(static_cast<double>(pts - config_.ptsOffset) *
                                                         av_q2d(config_.timeBase) * 100.0));
    if (lastGifCs_ != AV_NOPTS_VALUE && cs - lastGifCs_ < 2) {
      if (!gifThinnedSaid_ && warn_)
        warn_("frames less than 2/100 s apart: a GIF plays them too slowly in browsers, so some are left out");
      gifThinnedSaid_ = true;
      return;
    }
    lastGifCs_ = cs;
    toPaletteIndices(in);
    encode(pts);
    return;
  }
  cv::Mat img = in;
  if (padded()) cv::copyMakeBorder(in, img, 0, padH_ - in.rows, 0, padW_ - in.cols, cv::BORDER_REPLICATE);
  const AVPixelFormat src = in.type() == CV_8UC1 ? AV_PIX_FMT_GRAY8 : AV_PIX_FMT_BGR24;
  if (!sws_ || swsFormat_ != src) {
    sws_.reset(sws_getContext(padW_, padH_, src, padW_, padH_, static_cast<AVPixelFormat>(frame_->format),
                              kSwsFlags, nullptr, nullptr, nullptr));
    if (!sws_) throw VideoError(path_, "cannot convert frames for the encoder");
    // Colour frames (--ink, --paper) go through the matrix and range the stream is tagged
    // with (grey ones have the same Y under every matrix).
    setSwsYuv(sws_.get(), swsMatrix(enc_->colorspace, enc_->height), enc_->color_range == AVCOL_RANGE_JPEG ? 1 : 0, false);
    swsFormat_ = src;
  }
  int r = av_frame_make_writable(frame_.get());
  if (r < 0) throw VideoError(path_, "frame buffer: " + averr(r));
  // Through padded rows (scaleFromPacked, av.h), so no read leaves the buffer.
  scaleFromPacked(sws_.get(), img, src_, frame_->data, frame_->linesize);
  encode(pts);
}

void VideoWriter::makeGifPalette() {
  // The ramp: index i is io::toOutput's colour at paper share i / 255 (grey: i itself).
  // A narrow ramp (sepia on cream) repeats colours, and libav's GIF encoder misdraws
  // pixels of repeated palette entries in the first frame; so each colour is kept once,
  // its repeats' indices mapped to its first, and the unused entries take colours the
  // ramp does not hold.
  std::map<std::uint32_t, int> first;
  std::vector<int> unused;
  for (int i = 0; i < 256; ++i) {
    std::uint32_t argb = 0xFF000000u;
    for (int c = 0; c < 3; ++c)
      argb |= static_cast<std::uint32_t>(cv::saturate_cast<uchar>(
                  static_cast<float>(gifInk_[c]) + static_cast<float>(gifPaper_[c] - gifInk_[c]) * (static_cast<float>(i) / 255.0f)))
              << (16 - 8 * c);
    const auto [at, added] = first.emplace(argb, i);
    gifIndex_[i] = static_cast<std::uint8_t>(at->second);
    gifPalette_[i] = argb;
    if (!added) unused.push_back(i);
  }
  std::uint32_t filler = 0xFF000000u;
  for (int i : unused) {
    while (first.count(filler)) ++filler;
    gifPalette_[i] = filler;
    first.emplace(filler, i);
  }
}

void VideoWriter::toPaletteIndices(const cv::Mat& in) {
  int r = av_frame_make_writable(frame_.get());
  if (r < 0) throw VideoError(path_, "frame buffer: " + averr(r));
  std::memcpy(frame_->data[1], gifPalette_.data(), sizeof gifPalette_);
  // Grey frames of the grey ramp are its indices already. Otherwise a pixel's place along
  // the ramp is the projection of (pixel - ink) on (paper - ink), which gives back the
  // share it was mixed with.
  cv::Mat bgr = in;
  if (in.type() == CV_8UC1 && config_.colour) cv::cvtColor(in, bgr, cv::COLOR_GRAY2BGR);
  const std::array<std::uint8_t, 3>&ink = gifInk_, &paper = gifPaper_;
  const float dr = paper[0] - ink[0], dg = paper[1] - ink[1], db = paper[2] - ink[2];
  const float norm = dr * dr + dg * dg + db * db;
  for (int y = 0; y < in.rows; ++y) {
    std::uint8_t* out = frame_->data[0] + static_cast<std::ptrdiff_t>(y) * frame_->linesize[0];
    if (bgr.type() == CV_8UC1) {
      std::memcpy(out, bgr.ptr<uchar>(y), static_cast<size_t>(in.cols));
      continue;
    }
    const cv::Vec3b* row = bgr.ptr<cv::Vec3b>(y);  // BGR
    for (int x = 0; x < in.cols; ++x) {
      const float share = norm > 0.0f ? ((row[x][2] - ink[0]) * dr + (row[x][1] - ink[1]) * dg + (row[x][0] - ink[2]) * db) / norm
                                       : 0.0f;
      out[x] = gifIndex_[cv::saturate_cast<uchar>(255.0f * share)];
    }
  }
}

void VideoWriter::encode(int64_t pts) {
  int64_t p = pts - config_.ptsOffset;
  if (lastPts_ != AV_NOPTS_VALUE && p <= lastPts_) p = lastPts_ + 1;  // encoders need rising pts
  frame_->pts = p;
  lastPts_ = p;
  int r = avcodec_send_frame(enc_.get(), frame_.get());
  while (r == AVERROR(EAGAIN)) {  // the encoder wants its output read first
    drain(false);
    r = avcodec_send_frame(enc_.get(), frame_.get());
  }
  if (r < 0) throw VideoError(path_, "encoding failed: " + averr(r));
  drain(false);
  ++frames_;
  const int64_t nominal = std::max<int64_t>(1, av_rescale_q(1, av_inv_q(config_.frameRate), config_.timeBase));
  videoEnd_ = std::max(videoEnd_, static_cast<double>(p + nominal) * av_q2d(config_.timeBase));
  releaseHeld(videoEnd_);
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

int64_t VideoWriter::startIn(AVRational tb) const {
  return static_cast<int64_t>(std::llround((config_.originSeconds + config_.startSeconds) / av_q2d(tb)));
}

double VideoWriter::packetSeconds(const AVPacket& p) const {
  const int64_t t = p.pts != AV_NOPTS_VALUE ? p.pts : p.dts;
  if (t == AV_NOPTS_VALUE) return 0.0;
  return static_cast<double>(t) * av_q2d(inputTimeBases_[static_cast<size_t>(p.stream_index)]) - config_.originSeconds -
         config_.startSeconds;
}

void VideoWriter::writeOtherPacket(const AVPacket& in) {
  if (in.stream_index < 0 || in.stream_index >= static_cast<int>(streamMap_.size())) return;
  bool used = streamMap_[static_cast<size_t>(in.stream_index)] >= 0;
  for (auto& [input, t] : transcodes_) used = used || input == in.stream_index;
  if (!used) return;
  // With --start, audio before it is dropped and the rest shifted to begin at 0. Without,
  // everything before the video's start is kept (AAC's first packet has a negative pts:
  // encoder priming; a .ts's audio may start before its video).
  PacketPtr p(av_packet_clone(&in));
  if (!p) throw std::bad_alloc();
  // Timestamps that go back (streams spliced together, as the reader's video: its
  // frames then follow the last one): the packets from there on follow the last one's
  // end, so that the muxer, which needs rising timestamps, takes them.
  Continuity& c = continuity_[in.stream_index];
  const int64_t t = p->dts != AV_NOPTS_VALUE ? p->dts : p->pts;
  if (t != AV_NOPTS_VALUE) {
    int64_t shifted = t + c.shift;
    if (c.lastEnd != AV_NOPTS_VALUE && shifted < c.last + 1) {
      c.shift += c.lastEnd - shifted;
      shifted = c.lastEnd;
      if (!c.said && warn_)
        warn_("the audio's timestamps go back (streams spliced together?); its packets from there on follow the last one");
      c.said = true;
    }
    if (p->pts != AV_NOPTS_VALUE) p->pts += c.shift;
    if (p->dts != AV_NOPTS_VALUE) p->dts += c.shift;
    c.last = shifted;
    c.lastEnd = shifted + std::max<int64_t>(p->duration, 1);
  }
  if (config_.startSeconds > 0.0 && packetSeconds(*p) < 0.0) return;
  if (packetSeconds(*p) < videoEnd_) writeOtherNow(*p);
  else held_.push_back(std::move(p));
}

void VideoWriter::releaseHeld(double seconds) {
  while (!held_.empty() && packetSeconds(*held_.front()) < seconds) {
    writeOtherNow(*held_.front());
    held_.pop_front();
  }
}

void VideoWriter::writeOtherNow(const AVPacket& in) {
  const AVRational itb = inputTimeBases_[static_cast<size_t>(in.stream_index)];
  // The one time origin: the source's video start, plus --start.
  const int64_t start = static_cast<int64_t>(std::llround((config_.originSeconds + config_.startSeconds) / av_q2d(itb)));
  for (auto& [input, t] : transcodes_)
    if (input == in.stream_index) {
      t->write(in, startIn(itb));
      return;
    }
  const int out = streamMap_[static_cast<size_t>(in.stream_index)];
  if (out < 0) return;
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
  if (frames_ == 0) throw VideoError(path_, "no frames were written");
  if (imageSequence_) {  // every frame is in place already
    finished_ = true;
    return;
  }
  releaseHeld(videoEnd_);  // what starts after the last frame's end is cut
  held_.clear();
  for (auto& [input, t] : transcodes_) t->finish();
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
  if (!tmp_.commit())
    throw VideoError(path_, std::string("cannot rename the finished file into place: ") + std::strerror(errno));
  finished_ = true;
}

}  // namespace hedcut::video
