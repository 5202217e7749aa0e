// libpng writing and reading.
#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include "render/png_io.hpp"
#include "test_util.hpp"

namespace af::render {
namespace {

TEST(Png, RoundTripKeepsSizeValuesAndText) {
  const auto dir = test::fresh_dir();
  Image img(37, 23);  // odd sizes are fine for PNG (only movies need even ones)
  std::mt19937 rng(7);
  for (auto& v : img.rgb) v = static_cast<std::uint8_t>(rng());
  write_png(dir / "a.png", img, {{"aerofrac:plot", "1 2 3 4"}, {"Software", "aerofrac"}});
  EXPECT_FALSE(std::filesystem::exists(dir / "a.png.tmp"));

  Image back;
  PngText text;
  std::string err;
  ASSERT_TRUE(read_png(dir / "a.png", &back, &text, &err)) << err;
  EXPECT_EQ(back.width, 37);
  EXPECT_EQ(back.height, 23);
  EXPECT_EQ(back.rgb, img.rgb);
  EXPECT_EQ(find_text(text, "aerofrac:plot"), "1 2 3 4");
  EXPECT_EQ(find_text(text, "missing"), "");

  PngText only;
  ASSERT_TRUE(read_png_text(dir / "a.png", &only, &err)) << err;
  EXPECT_EQ(find_text(only, "Software"), "aerofrac");
}

TEST(Png, OverwritesAtomically) {
  const auto dir = test::fresh_dir();
  write_png(dir / "b.png", Image(4, 4, k_black));
  write_png(dir / "b.png", Image(6, 2, k_white));
  const Image back = test::load(dir / "b.png");
  EXPECT_EQ(back.width, 6);
  EXPECT_EQ(back.pixel(5, 1), k_white);
}

TEST(Png, ErrorsAreReportedNotCrashes) {
  const auto dir = test::fresh_dir();
  EXPECT_THROW(write_png(dir / "no" / "such" / "dir.png", Image(2, 2)), std::runtime_error);

  // A truncated file, as a killed writer would leave under the .tmp name.
  write_png(dir / "c.png", Image(64, 64, k_black));
  std::filesystem::resize_file(dir / "c.png", 60);
  Image back;
  std::string err;
  EXPECT_FALSE(read_png(dir / "c.png", &back, nullptr, &err));
  EXPECT_NE(err.find("c.png"), std::string::npos);
  EXPECT_FALSE(read_png(dir / "none.png", &back, nullptr, &err));
  std::ofstream(dir / "junk.png") << "not a png";
  EXPECT_FALSE(read_png(dir / "junk.png", &back, nullptr, &err));
}

// The reason of a failed rename is the rename's, not that of the clean-up after it (which
// succeeded, so the message used to end in "Success").
// A target that is not a regular file is refused before anything is written, saying what is
// in the way (it once said "...: Success" after a rename over a folder had failed).
TEST(Png, AFolderInTheWayIsRefusedSayingWhy) {
  const auto dir = test::fresh_dir();
  std::filesystem::create_directories(dir / "taken.png" / "inside");
  try {
    write_png(dir / "taken.png", Image(2, 2));
    ADD_FAILURE() << "wrote over a folder";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.find("Success"), std::string::npos) << m;
    EXPECT_NE(m.find((dir / "taken.png").string() + ": exists and is a folder"), std::string::npos)
        << m;
  }
  EXPECT_TRUE(std::filesystem::exists(dir / "taken.png" / "inside"));
  for (const auto& e : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find("taken.png.tmp"), std::string::npos) << e.path();
}

}  // namespace
}  // namespace af::render
