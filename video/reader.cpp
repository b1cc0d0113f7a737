#include "reader.h"
#include "io/sequence_name.h"

#include <opencv2/core.hpp>

#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <utility>
#include <cstring>
#include <filesystem>

extern "C" {
#include <libavutil/display.h>
#include <libavutil/imgutils.h>
}

namespace hedcut::video {

// A pipe, FIFO or character device: read by a poll with a timeout and then a read, so
// that a writer that stalls (no data, the write end still open) does not hold a stop
// request: libav's own file reading blocks in read(2), which a signal interrupts only on
// the thread that takes it, and then retries.
struct VideoReader::PolledInput {
  int fd = -1;
  const std::atomic<bool>* stop = nullptr;
  bool interrupted = false;
  AVIOContext* io = nullptr;
};

void VideoReader::PolledInputDeleter::operator()(PolledInput* p) const {
  if (p->io) {
    av_freep(&p->io->buffer);
    avio_context_free(&p->io);
  }
  if (p->fd >= 0) ::close(p->fd);
  delete p;
}

namespace {

constexpr int kPollMs = 100;  // how long a wait for data goes before the stop is looked at again

int polledRead(void* opaque, uint8_t* buf, int size) {
  auto* in = static_cast<VideoReader::PolledInput*>(opaque);
  for (;;) {
    if (in->stop && in->stop->load()) {
      in->interrupted = true;
      return AVERROR_EXIT;
    }
    pollfd p{in->fd, POLLIN, 0};
    const int r = ::poll(&p, 1, kPollMs);
    if (r < 0 && errno != EINTR) return AVERROR(errno);
    if (r <= 0) continue;  // nothing yet, or a signal: the stop again
    const ssize_t n = ::read(in->fd, buf, static_cast<size_t>(size));
    if (n > 0) return static_cast<int>(n);
    if (n == 0) return AVERROR_EOF;  // every writer gone
    if (errno != EINTR && errno != EAGAIN) return AVERROR(errno);
  }
}

// HDR to SDR (an HDR input's frames, mapped as they are read). Each code value's display
// light in nits, by BT.2100's PQ EOTF, or for HLG its inverse OETF and the OOTF of a
// 1000-nit display (system gamma 1.2); then BT.2408's reference white (203 nits) to SDR's
// white with an extended Reinhard curve that reaches SDR's peak at 1000 nits, and BT.1886's
// gamma 2.4 back to a code value. Per channel, on the decoded R'G'B' (a 256-entry table).
double pqNits(double v) {
  const double m1 = 2610.0 / 16384.0, m2 = 2523.0 / 4096.0 * 128.0;
  const double c1 = 3424.0 / 4096.0, c2 = 2413.0 / 4096.0 * 32.0, c3 = 2392.0 / 4096.0 * 32.0;
  const double p = std::pow(v, 1.0 / m2);
  return 10000.0 * std::pow(std::max(p - c1, 0.0) / (c2 - c3 * p), 1.0 / m1);
}

double hlgNits(double v) {
  const double a = 0.17883277, b = 1.0 - 4.0 * a, c = 0.5 - a * std::log(4.0 * a);
  const double e = v <= 0.5 ? v * v / 3.0 : (std::exp((v - c) / a) + b) / 12.0;
  return 1000.0 * std::pow(e, 1.2);
}

cv::Mat hdrToSdrTable(bool pq) {
  cv::Mat lut(1, 256, CV_8U);
  for (int k = 0; k < 256; ++k) lut.at<uchar>(k) = cv::saturate_cast<uchar>(255.0 * hdrToSdr(k / 255.0, pq));
  return lut;
}

}  // namespace

double hdrLinear(double code, bool pq) { return (pq ? pqNits(code) : hlgNits(code)) / 203.0; }

double hdrToSdr(double code, bool pq) {
  const double peak = 1000.0 / 203.0;
  const double x = hdrLinear(code, pq);
  const double y = std::min(x * (1.0 + x / (peak * peak)) / (1.0 + x), 1.0);
  return std::pow(y, 1.0 / 2.4);
}

VideoReader::~VideoReader() = default;

bool VideoReader::interrupted() const { return polled_ && polled_->interrupted; }

VideoReader::VideoReader(const std::string& path, double startSeconds, const std::atomic<bool>* stop) : path_(path) {
  std::error_code ec;
  const bool pattern = io::isSequencePattern(path);
  if (!pattern && !std::filesystem::exists(path, ec)) throw VideoError(path, "no such file");
  if (!pattern && std::filesystem::is_regular_file(path, ec) && std::filesystem::file_size(path, ec) == 0)
    throw VideoError(path, "empty file (0 bytes)");
  AVFormatContext* raw = nullptr;
  if (const std::string why = formatLibraryError(); !why.empty()) throw VideoError(path, why);
  struct stat node{};
  if (stop && !pattern && ::stat(path.c_str(), &node) == 0 &&
      (S_ISFIFO(node.st_mode) || S_ISCHR(node.st_mode) || S_ISSOCK(node.st_mode))) {
    polled_.reset(new PolledInput);
    polled_->stop = stop;
    // Opened without waiting for a writer (a FIFO's open blocks until one comes), then
    // read blocking again: the poll does the waiting.
    polled_->fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (polled_->fd < 0) throw VideoError(path, std::string("cannot open: ") + std::strerror(errno));
    ::fcntl(polled_->fd, F_SETFL, ::fcntl(polled_->fd, F_GETFL) & ~O_NONBLOCK);
    constexpr int kBuffer = 1 << 16;
    auto* buffer = static_cast<unsigned char*>(av_malloc(kBuffer));
    if (!buffer) throw std::bad_alloc();
    polled_->io = avio_alloc_context(buffer, kBuffer, 0, polled_.get(), polledRead, nullptr, nullptr);
    if (!polled_->io) {
      av_free(buffer);
      throw std::bad_alloc();
    }
    raw = avformat_alloc_context();
    if (!raw) throw std::bad_alloc();
    raw->pb = polled_->io;
    raw->flags |= AVFMT_FLAG_CUSTOM_IO;
  }
  int r = avformat_open_input(&raw, path.c_str(), nullptr, nullptr);  // frees raw when it fails
  if (r < 0 && interrupted()) throw VideoError(path, "interrupted while waiting for its first data");
  if (r < 0) throw VideoError(path, "cannot open as video: " + averr(r));
  fmt_.reset(raw);
  r = avformat_find_stream_info(fmt_.get(), nullptr);
  if (r < 0 && interrupted()) throw VideoError(path, "interrupted while waiting for its first data");
  if (r < 0) throw VideoError(path, "cannot read stream info: " + averr(r));

  // The best video stream that is not an attached picture (cover art).
  for (unsigned i = 0; i < fmt_->nb_streams; ++i) {
    const AVStream* s = fmt_->streams[i];
    if (s->codecpar->codec_type == AVMEDIA_TYPE_VIDEO && !(s->disposition & AV_DISPOSITION_ATTACHED_PIC)) {
      if (videoStream_ < 0) videoStream_ = static_cast<int>(i);
    }
  }
  const int best = av_find_best_stream(fmt_.get(), AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  if (best >= 0 && !(fmt_->streams[best]->disposition & AV_DISPOSITION_ATTACHED_PIC)) videoStream_ = best;
  if (videoStream_ < 0) throw VideoError(path, "no video stream");

  AVStream* st = fmt_->streams[videoStream_];
  const AVCodec* codec = avcodec_find_decoder(st->codecpar->codec_id);
  if (!codec) throw VideoError(path, std::string("no decoder for ") + avcodec_get_name(st->codecpar->codec_id));
  dec_.reset(avcodec_alloc_context3(codec));
  if (!dec_) throw std::bad_alloc();
  r = avcodec_parameters_to_context(dec_.get(), st->codecpar);
  if (r < 0) throw VideoError(path, "decoder parameters: " + averr(r));
  dec_->thread_count = 2;
  r = avcodec_open2(dec_.get(), codec, nullptr);
  if (r < 0) throw VideoError(path, "cannot open decoder: " + averr(r));

  info_.width = st->codecpar->width;
  info_.height = st->codecpar->height;
  if (info_.width <= 0 || info_.height <= 0) throw VideoError(path, "video stream has no frame size");
  info_.timeBase = st->time_base;
  info_.frameRate = av_guess_frame_rate(fmt_.get(), st, nullptr);
  if (info_.frameRate.num <= 0 || info_.frameRate.den <= 0) info_.frameRate = {25, 1};
  const double streamStart = st->start_time != AV_NOPTS_VALUE ? static_cast<double>(st->start_time) * av_q2d(st->time_base) : 0.0;
  if (st->duration > 0) {
    info_.durationSeconds = static_cast<double>(st->duration) * av_q2d(st->time_base);
    endSeconds_ = streamStart + info_.durationSeconds;
  } else if (fmt_->duration > 0) {
    // The container's duration counts from its earliest stream (audio may start first).
    info_.durationSeconds = static_cast<double>(fmt_->duration) / AV_TIME_BASE;
    endSeconds_ = (fmt_->start_time != AV_NOPTS_VALUE ? static_cast<double>(fmt_->start_time) / AV_TIME_BASE : 0.0) +
                  info_.durationSeconds;
  }
  exactFrameCount_ = st->nb_frames;
  info_.frameCountEstimate = st->nb_frames > 0 ? st->nb_frames
                                               : static_cast<int64_t>(std::llround(info_.durationSeconds * av_q2d(info_.frameRate)));
  info_.codecName = codec->name;
  if (st->start_time != AV_NOPTS_VALUE) info_.startSeconds = static_cast<double>(st->start_time) * av_q2d(st->time_base);
  info_.colorRange = st->codecpar->color_range;
  info_.colorPrimaries = st->codecpar->color_primaries;
  info_.colorTransfer = st->codecpar->color_trc;
  info_.colorSpace = st->codecpar->color_space;
  // 8-bit SDR BT.709 out, whatever came in: an HDR transfer is mapped to SDR and a wide
  // gamut (BT.2020's primaries) to BT.709's as the frames are read, and the description
  // becomes BT.709's, which the output is written and tagged with.
  const AVColorTransferCharacteristic trc = info_.colorTransfer;
  const bool bt2020Matrix = info_.colorSpace == AVCOL_SPC_BT2020_NCL || info_.colorSpace == AVCOL_SPC_BT2020_CL;
  yuvMatrix_ = swsMatrix(info_.colorSpace, info_.height);
  fullRange_ = info_.colorRange == AVCOL_RANGE_JPEG;
  const bool pq = trc == AVCOL_TRC_SMPTE2084;
  if (pq || trc == AVCOL_TRC_ARIB_STD_B67) info_.hdr = pq ? "PQ" : "HLG";
  wideGamut_ = info_.colorPrimaries == AVCOL_PRI_BT2020;
  if (wideGamut_) {
    codeToLinear_.resize(256);
    for (int k = 0; k < 256; ++k)
      codeToLinear_[static_cast<size_t>(k)] =
          static_cast<float>(info_.hdr.empty() ? std::pow(k / 255.0, 2.4) : hdrLinear(k / 255.0, pq));
  } else if (!info_.hdr.empty()) {
    hdrLut_ = hdrToSdrTable(pq);
  }
  if (!info_.hdr.empty() || bt2020Matrix || trc == AVCOL_TRC_BT2020_10 || trc == AVCOL_TRC_BT2020_12 ||
      info_.colorPrimaries == AVCOL_PRI_BT2020) {
    info_.colorPrimaries = AVCOL_PRI_BT709;
    info_.colorTransfer = AVCOL_TRC_BT709;
    info_.colorSpace = AVCOL_SPC_BT709;
  }
  // The display matrix says how a player turns the stored frames; hedcut turns them
  // itself, so that every output (PNG frames too) is upright and players agree. As in
  // ffmpeg's autorotate: the clockwise angle is minus the matrix's rotation.
  size_t matrixSize = 0;
  if (const uint8_t* m = av_stream_get_side_data(st, AV_PKT_DATA_DISPLAYMATRIX, &matrixSize); m && matrixSize >= 36) {
    const double theta = -av_display_rotation_get(reinterpret_cast<const int32_t*>(m));
    if (std::isfinite(theta)) info_.rotation = ((static_cast<int>(std::lround(theta / 90.0)) % 4) + 4) % 4 * 90;
  }
  storedWidth_ = info_.width;
  storedHeight_ = info_.height;
  // Non-square pixels (anamorphic DVD and broadcast video: 720 x 576 at 16:11 shows as
  // 1048 x 576): drawn at the display width, as ffmpeg's scale=iw*sar:ih does, since dots
  // and lines drawn on the stored grid would show stretched. Kept even, as H.264 wants.
  AVRational sar = st->sample_aspect_ratio.num > 0 && st->sample_aspect_ratio.den > 0 ? st->sample_aspect_ratio
                                                                                      : st->codecpar->sample_aspect_ratio;
  squareWidth_ = storedWidth_;
  if (sar.num > 0 && sar.den > 0 && av_cmp_q(sar, AVRational{1, 1}) != 0) {
    av_reduce(&sar.num, &sar.den, sar.num, sar.den, 1 << 20);
    const double w = static_cast<double>(storedWidth_) * av_q2d(sar);
    if (w >= 2.0 && w <= 65536.0) {
      info_.sampleAspect = sar;
      squareWidth_ = std::max(2, 2 * static_cast<int>(std::lround(w / 2.0)));
      info_.width = squareWidth_;
    }
  }
  if (info_.rotation == 90 || info_.rotation == 270) std::swap(info_.width, info_.height);
  info_.imageSequence = std::strstr(fmt_->iformat->name, "image2") != nullptr;

  frame_ = makeFrame();
  pkt_ = makePacket();
  if (startSeconds > 0.0) seek(startSeconds);
}

void VideoReader::seek(double startSeconds) {
  if (nextIndex_ > 0 || startPts_ != AV_NOPTS_VALUE) throw VideoError(path_, "seek after reading (internal error)");
  if (startSeconds <= 0.0) return;
  const AVStream* st = fmt_->streams[videoStream_];
  startPts_ = static_cast<int64_t>(std::llround(startSeconds / av_q2d(st->time_base)));
  if (st->start_time != AV_NOPTS_VALUE) startPts_ += st->start_time;
  const int r = av_seek_frame(fmt_.get(), videoStream_, startPts_, AVSEEK_FLAG_BACKWARD);
  if (r < 0) throw VideoError(path_, "cannot seek to " + std::to_string(startSeconds) + " s: " + averr(r));
  if (info_.frameCountEstimate > 0)
    info_.frameCountEstimate = std::max<int64_t>(
        0, info_.frameCountEstimate - static_cast<int64_t>(std::llround(startSeconds * av_q2d(info_.frameRate))));
}

void VideoReader::convert(const AVFrame& f, DecodedFrame& out) {
  // Every frame comes out at the stream's first size: a stream whose size changes midway
  // (an image sequence of mixed sizes, a spliced broadcast) is scaled to it, so the
  // frames that follow stay one clip for the flow, the warm start and the encoder.
  if (f.width != storedWidth_ || f.height != storedHeight_) ++resized_;
  if (!sws_ || swsW_ != f.width || swsH_ != f.height || swsFmt_ != f.format) {
    sws_.reset(sws_getContext(f.width, f.height, static_cast<AVPixelFormat>(f.format), squareWidth_, storedHeight_,
                              AV_PIX_FMT_BGR24, kSwsFlags, nullptr, nullptr, nullptr));
    if (!sws_) throw VideoError(path_, "cannot convert the decoded pixel format");
    // The stream's YCbCr matrix and range (swscale assumes BT.601's studio range unless
    // told; a yuvj format is full range whatever it is told).
    setSwsYuv(sws_.get(), yuvMatrix_, fullRange_ || f.color_range == AVCOL_RANGE_JPEG ? 1 : -1, true);
    swsW_ = f.width;
    swsH_ = f.height;
    swsFmt_ = f.format;
  }
  // Through padded rows (scaleToPacked, av.h), and the frame is copied out below.
  const cv::Mat stored = scaleToPacked(sws_.get(), f, squareWidth_, storedHeight_, 3, scratch_);
  if (info_.rotation == 90) cv::rotate(stored, out.bgr, cv::ROTATE_90_CLOCKWISE);
  else if (info_.rotation == 180) cv::rotate(stored, out.bgr, cv::ROTATE_180);
  else if (info_.rotation == 270) cv::rotate(stored, out.bgr, cv::ROTATE_90_COUNTERCLOCKWISE);
  else stored.copyTo(out.bgr);
  if (!hdrLut_.empty()) cv::LUT(out.bgr, hdrLut_, out.bgr);
  if (wideGamut_) toBt709(out.bgr);
}

void VideoReader::toBt709(cv::Mat& bgr) const {
  // BT.2020's primaries to BT.709's in linear light (ITU-R BT.2087's matrix), rows and
  // columns in BGR order; a colour outside BT.709's gamut is clipped to it.
  static const float m[3][3] = {{1.1187f, -0.1006f, -0.0182f}, {-0.0083f, 1.1329f, -0.1246f}, {-0.0728f, -0.5876f, 1.6605f}};
  // Back to code values through a table over the square root of the light: fine near
  // black, where BT.1886's curve is steep.
  constexpr int kSteps = 4096;
  static const std::vector<uchar> encode = [] {
    std::vector<uchar> t(kSteps);
    for (int i = 0; i < kSteps; ++i)
      t[static_cast<size_t>(i)] = cv::saturate_cast<uchar>(255.0 * std::pow(i / double(kSteps - 1), 2.0 / 2.4));
    return t;
  }();
  const bool hdr = !info_.hdr.empty();
  const float peak2 = static_cast<float>((1000.0 / 203.0) * (1000.0 / 203.0));
  for (int y = 0; y < bgr.rows; ++y) {
    uchar* p = bgr.ptr<uchar>(y);
    for (int x = 0; x < bgr.cols; ++x, p += 3) {
      const float c[3] = {codeToLinear_[p[0]], codeToLinear_[p[1]], codeToLinear_[p[2]]};
      for (int ch = 0; ch < 3; ++ch) {
        float v = std::max(m[ch][0] * c[0] + m[ch][1] * c[1] + m[ch][2] * c[2], 0.0f);
        // HDR: the same curve to SDR's white as hdrToSdr's.
        if (hdr) v = v * (1.0f + v / peak2) / (1.0f + v);
        v = std::min(v, 1.0f);
        p[ch] = encode[static_cast<size_t>(std::lround(std::sqrt(v) * (kSteps - 1)))];
      }
    }
  }
}

bool VideoReader::receive(DecodedFrame& out) {
  for (;;) {
    const int r = avcodec_receive_frame(dec_.get(), frame_.get());
    if (r == AVERROR(EAGAIN)) return false;
    if (r == AVERROR_EOF) {
      done_ = true;
      return false;
    }
    if (r < 0) {
      ++corrupt_;
      continue;
    }
    // A frame the decoder had to conceal errors in still comes out; count it.
    if ((frame_->flags & AV_FRAME_FLAG_CORRUPT) || frame_->decode_error_flags) ++corrupt_;
    int64_t pts = frame_->best_effort_timestamp;
    if (pts == AV_NOPTS_VALUE) pts = frame_->pts;
    if (pts == AV_NOPTS_VALUE)  // no timestamps at all: from the frame rate
      pts = av_rescale_q(nextIndex_, av_inv_q(info_.frameRate), info_.timeBase);
    if (startPts_ != AV_NOPTS_VALUE && pts < startPts_) {
      av_frame_unref(frame_.get());
      continue;
    }
    const int64_t nominal = av_rescale_q(1, av_inv_q(info_.frameRate), info_.timeBase);
    // Timestamps that go back (streams spliced together, each from its own clock; a
    // clock that wrapped): the frames from there on follow the last one at the nominal
    // rate, shifted by as much as it takes, instead of being squeezed after it by the
    // writer (which needs rising timestamps) a tick apart.
    pts += ptsShift_;
    if (lastPts_ != AV_NOPTS_VALUE && pts <= lastPts_) {
      ptsShift_ += lastPts_ + std::max<int64_t>(nominal, 1) - pts;
      pts = lastPts_ + std::max<int64_t>(nominal, 1);
      ++jumps_;
    }
    // Damaged data the demuxer resynchronised past shows as a gap in the timestamps:
    // count the frames it swallowed (a variable-rate stream's longer gaps, over 2.5
    // nominal frames, count too; it is only a warning).
    if (lastPts_ != AV_NOPTS_VALUE && nominal > 0 && pts - lastPts_ > (5 * nominal) / 2)
      lost_ += (pts - lastPts_) / nominal - 1;
    lastPts_ = pts;
    convert(*frame_, out);
    out.pts = pts;
    out.seconds = static_cast<double>(pts) * av_q2d(info_.timeBase) - info_.startSeconds;
    out.index = nextIndex_++;
    lastSeconds_ = out.seconds;
    av_frame_unref(frame_.get());
    return true;
  }
}

bool VideoReader::read(DecodedFrame& out) {
  for (;;) {
    if (receive(out)) return true;
    if (done_) {
      // A container that states its frame count and delivered fewer was cut short.
      if (exactFrameCount_ > 0 && startPts_ == AV_NOPTS_VALUE && nextIndex_ < exactFrameCount_) truncated_ = true;
      // One that states its duration and whose frames stop well before it, likewise.
      const double frame = 1.0 / av_q2d(info_.frameRate);
      if (endSeconds_ > 0 && nextIndex_ > 0 && info_.startSeconds + lastSeconds_ + 3 * frame < endSeconds_)
        truncated_ = true;
      return false;
    }
    if (flushing_) {
      // The decoder is drained only by receive(); EAGAIN while flushing means nothing
      // more will come.
      done_ = true;
      return false;
    }
    if (!pending_) {
      const int r = av_read_frame(fmt_.get(), pkt_.get());
      if (r < 0) {
        const bool atEnd = r == AVERROR_EOF || (fmt_->pb && avio_feof(fmt_->pb));
        if (!atEnd && ++consecutiveErrors_ <= 1000) {
          ++corrupt_;  // damaged data mid-file: the demuxer resynchronises on the next read
          continue;
        }
        if (r != AVERROR_EOF && !interrupted()) truncated_ = true;  // the data stops inside a packet
        avcodec_send_packet(dec_.get(), nullptr);  // drain
        flushing_ = true;
        continue;
      }
      consecutiveErrors_ = 0;
      if (pkt_->stream_index != videoStream_) {
        if (sink_) sink_(*pkt_);
        av_packet_unref(pkt_.get());
        continue;
      }
      if (pkt_->flags & AV_PKT_FLAG_CORRUPT) ++corrupt_;
    }
    const int s = avcodec_send_packet(dec_.get(), pkt_.get());
    if (s == AVERROR(EAGAIN)) {
      pending_ = true;  // receive first, then send this packet again
      continue;
    }
    pending_ = false;
    if (s < 0 && s != AVERROR_EOF) ++corrupt_;  // the decoder rejected it: skip
    av_packet_unref(pkt_.get());
  }
}

}  // namespace hedcut::video
