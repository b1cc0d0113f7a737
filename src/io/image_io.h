#pragma once
// Image files in and out, with the checks a user's mistake needs: the header is read and
// the pixel count checked before any decoding, and output is written to a temporary name
// in the same folder and renamed only when whole.
//
// Every function reports failure through IoError, whose message is "<reason>" and whose
// path() names the file, so the program can print "hedcut: error: <file>: <reason>".
#include <opencv2/core.hpp>

#include <cstdint>
#include <functional>
#include <stdexcept>

#include "hedcut/params.h"
#include "io/path_error.h"
#include <string>
#include <vector>

namespace hedcut::io {

using IoError = PathError;

struct ImageHeader {
  // "png", "jpeg", "bmp", "webp", "tiff" or "pnm": the formats hedcut reads, each with
  // its size from the header
  std::string format;
  int width = 0, height = 0;
};

// Reads just enough of the file to know its format and size. Throws IoError for a
// missing, unreadable, empty or truncated file, one that is not an image, or an image
// in another format (OpenCV's other readers are not exposed to untrusted bytes).
ImageHeader readImageHeader(const std::string& path);

// Loads an image as 8-bit BGR. Throws IoError when the file fails readImageHeader, when
// width * height exceeds maxPixels (checked before decoding), or when decoding fails.
// A JPEG whose end-of-image marker is missing (a truncated file, which the decoder fills
// with grey) decodes with a warning to `warn`.
cv::Mat loadImage(const std::string& path, std::uint64_t maxPixels,
                  const std::function<void(const std::string&)>& warn = {});

// An 8-bit BGRA picture flattened onto white, the tone of paper, as loadImage reads a
// file with alpha (a transparent pixel's colour is whatever the file left there, often
// black, and was drawn as ink). `flattened`: some pixel was not opaque.
cv::Mat flattenOntoWhite(const cv::Mat& bgra, bool& flattened);

// The extension of `path`, dot included, in lower case ("" for none).
std::string lowerExtension(const std::string& path);

// True for the extensions of the pictures hedcut writes (.png, .jpg, .jpeg, .tif, .tiff): a still's
// output, or each frame's under a sequence pattern. rasterOutputList() names them ("" is
// none), for an error's "use ...".
bool isRasterOutputPath(const std::string& path);
std::string rasterOutputList();
// Every type a still can be written as, raster and vector, by its extension's name
// without the dot ("png", ..., "svg", "pdf"): what a batch's --stills-as offers.
std::vector<std::string> stillOutputTypes();

// Checks that `path` has an extension we can write (a raster output's, .svg, .pdf) and that its folder
// accepts a new file, by creating and removing the temporary file. Throws IoError.
void checkWritable(const std::string& path);

// Encodes `image` (8-bit gray, BGR, or BGRA for a PNG) by the extension of `path` ("-": PNG), as
// writeImageAtomic writes it. dpi > 0: the file records that resolution (PNG pHYs, JPEG JFIF,
// TIFF's resolution tags).
std::vector<uchar> encodeImage(const std::string& path, const cv::Mat& image, double dpi = 0);

// Encodes `image` (8-bit gray, BGR, or BGRA for a PNG) by the extension of `path` and writes it to a
// temporary name beside it, then renames. Nothing is left at `path` on failure.
void writeImageAtomic(const std::string& path, const cv::Mat& image, double dpi = 0);
// The same for bytes already encoded (an SVG document, say).
void writeBytesAtomic(const std::string& path, const void* data, size_t size);

// True for a path hedcut treats as a still image by its extension (.png, .jpg, .bmp,
// .tif, .webp, .pnm family), unless it is an image sequence's pattern
// (io/sequence_name.h), which names a clip.
bool isStillImagePath(const std::string& path);
// The extension alone: the one list of still-image extensions.
bool hasStillExtension(const std::string& path);
// .svg or .pdf: the vector outputs (stills, or a clip's frames under a sequence pattern).
bool isVectorPath(const std::string& path);

// Converts a float image in [0, 1] to 8 bits with rounding.
cv::Mat toU8(const cv::Mat& f);
// A rendering (float, 0 ink .. 1 paper) as the output picture: 8-bit gray for black ink
// on white paper (exactly toU8), else 8-bit BGR mixed between params' two RGB colours. A
// float BGR rendering (the mosaic style) is converted as it is.
cv::Mat toOutput(const cv::Mat& f, const PipelineParams& params);

}  // namespace hedcut::io
