#pragma once

#include <string>

#include <opencv2/core.hpp>

namespace stereovo {

// The bytes of a PNG file holding an 8-bit gray (CV_8UC1) or BGR (CV_8UC3, stored as RGB)
// image: non-interlaced, one IDAT chunk. Level 0 stores the rows unfiltered and uncompressed.
// Levels 1-9 (all the same) filter each row with the filter libpng's heuristic picks (the
// smallest sum of the filtered bytes read as signed magnitudes; None, Sub, Up, Average, Paeth
// in that order of preference) and deflate the result with Huffman codes and run-length matches
// only (see ZlibCompress in core/deflate.h). Throws std::invalid_argument for another type, an
// empty image or a level outside [0, 9].
std::string EncodePng(const cv::Mat& image, int level);

}  // namespace stereovo
