// Complete and truncated PNG and JPEG files: a cut-off file is an error naming it, never a grey
// image with a warning on stderr.
#include "ctxmap/io/image_file.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "io_test_util.hpp"

namespace ctxmap::io {
namespace {

using test::expect_error;

std::string encode(const std::string& ext, std::vector<int> params = {}) {
  cv::Mat img(48, 64, CV_8UC3);
  cv::randu(img, cv::Scalar::all(0), cv::Scalar::all(255));
  std::vector<uchar> buf;
  EXPECT_TRUE(cv::imencode(ext, img, buf, params));
  return std::string(buf.begin(), buf.end());
}

TEST(ImageFile, CompleteFilesPass) {
  EXPECT_NO_THROW(check_image_complete(encode(".png"), "a.png"));
  EXPECT_NO_THROW(check_image_complete(encode(".jpg"), "a.jpg"));
  // A progressive JPEG has several scans with tables between them.
  EXPECT_NO_THROW(check_image_complete(encode(".jpg", {cv::IMWRITE_JPEG_PROGRESSIVE, 1}), "p.jpg"));
  // Restart markers inside the entropy-coded data are not its end.
  EXPECT_NO_THROW(
      check_image_complete(encode(".jpg", {cv::IMWRITE_JPEG_RST_INTERVAL, 2}), "r.jpg"));
}

TEST(ImageFile, EveryTruncationIsAnErrorNamingTheFile) {
  for (const auto& [bytes, what] : {std::pair{encode(".png"), std::string("truncated PNG")},
                                    std::pair{encode(".jpg"), std::string("truncated JPEG")}}) {
    for (std::size_t keep :
         {bytes.size() - 1, bytes.size() - 2, bytes.size() / 2, std::size_t{40}}) {
      const core::Error e =
          expect_error([&] { check_image_complete(bytes.substr(0, keep), "cut.img"); });
      EXPECT_EQ(e.location().file, "cut.img");
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << keep << ": " << e.what();
    }
  }
  EXPECT_NE(std::string(expect_error([] { check_image_complete("GIF89a", "x.gif"); }).what())
                .find("not a PNG or JPEG"),
            std::string::npos);
}

TEST(ImageFile, ReadDecodesACompleteFileAndRejectsATruncatedOne) {
  test::TempDir tmp;
  const std::string jpg = encode(".jpg");
  test::spit(tmp / "a.jpg", jpg);
  const cv::Mat img = read_image_file(tmp / "a.jpg", cv::IMREAD_COLOR);
  EXPECT_EQ(img.cols, 64);
  EXPECT_EQ(img.rows, 48);
  test::spit(tmp / "b.jpg", jpg.substr(0, jpg.size() * 2 / 3));
  const core::Error e = expect_error([&] { read_image_file(tmp / "b.jpg", cv::IMREAD_COLOR); });
  EXPECT_EQ(e.location().file, (tmp / "b.jpg").string());
}

}  // namespace
}  // namespace ctxmap::io
