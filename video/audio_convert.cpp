#include "audio_convert.h"

#include <algorithm>

extern "C" {
#include <libavutil/audio_fifo.h>
#include <libswresample/swresample.h>
}

#include "av.h"

namespace hedcut::video {

AudioPlan audioPlan(const AVOutputFormat* container, AVCodecID codec) {
  if (avformat_query_codec(container, codec, FF_COMPLIANCE_NORMAL) == 1) return AudioPlan::Copy;
  if (avformat_query_codec(container, AV_CODEC_ID_AAC, FF_COMPLIANCE_NORMAL) == 1) return AudioPlan::ToAac;
  return AudioPlan::LeaveOut;
}

struct AacConverter::Impl {
  struct SwrDeleter {
    void operator()(SwrContext* s) const { swr_free(&s); }
  };
  struct FifoDeleter {
    void operator()(AVAudioFifo* f) const { av_audio_fifo_free(f); }
  };
  AVFormatContext* fmt = nullptr;
  std::string path;
  AVRational inTb{1, 1};
  AVStream* out = nullptr;
  CodecContextPtr dec, enc;
  std::unique_ptr<SwrContext, SwrDeleter> swr;
  std::unique_ptr<AVAudioFifo, FifoDeleter> fifo;
  FramePtr decoded = makeFrame(), converted = makeFrame(), chunk = makeFrame();
  PacketPtr pkt = makePacket();
  int64_t nextPts = AV_NOPTS_VALUE;  // in 1 / sample_rate

  void encode(bool flush);
  void resample(const AVFrame* in);  // nullptr: what the resampler still holds
  void decode(const AVPacket* packet, int64_t origin);
};

AacConverter::AacConverter(AVFormatContext* fmt, const AVStream& s, const std::string& path) : impl_(new Impl) {
  Impl& t = *impl_;
  t.fmt = fmt;
  t.path = path;
  t.inTb = s.time_base;
  int r = 0;
  const AVCodec* dc = avcodec_find_decoder(s.codecpar->codec_id);
  const AVCodec* ec = avcodec_find_encoder(AV_CODEC_ID_AAC);
  if (!dc || !ec) throw VideoError(path, std::string("no codec to convert ") + avcodec_get_name(s.codecpar->codec_id) + " to AAC");
  t.dec.reset(avcodec_alloc_context3(dc));
  if (!t.dec) throw std::bad_alloc();
  avcodec_parameters_to_context(t.dec.get(), s.codecpar);
  t.dec->pkt_timebase = s.time_base;
  if ((r = avcodec_open2(t.dec.get(), dc, nullptr)) < 0) throw VideoError(path, "audio decoder: " + averr(r));
  if (t.dec->ch_layout.order == AV_CHANNEL_ORDER_UNSPEC)
    av_channel_layout_default(&t.dec->ch_layout, t.dec->ch_layout.nb_channels);
  t.enc.reset(avcodec_alloc_context3(ec));
  if (!t.enc) throw std::bad_alloc();
  t.enc->sample_fmt = AV_SAMPLE_FMT_FLTP;
  t.enc->sample_rate = t.dec->sample_rate;
  av_channel_layout_copy(&t.enc->ch_layout, &t.dec->ch_layout);
  t.enc->bit_rate = 64000 * std::min(t.dec->ch_layout.nb_channels, 6);
  t.enc->time_base = {1, t.enc->sample_rate};
  if (fmt->oformat->flags & AVFMT_GLOBALHEADER) t.enc->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  if ((r = avcodec_open2(t.enc.get(), ec, nullptr)) < 0) throw VideoError(path, "AAC encoder: " + averr(r));
  SwrContext* swr = nullptr;
  r = swr_alloc_set_opts2(&swr, &t.enc->ch_layout, t.enc->sample_fmt, t.enc->sample_rate, &t.dec->ch_layout,
                          t.dec->sample_fmt, t.dec->sample_rate, 0, nullptr);
  t.swr.reset(swr);
  if (r < 0 || (r = swr_init(swr)) < 0) throw VideoError(path, "audio resampler: " + averr(r));
  t.fifo.reset(av_audio_fifo_alloc(t.enc->sample_fmt, t.enc->ch_layout.nb_channels, 1));
  t.out = avformat_new_stream(fmt, nullptr);
  if (!t.out || !t.fifo) throw std::bad_alloc();
  avcodec_parameters_from_context(t.out->codecpar, t.enc.get());
  t.out->time_base = t.enc->time_base;
  av_dict_copy(&t.out->metadata, s.metadata, 0);
}

AacConverter::~AacConverter() = default;

int AacConverter::outputIndex() const { return impl_->out->index; }

void AacConverter::Impl::encode(bool flush) {
  const auto writePackets = [&] {
    while (avcodec_receive_packet(enc.get(), pkt.get()) == 0) {
      av_packet_rescale_ts(pkt.get(), enc->time_base, out->time_base);
      pkt->stream_index = out->index;
      const int w = av_interleaved_write_frame(fmt, pkt.get());
      if (w < 0) throw VideoError(path, "write failed: " + averr(w));
    }
  };
  const int size = enc->frame_size > 0 ? enc->frame_size : 1024;
  while (av_audio_fifo_size(fifo.get()) >= size || (flush && av_audio_fifo_size(fifo.get()) > 0)) {
    const int n = std::min(size, av_audio_fifo_size(fifo.get()));
    av_frame_unref(chunk.get());
    chunk->nb_samples = n;
    chunk->format = enc->sample_fmt;
    chunk->sample_rate = enc->sample_rate;
    av_channel_layout_copy(&chunk->ch_layout, &enc->ch_layout);
    int r = av_frame_get_buffer(chunk.get(), 0);
    if (r < 0) throw VideoError(path, "audio buffer: " + averr(r));
    av_audio_fifo_read(fifo.get(), reinterpret_cast<void**>(chunk->data), n);
    chunk->pts = nextPts;
    nextPts += n;
    r = avcodec_send_frame(enc.get(), chunk.get());
    if (r < 0) throw VideoError(path, "AAC encoding: " + averr(r));
    writePackets();
  }
  if (flush) {
    avcodec_send_frame(enc.get(), nullptr);
    writePackets();
  }
}

void AacConverter::Impl::resample(const AVFrame* in) {
  av_frame_unref(converted.get());
  converted->format = enc->sample_fmt;
  converted->sample_rate = enc->sample_rate;
  av_channel_layout_copy(&converted->ch_layout, &enc->ch_layout);
  const int r = swr_convert_frame(swr.get(), converted.get(), in);
  if (r < 0) throw VideoError(path, "audio resampling: " + averr(r));
  if (converted->nb_samples > 0)
    av_audio_fifo_write(fifo.get(), reinterpret_cast<void**>(converted->extended_data), converted->nb_samples);
}

void AacConverter::Impl::decode(const AVPacket* packet, int64_t origin) {
  if (avcodec_send_packet(dec.get(), packet) < 0) return;  // a damaged packet: skip it
  while (avcodec_receive_frame(dec.get(), decoded.get()) == 0) {
    if (nextPts == AV_NOPTS_VALUE) {
      const int64_t first = decoded->pts == AV_NOPTS_VALUE ? 0 : decoded->pts - origin;
      nextPts = std::max<int64_t>(0, av_rescale_q(first, inTb, enc->time_base));
    }
    resample(decoded.get());
    av_frame_unref(decoded.get());
    encode(false);
  }
}

void AacConverter::write(const AVPacket& packet, int64_t originInInput) { impl_->decode(&packet, originInInput); }

void AacConverter::finish() {
  Impl& t = *impl_;
  t.decode(nullptr, 0);  // drain the decoder
  t.resample(nullptr);   // and the resampler
  if (t.nextPts == AV_NOPTS_VALUE) t.nextPts = 0;
  t.encode(true);
}

}  // namespace hedcut::video
