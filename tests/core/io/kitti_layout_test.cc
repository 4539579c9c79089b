// OpenKittiSequence on the image folders: PNG, JPEG, PGM and PPM files, any case of the
// extension, one extension per folder (the two folders may differ).
#include "core/io/kitti_layout.h"

#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/util/error.h"
#include "png_test_util.h"
#include "synth/options.h"
#include "synth/sequence_writer.h"
#include "test_support.h"

namespace stereovo {
namespace {

namespace fs = std::filesystem;

class KittiSequenceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    seq_ = dir_ / "seq";
    fs::create_directories(seq_ + "/image_0");
    fs::create_directories(seq_ + "/image_1");
    StereoCamera camera = SyntheticSequenceOptions::DefaultCamera();
    camera.cx = 20.0;  // in the 40x30 test images
    camera.cy = 15.0;
    test::WriteFileBytes(seq_ + "/calib.txt", FormatKittiCalib(camera));
    cv::setRNGSeed(1);
  }

  // Writes frame `i` of camera folder `side` ("image_0" or "image_1") under `name`.
  cv::Mat WriteFrame(const std::string& side, const std::string& name) const {
    cv::Mat image(30, 40, CV_8UC1);
    cv::randu(image, 0, 256);
    EXPECT_TRUE(cv::imwrite(seq_ + "/" + side + "/" + name, image));
    return image;
  }

  std::string OpenError() const {
    try {
      OpenKittiSequence(seq_);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }

  test::TempDir dir_;
  std::string seq_;
};

TEST_F(KittiSequenceTest, ReadsJpegSequences) {
  std::vector<cv::Mat> left;
  for (const char* name : {"000000.jpg", "000001.jpg"}) {
    WriteFrame("image_0", name);
    WriteFrame("image_1", name);
    left.push_back(cv::imread(seq_ + "/image_0/" + name, cv::IMREAD_GRAYSCALE));
  }
  const StereoSequence seq = OpenKittiSequence(seq_);
  ASSERT_EQ(seq.size(), 2u);
  EXPECT_EQ(seq.camera().width, 40);
  EXPECT_EQ(seq.left_path(1), seq_ + "/image_0/000001.jpg");
  for (size_t i = 0; i < 2; ++i) EXPECT_TRUE(test::SamePixels(seq.Read(i).left, left[i])) << i;
}

TEST_F(KittiSequenceTest, ExtensionsInAnyCaseAndOnePerFolder) {
  // Left PNG (upper case), right PGM: each folder has one extension.
  std::vector<cv::Mat> right;
  for (const char* stem : {"000000", "000001", "000002"}) {
    WriteFrame("image_0", std::string(stem) + ".PNG");
    right.push_back(WriteFrame("image_1", std::string(stem) + ".pgm"));
  }
  test::WriteFileBytes(seq_ + "/image_0/notes.txt", "not an image");
  const StereoSequence seq = OpenKittiSequence(seq_);
  ASSERT_EQ(seq.size(), 3u);
  EXPECT_TRUE(test::SamePixels(seq.Read(2).right, right[2]));
}

TEST_F(KittiSequenceTest, MixedExtensionsInAFolderAreRejected) {
  WriteFrame("image_0", "000000.png");
  WriteFrame("image_0", "000001.jpg");
  WriteFrame("image_0", "000002.jpeg");
  WriteFrame("image_0", "000003.png");
  for (const char* name : {"000000.png", "000001.png", "000002.png", "000003.png"}) {
    WriteFrame("image_1", name);
  }
  EXPECT_EQ(OpenError(), seq_ +
                             "/image_0: images with different extensions (.jpeg: 1 file, "
                             ".jpg: 1 file, .png: 2 files); a camera folder must hold one kind");
}

}  // namespace
}  // namespace stereovo
