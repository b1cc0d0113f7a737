#include "av.h"

#include <cstring>

namespace hedcut::video {

std::string averr(int code) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, buf, sizeof buf);
  return buf;
}

FramePtr makeFrame() {
  FramePtr f(av_frame_alloc());
  if (!f) throw std::bad_alloc();
  return f;
}

PacketPtr makePacket() {
  PacketPtr p(av_packet_alloc());
  if (!p) throw std::bad_alloc();
  return p;
}

int swsMatrix(AVColorSpace space, int height) {
  switch (space) {
    case AVCOL_SPC_BT709: return SWS_CS_ITU709;
    case AVCOL_SPC_BT2020_NCL:
    case AVCOL_SPC_BT2020_CL: return SWS_CS_BT2020;
    case AVCOL_SPC_SMPTE240M: return SWS_CS_SMPTE240M;
    case AVCOL_SPC_FCC: return SWS_CS_FCC;
    case AVCOL_SPC_BT470BG:
    case AVCOL_SPC_SMPTE170M: return SWS_CS_ITU601;
    default: return height > 576 ? SWS_CS_ITU709 : SWS_CS_ITU601;
  }
}

void setSwsYuv(SwsContext* sws, int matrix, int range, bool yuvIsSource) {
  int *inv = nullptr, *table = nullptr, srcRange = 0, dstRange = 0, brightness = 0, contrast = 0, saturation = 0;
  if (sws_getColorspaceDetails(sws, &inv, &srcRange, &table, &dstRange, &brightness, &contrast, &saturation) < 0) return;
  const int* coefficients = sws_getCoefficients(matrix);
  if (yuvIsSource)
    sws_setColorspaceDetails(sws, coefficients, range < 0 ? srcRange : range, table, dstRange, brightness, contrast,
                             saturation);
  else  // hedcut's packed BGR or grey: full range
    sws_setColorspaceDetails(sws, inv, 1, coefficients, range < 0 ? dstRange : range, brightness, contrast, saturation);
}

namespace {
int paddedStride(int rowBytes) { return (rowBytes + 63) / 64 * 64; }
}  // namespace

cv::Mat scaleToPacked(SwsContext* sws, const AVFrame& frame, int width, int height, int channels, cv::Mat& scratch) {
  const int stride = paddedStride(width * channels);
  if (scratch.rows != height + 1 || static_cast<int>(scratch.step) != stride) scratch.create(height + 1, stride, CV_8UC1);
  uint8_t* dst[1] = {scratch.data};
  int dstStride[1] = {stride};
  sws_scale(sws, frame.data, frame.linesize, 0, frame.height, dst, dstStride);
  return cv::Mat(height, width, CV_8UC(channels), scratch.data, static_cast<size_t>(stride));
}

void scaleFromPacked(SwsContext* sws, const cv::Mat& image, cv::Mat& scratch, uint8_t* const dst[], const int dstStride[]) {
  const int rowBytes = image.cols * static_cast<int>(image.elemSize());
  const int stride = paddedStride(rowBytes);
  if (scratch.rows != image.rows + 1 || static_cast<int>(scratch.step) != stride)
    scratch = cv::Mat::zeros(image.rows + 1, stride, CV_8UC1);
  for (int y = 0; y < image.rows; ++y) std::memcpy(scratch.ptr(y), image.ptr(y), static_cast<size_t>(rowBytes));
  const uint8_t* src[1] = {scratch.data};
  const int srcStride[1] = {stride};
  sws_scale(sws, src, srcStride, 0, image.rows, dst, dstStride);
}

}  // namespace hedcut::video
