#pragma once
// Encodes frames to H.264 (libx264, yuv420p) in MP4 or Matroska by the output's
// extension, to an animated GIF (.gif: libav's GIF encoder on 256 colours, looping), or
// to an image sequence (a name with %d, such as frames/%04d.png: each frame a PNG, JPEG
// or TIFF by the extension, written as a still is, io::writeImageAtomic). Keeps the frame
// timestamps as given (variable frame rate included),
// and copies the audio streams of a source reader without re-encoding where the
// container can hold their codec; the others are converted to AAC (decode, resample to
// planar float, re-frame to the encoder's frame size, encode).
//
// A file is written under a temporary name beside the output and renamed by finish()
// (a sequence's frames each by their own write), so the output name only ever holds a
// whole, playable file. Errors throw VideoError
// naming the output.
#include <opencv2/core.hpp>

#include <array>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "av.h"
#include "io/temp_name.h"

namespace hedcut::video {

class AacConverter;

// The containers a clip is offered as, by extension without the dot: H.264 in the first
// three, the GIF's own frames in the last (a batch's --clips-as; the writer's advice).
inline const std::vector<std::string> kClipOutputTypes{"mp4", "mkv", "mov", "gif"};

class VideoReader;

struct WriterConfig {
  int width = 0, height = 0;       // of the frames passed to write()
  AVRational timeBase{1, 25};      // of the pts passed to write()
  AVRational frameRate{25, 1};     // nominal, for the encoder's rate control
  int crf = 18;                    // libx264 constant rate factor
  std::string preset = "fast";     // libx264 preset
  bool noBFrames = false;          // decode order = display order (parts that join by copy)
  int64_t ptsOffset = 0;           // subtracted from every pts (a --start offset)
  double startSeconds = 0.0;       // audio before this is dropped, the rest shifted
  // The source's video start time: the one time origin of video, audio and --start, so
  // that audio keeps its offset from the video (a .ts whose video starts at 0.08 s).
  double originSeconds = 0.0;
  // Colour description written with the video. The range is also encoded (full range
  // gives Y = gray exactly); the others only tag (a gray picture has the same Y under
  // every matrix). Unspecified: limited range, BT.601 up to 576 lines, BT.709 above.
  AVColorRange colorRange = AVCOL_RANGE_UNSPECIFIED;
  AVColorPrimaries colorPrimaries = AVCOL_PRI_UNSPECIFIED;
  AVColorTransferCharacteristic colorTransfer = AVCOL_TRC_UNSPECIFIED;
  AVColorSpace colorSpace = AVCOL_SPC_UNSPECIFIED;
  // The frames are colour (BGR): image sequences are written as colour pictures instead of
  // grey ones (H.264 is yuv420p either way).
  bool colour = false;
  // A GIF's 256 colours: the ramp from ink to paper (RGB), of which every colour frame of
  // the hedcut style is made (io::toOutput); grey frames take the grey ramp.
  std::array<std::uint8_t, 3> ink{0, 0, 0}, paper{255, 255, 255};
};

class VideoWriter {
 public:
  // `audioSource` may be null; its non-video streams are mapped for copy.
  VideoWriter(const std::string& path, const WriterConfig& config, const VideoReader* audioSource,
              std::function<void(const std::string&)> warn);
  // The writing calls are virtual so that a program (or a test) can wrap or stand in for
  // the encoder under the frame loop (job/video_job.h).
  virtual ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // An 8-bit gray (CV_8UC1) or BGR (CV_8UC3) frame of the configured size.
  virtual void write(const cv::Mat& frame, int64_t pts);
  // A packet of the source's other streams, as read; ignored if its stream is not mapped.
  // Audio is cut to the video's span: a packet is held until a frame ends after it
  // starts, and those that start after the last frame's end are dropped at finish().
  virtual void writeOtherPacket(const AVPacket& pkt);
  // Drains the encoder, writes the trailer and renames the file into place. Throws,
  // leaving any file already at the output's name as it was, when no frame was written.
  virtual void finish();

  int64_t framesWritten() const { return frames_; }
  bool padded() const { return padW_ != config_.width || padH_ != config_.height; }

 private:
  void drain(bool flush);
  void encode(int64_t pts);  // frame_ as filled, at this pts
  void writeOtherNow(const AVPacket& pkt);
  // Writes the held packets that start before `seconds` (output time).
  void releaseHeld(double seconds);
  double packetSeconds(const AVPacket& pkt) const;  // its start, output time

  std::string path_, tmpPath_;
  // Declared before the libav objects, so it is destroyed after them: the file is closed
  // before it is removed, also when the constructor throws after opening it.
  io::TempFile tmp_;
  WriterConfig config_;
  std::function<void(const std::string&)> warn_;
  OutputFormatPtr fmt_;
  CodecContextPtr enc_;
  SwsPtr sws_;
  cv::Mat src_;  // swscale's padded source (write())
  FramePtr frame_;
  PacketPtr pkt_;
  AVStream* videoStream_ = nullptr;
  // Per input stream of the other packets: the shift that keeps their timestamps rising
  // across a splice (writeOtherPacket).
  struct Continuity {
    int64_t shift = 0, last = AV_NOPTS_VALUE, lastEnd = AV_NOPTS_VALUE;
    bool said = false;
  };
  std::map<int, Continuity> continuity_;
  // The time origin (config_.originSeconds + startSeconds) in time base tb.
  int64_t startIn(AVRational tb) const;
  // Input audio streams converted to AAC (audio_convert.h), by input stream index.
  std::vector<std::pair<int, std::unique_ptr<AacConverter>>> transcodes_;
  std::vector<int> streamMap_;                 // input stream -> output stream, -1 unmapped
  std::vector<AVRational> inputTimeBases_;
  int padW_ = 0, padH_ = 0;
  int swsFormat_ = -1;
  int64_t frames_ = 0;
  int64_t lastPts_ = AV_NOPTS_VALUE;
  double videoEnd_ = 0.0;  // end of the last frame written, output seconds
  std::deque<PacketPtr> held_;
  bool finished_ = false;
  bool imageSequence_ = false;
  bool gif_ = false;
  // A frame as the GIF's palette indices (the ramp of WriterConfig::ink and ::paper).
  void toPaletteIndices(const cv::Mat& frame);
  void makeGifPalette();
  // The ramp's ends: WriterConfig::ink and ::paper for colour frames, black and white for grey.
  std::array<std::uint8_t, 3> gifInk_{0, 0, 0}, gifPaper_{255, 255, 255};
  std::array<std::uint32_t, 256> gifPalette_{};  // AV_PIX_FMT_PAL8's 0xAARRGGBB
  std::array<std::uint8_t, 256> gifIndex_{};     // a ramp step -> its colour's palette entry
  bool gifThinnedSaid_ = false;
  int64_t lastGifCs_ = AV_NOPTS_VALUE;  // the last GIF frame written, hundredths of a second
};

}  // namespace hedcut::video
