#include "segment_media.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <filesystem>
#include <memory>

#include "audio_convert.h"
#include "io/image_io.h"
#include "reader.h"
#include "writer.h"

namespace hedcut::video {

namespace fs = std::filesystem;

int openContainer(const std::string& path, InputFormatPtr& fmt) {
  AVFormatContext* raw = nullptr;
  int r = avformat_open_input(&raw, path.c_str(), nullptr, nullptr);
  if (r < 0) return r;
  fmt.reset(raw);
  return avformat_find_stream_info(fmt.get(), nullptr);
}


int openVideo(const std::string& path, InputFormatPtr& fmt) {
  if (const int r = openContainer(path, fmt); r < 0) throw VideoError(path, "cannot open: " + averr(r));
  const int vs = av_find_best_stream(fmt.get(), AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  if (vs < 0) throw VideoError(path, "no video stream");
  return vs;
}

ClipScan scanClip(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw VideoError(path, "no such file");
  if (fs::is_regular_file(path, ec) && fs::file_size(path, ec) == 0) throw VideoError(path, "empty file (0 bytes)");
  InputFormatPtr fmt;
  const int vs = openVideo(path, fmt);
  const AVStream* st = fmt->streams[vs];
  ClipScan c;
  c.timeBase = st->time_base;
  c.frameRate = st->avg_frame_rate.num > 0 ? st->avg_frame_rate : st->r_frame_rate;
  c.startTime = st->start_time != AV_NOPTS_VALUE ? st->start_time : 0;
  // The size the parts are drawn at: upright and of square pixels, as the reader gives
  // the frames (a phone clip's rotation, an anamorphic clip's display width), not as stored.
  {
    const VideoReader frames(path);
    c.width = frames.info().width;
    c.height = frames.info().height;
  }
  for (unsigned i = 0; i < fmt->nb_streams; ++i)
    if (static_cast<int>(i) != vs) fmt->streams[i]->discard = AVDISCARD_ALL;
  std::vector<std::pair<int64_t, char>> frames;
  PacketPtr pkt = makePacket();
  int r = 0;
  while ((r = av_read_frame(fmt.get(), pkt.get())) >= 0) {
    if (pkt->stream_index == vs) {
      const int64_t t = pkt->pts != AV_NOPTS_VALUE ? pkt->pts : pkt->dts;
      if (t != AV_NOPTS_VALUE) frames.emplace_back(t, (pkt->flags & AV_PKT_FLAG_KEY) ? 1 : 0);
    }
    av_packet_unref(pkt.get());
  }
  if (r != AVERROR_EOF) throw VideoError(path, "cannot read to the end: " + averr(r));
  std::sort(frames.begin(), frames.end());
  for (const auto& [t, k] : frames) {
    c.pts.push_back(t);
    c.key.push_back(k);
  }
  if (c.pts.empty()) throw VideoError(path, "no video frames");
  return c;
}

std::vector<double> thumbnailChanges(const std::string& path, const ClipScan& clip, size_t from, size_t to) {
  VideoReader reader(path);
  if (from > 0) reader.seek(clip.seconds(from - 1));
  std::vector<double> change(to - from, 0.0);
  cv::Mat prev;
  DecodedFrame f;
  size_t frame = from > 0 ? from - 1 : 0;
  while (frame < to && reader.read(f)) {
    // The reader drops the frames before the seek; map this one to its index by time.
    const double s = f.seconds;
    while (frame + 1 < clip.pts.size() && clip.seconds(frame) + 1e-9 < s) ++frame;
    cv::Mat g, small;
    cv::cvtColor(f.bgr, g, cv::COLOR_BGR2GRAY);
    cv::resize(g, small, cv::Size(48, 27), 0, 0, cv::INTER_AREA);
    small.convertTo(small, CV_32F, 1.0 / 255.0);
    if (!prev.empty() && frame >= from && frame < to) {
      cv::Mat d;
      cv::absdiff(small, prev, d);
      change[frame - from] = cv::mean(d)[0];
    }
    prev = small;
    ++frame;
  }
  return change;
}

PartCheck checkPart(const std::string& part, int64_t frames, int width, int height, const std::vector<uint8_t>* extradata) {
  PartCheck c;
  std::error_code ec;
  if (!fs::exists(part, ec)) {
    c.why = "missing";
    return c;
  }
  InputFormatPtr fmt;
  const int opened = openContainer(part, fmt);
  if (!fmt) {
    c.why = "cannot be opened (not a whole video file)";
    return c;
  }
  if (opened < 0 || fmt->nb_streams != 1 || fmt->streams[0]->codecpar->codec_type != AVMEDIA_TYPE_VIDEO) {
    c.why = "not a part of one video stream (as hedcut run-segment writes)";
    return c;
  }
  const AVCodecParameters* par = fmt->streams[0]->codecpar;
  c.extradata.assign(par->extradata, par->extradata + par->extradata_size);
  if (par->width != width || par->height != height) {
    c.why = std::to_string(par->width) + "x" + std::to_string(par->height) + ", the clip is " + std::to_string(width) +
            "x" + std::to_string(height);
    return c;
  }
  if (extradata && c.extradata != *extradata) {
    c.why = "encoded with other settings than the first part (it cannot join by stream copy)";
    return c;
  }
  PacketPtr pkt = makePacket();
  int64_t last = AV_NOPTS_VALUE;
  int r;
  while ((r = av_read_frame(fmt.get(), pkt.get())) >= 0) {
    const int64_t pts = pkt->pts, dts = pkt->dts;
    av_packet_unref(pkt.get());
    if (pts == AV_NOPTS_VALUE || (dts != AV_NOPTS_VALUE && dts != pts)) {
      c.why = "frames out of display order (not written without B-frames)";
      return c;
    }
    if ((last == AV_NOPTS_VALUE && pts != 0) || (last != AV_NOPTS_VALUE && pts <= last)) {
      c.why = "its timestamps do not rise from 0";
      return c;
    }
    last = pts;
    ++c.frames;
  }
  if (r != AVERROR_EOF) {
    c.why = "damaged after frame " + std::to_string(c.frames);
    return c;
  }
  if (c.frames != frames) {
    c.why = std::to_string(c.frames) + " frames, the manifest expects " + std::to_string(frames);
    return c;
  }
  c.ok = true;
  return c;
}


void writeCrossFade(const std::string& fromPath, const std::string& toPath, const std::vector<int64_t>& pts,
                    const std::function<WriterConfig(bool colour)>& configFor, const std::string& outPath) {
  VideoReader from(fromPath), to(toPath);
  std::unique_ptr<VideoWriter> writer;
  bool grey = true;
  const int n = static_cast<int>(pts.size());
  for (int j = 0; j < n; ++j) {
    DecodedFrame a, b;
    if (!from.read(a)) throw PathError(fromPath, "ends before its fade's frames");
    if (!to.read(b)) throw PathError(toPath, "ends before its fade's frames");
    const double wb = static_cast<double>(j + 1) / (n + 1);
    cv::Mat mix;
    cv::addWeighted(a.bgr, 1.0 - wb, b.bgr, wb, 0.0, mix);
    std::vector<cv::Mat> ch;
    cv::split(mix, ch);
    if (!writer) {
      grey = cv::countNonZero(ch[0] != ch[1]) == 0 && cv::countNonZero(ch[1] != ch[2]) == 0;
      writer = std::make_unique<VideoWriter>(outPath, configFor(!grey), nullptr, [](const std::string&) {});
    }
    writer->write(grey ? ch[0] : mix, pts[static_cast<size_t>(j)]);
  }
  if (writer) writer->finish();
}

int64_t concatenate(const std::vector<ConcatPiece>& pieces, const std::string& audioSource, const std::string& tmpPath,
                  const std::string& output, const std::function<void(const std::string&)>& warn) {
  if (pieces.empty()) throw VideoError(output, "nothing to join");
  const std::string ext = io::lowerExtension(output);
  // The input, for its audio streams (its video is skipped unread).
  InputFormatPtr in;
  const int vs = openVideo(audioSource, in);
  int r = 0;
  const AVStream* inVideo = in->streams[vs];
  const int64_t origin = inVideo->start_time != AV_NOPTS_VALUE ? inVideo->start_time : 0;
  const AVRational inTb = inVideo->time_base;

  AVFormatContext* oraw = nullptr;
  r = avformat_alloc_output_context2(&oraw, nullptr, nullptr, tmpPath.c_str());
  if (r < 0 || !oraw) throw VideoError(output, "cannot make the output: " + averr(r));
  OutputFormatPtr out(oraw);
  av_dict_copy(&out->metadata, in->metadata, 0);

  // The pieces, each shifted to where its first frame is in the input.
  struct Source {
    InputFormatPtr fmt;
    int64_t shift = 0;  // input time base
    std::string path;
  };
  std::vector<Source> sources;
  auto open = [&](const std::string& path, int64_t shift) {
    InputFormatPtr p;
    if ((r = openContainer(path, p)) < 0) throw VideoError(path, "cannot open: " + averr(r));
    sources.push_back(Source{std::move(p), shift, path});
  };
  for (const ConcatPiece& p : pieces) open(p.path, p.shift);
  AVFormatContext* first = sources.front().fmt.get();
  AVStream* ov = avformat_new_stream(out.get(), nullptr);
  if (!ov) throw std::bad_alloc();
  avcodec_parameters_copy(ov->codecpar, first->streams[0]->codecpar);
  ov->codecpar->codec_tag = 0;
  ov->time_base = first->streams[0]->time_base;
  ov->avg_frame_rate = first->streams[0]->avg_frame_rate;
  av_dict_copy(&ov->metadata, inVideo->metadata, 0);
  // The input's audio, by the conversion's own policy (video/audio_convert.h): copied
  // where the container holds its codec, else converted to AAC, else left out.
  std::vector<int> map(in->nb_streams, -1);
  std::vector<std::unique_ptr<AacConverter>> converters(in->nb_streams);
  for (unsigned s = 0; s < in->nb_streams; ++s) {
    const AVStream* ist = in->streams[s];
    if (ist->codecpar->codec_type != AVMEDIA_TYPE_AUDIO) {
      in->streams[s]->discard = AVDISCARD_ALL;
      continue;
    }
    const AudioPlan plan = audioPlan(out->oformat, ist->codecpar->codec_id);
    if (plan == AudioPlan::LeaveOut) {
      warn(audioSource + ": audio stream " + std::to_string(s) + " (" + avcodec_get_name(ist->codecpar->codec_id) +
           ") fits neither as it is nor as AAC in " + ext + "; it is left out (join into .mkv to keep it)");
      in->streams[s]->discard = AVDISCARD_ALL;
      continue;
    }
    if (plan == AudioPlan::ToAac) {
      converters[s] = std::make_unique<AacConverter>(out.get(), *ist, output);
      warn(audioSource + ": audio stream " + std::to_string(s) + " (" + avcodec_get_name(ist->codecpar->codec_id) +
           ") cannot be copied into " + ext + "; converting it to AAC");
      map[s] = converters[s]->outputIndex();
      continue;
    }
    AVStream* os = avformat_new_stream(out.get(), nullptr);
    if (!os) throw std::bad_alloc();
    avcodec_parameters_copy(os->codecpar, ist->codecpar);
    os->codecpar->codec_tag = 0;
    os->time_base = ist->time_base;
    av_dict_copy(&os->metadata, ist->metadata, 0);
    map[s] = os->index;
  }
  if ((r = avio_open(&out->pb, tmpPath.c_str(), AVIO_FLAG_WRITE)) < 0)
    throw VideoError(output, "cannot write: " + averr(r));
  if ((r = avformat_write_header(out.get(), nullptr)) < 0)
    throw VideoError(output, "cannot write the header: " + averr(r));

  // The two sources merged in time order: the parts one after another, each shifted to
  // its segment's start, and the input's audio from the first frame's time.
  PacketPtr vp = makePacket(), ap = makePacket();
  size_t part = 0;
  bool haveV = false, haveA = false, audioDone = false;
  double vTime = 0, aTime = 0, videoEnd = 0;
  int64_t written = 0;
  auto nextVideo = [&]() {
    while (part < sources.size()) {
      if (av_read_frame(sources[part].fmt.get(), vp.get()) >= 0) {
        const AVStream* ps = sources[part].fmt->streams[0];
        const int64_t shift = av_rescale_q(sources[part].shift, inTb, ov->time_base);
        av_packet_rescale_ts(vp.get(), ps->time_base, ov->time_base);
        vp->pts += shift;
        vp->dts += shift;
        vp->stream_index = ov->index;
        vTime = static_cast<double>(vp->pts) * av_q2d(ov->time_base);
        videoEnd = std::max(videoEnd, vTime + static_cast<double>(vp->duration) * av_q2d(ov->time_base));
        return true;
      }
      ++part;
    }
    return false;
  };
  AacConverter* apConverter = nullptr;  // the converter of the audio packet in hand, if any
  int64_t apShift = 0;
  auto nextAudio = [&]() {
    while (!audioDone) {
      if (av_read_frame(in.get(), ap.get()) < 0) {
        audioDone = true;
        return false;
      }
      if (ap->stream_index < 0 || map[static_cast<size_t>(ap->stream_index)] < 0) {
        av_packet_unref(ap.get());
        continue;
      }
      const AVStream* ist = in->streams[ap->stream_index];
      const int64_t shift = av_rescale_q(origin, inVideo->time_base, ist->time_base);
      const int64_t t = ap->pts != AV_NOPTS_VALUE ? ap->pts : ap->dts;
      aTime = static_cast<double>(t - shift) * av_q2d(ist->time_base);
      // A converted stream's packets go to its converter as they are, with the origin.
      apConverter = converters[static_cast<size_t>(ap->stream_index)].get();
      apShift = shift;
      if (apConverter) return true;
      if (ap->pts != AV_NOPTS_VALUE) ap->pts -= shift;
      if (ap->dts != AV_NOPTS_VALUE) ap->dts -= shift;
      av_packet_rescale_ts(ap.get(), ist->time_base, out->streams[map[static_cast<size_t>(ap->stream_index)]]->time_base);
      ap->stream_index = map[static_cast<size_t>(ap->stream_index)];
      return true;
    }
    return false;
  };
  haveV = nextVideo();
  haveA = nextAudio();
  while (haveV || haveA) {
    if (haveV && (!haveA || vTime <= aTime)) {
      if ((r = av_interleaved_write_frame(out.get(), vp.get())) < 0)
        throw VideoError(output, "write failed: " + averr(r));
      ++written;
      haveV = nextVideo();
    } else {
      // Audio past the last frame's end is dropped, as the conversion does.
      if (!haveV && aTime >= videoEnd) {
        av_packet_unref(ap.get());
        haveA = false;
        break;
      }
      if (apConverter) {
        apConverter->write(*ap, apShift);
        av_packet_unref(ap.get());
      } else if ((r = av_interleaved_write_frame(out.get(), ap.get())) < 0) {
        throw VideoError(output, "write failed: " + averr(r));
      }
      haveA = nextAudio();
    }
  }
  for (auto& c : converters)
    if (c) c->finish();
  if ((r = av_write_trailer(out.get())) < 0) throw VideoError(output, "cannot finish: " + averr(r));
  if ((r = avio_closep(&out->pb)) < 0) throw VideoError(output, "cannot finish: " + averr(r));
  return written;
}

}  // namespace hedcut::video
