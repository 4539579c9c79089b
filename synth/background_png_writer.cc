#include "synth/background_png_writer.h"

#include "core/io/atomic_file.h"
#include "core/io/png_image.h"

namespace stereovo {

BackgroundPngWriter::~BackgroundPngWriter() {
  if (thread_.joinable()) thread_.join();
}

void BackgroundPngWriter::Finish() {
  if (thread_.joinable()) thread_.join();
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
}

void BackgroundPngWriter::Write(std::vector<std::pair<std::string, cv::Mat>> files) {
  Finish();
  thread_ = std::thread([this, files = std::move(files)] {
    try {
      for (const auto& [path, image] : files) {
        WriteFileAtomically(path, EncodePng(image, compression_));
      }
    } catch (...) {
      error_ = std::current_exception();
    }
  });
}

}  // namespace stereovo
