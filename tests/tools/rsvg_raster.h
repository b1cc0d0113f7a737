#pragma once
// An SVG document rasterised by librsvg (rsvg-convert, Debian's librsvg2-bin) at 8 x and
// area-averaged back down, as gray CV_32FC1 in [0, 1]; empty if rsvg-convert fails.
// librsvg flattens a circle into a polygon inside it with a tolerance in the document's
// units, so small circles come out light at low zoom: on chelsea the mean tone at 1 x was
// 0.013 above the exact area's, at 4 x 0.003, at 8 x 0.0007. For the tests and the
// vector benchmark.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace hedcut::test {

inline cv::Mat rsvgRaster(const std::string& svg, const std::filesystem::path& dir, const std::string& name) {
  std::filesystem::create_directories(dir);
  const std::filesystem::path in = dir / (name + ".svg"), out = dir / (name + ".png");
  std::ofstream(in) << svg;
  const std::string cmd = "rsvg-convert --zoom 8 '" + in.string() + "' -o '" + out.string() + "'";
  if (std::system(cmd.c_str()) != 0) return {};
  cv::Mat big = cv::imread(out.string(), cv::IMREAD_GRAYSCALE), small;
  if (big.empty()) return {};
  cv::resize(big, small, {}, 0.125, 0.125, cv::INTER_AREA);
  small.convertTo(small, CV_32F, 1.0 / 255.0);
  return small;
}

}  // namespace hedcut::test
