#pragma once
// Demuxes and decodes the best video stream of any input libav reads (files, and image
// sequences such as frames/%04d.png through the image2 demuxer), one BGR frame at a
// time, so memory stays flat however long the input. Packets of the other streams that
// the writer may copy (audio) are handed out as they are read.
//
// Errors: open() throws VideoError naming the file (missing, not a media file, no
// video stream, no decoder). During reading, a packet the decoder rejects is skipped and
// counted (corruptPackets()); a read error before the end (a truncated file) ends the
// stream early and sets truncated().
#include <opencv2/core.hpp>

#include <cstdint>
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "av.h"

namespace hedcut::video {

struct VideoInfo {
  int width = 0, height = 0;
  AVRational timeBase{1, 25};    // of the video stream: frame timestamps are in this
  AVRational frameRate{25, 1};   // average (or guessed) frame rate
  double durationSeconds = 0.0;  // 0 if unknown
  int64_t frameCountEstimate = 0;  // 0 if unknown
  std::string codecName;
  bool imageSequence = false;
  // Clockwise degrees (0, 90, 180, 270) the frames are turned by to be upright, from the
  // stream's display matrix (a phone clip's rotation); width and height above are the
  // upright frames'. read() returns upright frames.
  int rotation = 0;
  double startSeconds = 0.0;  // the video stream's start time: frame times count from it
  // Colour description of the input, kept in the output (AVCOL_* values).
  AVColorRange colorRange = AVCOL_RANGE_UNSPECIFIED;
  AVColorPrimaries colorPrimaries = AVCOL_PRI_UNSPECIFIED;
  AVColorTransferCharacteristic colorTransfer = AVCOL_TRC_UNSPECIFIED;
  AVColorSpace colorSpace = AVCOL_SPC_UNSPECIFIED;
  // The stored pixels' shape, width over height ({1, 1}: square, also when the file says
  // nothing). Frames of other pixels are scaled to their display width, so that read()
  // returns square pixels and width above is that display width.
  AVRational sampleAspect{1, 1};
  // An HDR input's transfer ("PQ" or "HLG"; empty for SDR): its frames are mapped to SDR
  // BT.709 as they are read (hedcut draws and writes 8-bit SDR), and the colour
  // description above is then BT.709's, which the output is tagged with.
  std::string hdr;
};

// An HDR code value in [0, 1] (PQ, or HLG) as SDR BT.709 shows it, in [0, 1]: the
// mapping a reader of an HDR input applies to its frames (reader.cpp says how).
double hdrToSdr(double code, bool pq);
// Its light relative to SDR's white (BT.2408's 203 nits), before the curve to SDR.
double hdrLinear(double code, bool pq);

struct DecodedFrame {
  cv::Mat bgr;          // CV_8UC3
  int64_t pts = 0;      // in VideoInfo::timeBase, as stored in the file
  double seconds = 0.0;  // from the stream's start (VideoInfo::startSeconds)
  int64_t index = 0;    // 0-based, in decode order of this reader
};

class VideoReader {
 public:
  // Opens `path`; when startSeconds > 0, seeks there (to the key frame before it) and
  // drops the frames before startSeconds.
  // `stop`, if given, is polled while a pipe, FIFO or device waits for data (a stalled
  // writer): set, the wait ends, the open throws and a read ends the stream (interrupted()).
  explicit VideoReader(const std::string& path, double startSeconds = 0.0, const std::atomic<bool>* stop = nullptr);
  // Virtual so that a program (or a test) can stand in another frame source, or one that
  // fails, for the frame loop (job/video_job.h).
  virtual ~VideoReader();
  VideoReader(const VideoReader&) = delete;
  VideoReader& operator=(const VideoReader&) = delete;
  // The same seek, once, before the first read(): so that an input that can be opened only
  // once (a pipe or FIFO) is opened once, and its rate known before choosing the start.
  void seek(double startSeconds);

  const VideoInfo& info() const { return info_; }
  const std::string& path() const { return path_; }
  AVFormatContext* format() const { return fmt_.get(); }
  int videoStreamIndex() const { return videoStream_; }

  // Called with every packet of a non-video stream (the reader keeps ownership).
  void setOtherPacketSink(std::function<void(const AVPacket&)> sink) { sink_ = std::move(sink); }

  // The next frame; false at the end of the stream.
  virtual bool read(DecodedFrame& out);

  // Packets the demuxer or decoder rejected, plus frames missing from the timestamp
  // sequence where damaged data was skipped.
  int64_t corruptPackets() const { return corrupt_ + lost_; }
  bool truncated() const { return truncated_; }
  // The stream ended because `stop` was set while the input waited for data.
  bool interrupted() const;
  struct PolledInput;  // (reader.cpp's; named here for its read callback)
  // Times the timestamps went back (a spliced stream), each then continued after the last.
  int64_t timestampJumps() const { return jumps_; }
  // Frames decoded at another size than the stream's first, and scaled to it.
  int64_t resizedFrames() const { return resized_; }

 private:
  bool receive(DecodedFrame& out);
  void convert(const AVFrame& f, DecodedFrame& out);

  std::string path_;
  // A pipe, FIFO or device is read through hedcut's own I/O, which polls (PolledInput in
  // reader.cpp); declared before fmt_, so that it outlives the demuxer that reads it.
  struct PolledInputDeleter {
    void operator()(PolledInput* p) const;
  };
  std::unique_ptr<PolledInput, PolledInputDeleter> polled_;
  InputFormatPtr fmt_;
  CodecContextPtr dec_;
  SwsPtr sws_;
  cv::Mat scratch_;  // swscale's padded destination (convert())
  FramePtr frame_;
  PacketPtr pkt_;
  int videoStream_ = -1;
  VideoInfo info_;
  std::function<void(const AVPacket&)> sink_;
  int64_t startPts_ = AV_NOPTS_VALUE;
  int64_t nextIndex_ = 0;
  int64_t corrupt_ = 0;
  int64_t resized_ = 0;
  int storedWidth_ = 0, storedHeight_ = 0;  // the frames' size as stored, before the rotation
  int squareWidth_ = 0;  // the width they are scaled to for square pixels (storedWidth_ when square)
  cv::Mat hdrLut_;       // an HDR input's code values to SDR BT.709's, per channel (empty: none)
  int yuvMatrix_ = 0;    // the input's YCbCr matrix (SWS_CS_*, swsMatrix)
  bool fullRange_ = false;  // its YCbCr is full range (JPEG's), not studio
  // A BT.2020 input's R'G'B' to BT.709's in linear light (toBt709); with `hdr`, each code
  // value's light relative to SDR white, else BT.1886's gamma.
  bool wideGamut_ = false;
  std::vector<float> codeToLinear_;
  void toBt709(cv::Mat& bgr) const;
  bool truncated_ = false;
  bool flushing_ = false;
  bool pending_ = false;  // pkt_ holds a video packet the decoder refused with EAGAIN
  int64_t exactFrameCount_ = 0;
  int consecutiveErrors_ = 0;
  double lastSeconds_ = 0.0;
  double endSeconds_ = 0.0;  // the stated end, absolute stream time (0: unknown)
  int64_t lastPts_ = AV_NOPTS_VALUE;
  int64_t ptsShift_ = 0, jumps_ = 0;  // added to every pts since the timestamps last went back
  int64_t lost_ = 0;
  bool done_ = false;
  int swsW_ = 0, swsH_ = 0, swsFmt_ = -1;
};

}  // namespace hedcut::video
