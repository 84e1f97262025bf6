// SPDX-License-Identifier: MIT
// Writers: PNG decodes (libpng) to the exact pixels; CSV and NRRD counts read back (NRRD by
// Teem's own `unu`) equal the counts; failures throw volsig::Error and leave no file.
#include <png.h>

#include <random>
#include <sstream>

#include "support/test_support.hpp"
#include "volsig/error.hpp"
#include "volsig/picture.hpp"

namespace volsig::picture {
namespace {

namespace fs = std::filesystem;

std::vector<std::uint8_t> read_png_rgb(const fs::path& p, int& w, int& h) {
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  if (png_image_begin_read_from_file(&img, p.c_str()) == 0) return {};
  img.format = PNG_FORMAT_RGB;
  std::vector<std::uint8_t> px(PNG_IMAGE_SIZE(img));
  if (png_image_finish_read(&img, nullptr, px.data(), 0, nullptr) == 0) return {};
  w = static_cast<int>(img.width);
  h = static_cast<int>(img.height);
  return px;
}

// The image's R, G, B bytes in pixel order (what an RGB PNG decodes to).
std::vector<std::uint8_t> bytes_of(const Rgb8Image& img) {
  std::vector<std::uint8_t> out;
  for (const Rgb8& p : img.pixels) out.insert(out.end(), {p.r, p.g, p.b});
  return out;
}

std::size_t files_in(const fs::path& dir) {
  return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

hist::Histogram sample2d() {
  hist::Histogram h;
  h.axes = {hist::Axis{.quantity = Quantity::value, .bins = 5, .min = -1, .max = 0.1},
            hist::Axis{.quantity = Quantity::gradmag, .bins = 3, .min = 0, .max = 2.5}};
  h.counts = {0, 1, 2, 3, 4, 10, 11, 12, 13, 14, 5'000'000'007ULL, 21, 22, 23, 24};
  h.samples = h.total();
  return h;
}

TEST(Writers, PngDecodesToExactPixels) {
  volsig::test::TempDir dir;
  Rgb8Image img(37, 23, Rgb8{0, 0, 0});
  std::mt19937 rng(3);
  for (Rgb8& p : img.pixels)
    p = {static_cast<std::uint8_t>(rng()), static_cast<std::uint8_t>(rng()), static_cast<std::uint8_t>(rng())};
  write_png(img, dir / "a.png");
  int w = 0, h = 0;
  EXPECT_EQ(read_png_rgb(dir / "a.png", w, h), bytes_of(img));
  EXPECT_EQ(w, 37);
  EXPECT_EQ(h, 23);
  EXPECT_EQ(files_in(dir.path()), 1u);  // no temporary left beside it
  // A rendered histogram too.
  const Rgb8Image pic = render_histogram(sample2d(), {.title = "counts", .scale = 8});
  write_png(pic, dir / "h.png");
  EXPECT_EQ(read_png_rgb(dir / "h.png", w, h), bytes_of(pic));
}

TEST(Writers, PngFailuresThrowAndLeaveNoFile) {
  volsig::test::TempDir dir;
  const Rgb8Image img(4, 4, Rgb8{9, 9, 9});
  EXPECT_THROW(write_png(img, dir / "missing" / "a.png"), Error);
  fs::create_directory(dir / "taken.png");  // the target is a folder: the rename fails
  try {
    write_png(img, dir / "taken.png");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), (dir / "taken.png").string());
  }
  EXPECT_EQ(files_in(dir.path()), 1u);  // only the folder: no temporary, no partial file
  EXPECT_TRUE(fs::is_directory(dir / "taken.png"));
  Rgb8Image short_of_pixels(3, 3);
  short_of_pixels.pixels.resize(1);
  EXPECT_THROW(write_png(short_of_pixels, dir / "b.png"), Error);
  EXPECT_FALSE(fs::exists(dir / "b.png"));
  // An error raised inside libpng (its default width limit is 10^6 pixels) comes back as
  // volsig::Error through the longjmp, with libpng's message and no file left behind.
  try {
    write_png(Rgb8Image(1'000'001, 1, Rgb8{1, 2, 3}), dir / "wide.png");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("PNG write failed: "), std::string::npos) << e.what();
  }
  EXPECT_EQ(files_in(dir.path()), 1u);
}

TEST(Writers, CsvReadsBackWithHeader) {
  volsig::test::TempDir dir;
  const hist::Histogram h = sample2d();
  write_counts(h, dir / "h.csv");
  std::istringstream in(volsig::test::read_text(dir / "h.csv"));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "# x=value[-1,0.10000000000000001] bins=5; y=gradmag[0,2.5] bins=3");
  std::vector<std::uint64_t> back;
  int rows = 0;
  while (std::getline(in, line)) {
    ++rows;
    std::istringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) back.push_back(std::stoull(cell));
  }
  EXPECT_EQ(rows, 3);
  EXPECT_EQ(back, h.counts);
  // 3D: one block per z.
  hist::Histogram v;
  v.axes = {hist::Axis{.quantity = Quantity::value, .bins = 2},
            hist::Axis{.quantity = Quantity::gradmag, .bins = 2},
            hist::Axis{.quantity = Quantity::d2, .bins = 2}};
  v.counts = {1, 2, 3, 4, 5, 6, 7, 8};
  write_counts(v, dir / "v.csv");
  EXPECT_EQ(volsig::test::read_text(dir / "v.csv"),
            "# x=value[0,1] bins=2; y=gradmag[0,1] bins=2; z=d2[0,1] bins=2\n# z=0\n1,2\n3,4\n# z=1\n5,6\n7,8\n");
}

TEST(Writers, NrrdReadsBackThroughUnu) {
  volsig::test::TempDir dir;
  const hist::Histogram h = sample2d();
  write_counts(h, dir / "h.nrrd");
  const auto head = volsig::test::run({"teem-unu", "head", (dir / "h.nrrd").string()});
  ASSERT_EQ(head.exit_code, 0) << head.err;
  EXPECT_NE(head.out.find("type: unsigned long long int"), std::string::npos) << head.out;
  EXPECT_NE(head.out.find("dimension: 2"), std::string::npos);
  EXPECT_NE(head.out.find("sizes: 5 3"), std::string::npos);
  EXPECT_NE(head.out.find("axis mins: -1 0"), std::string::npos) << head.out;
  EXPECT_NE(head.out.find("axis maxs: 0.10000000000000001 2.5"), std::string::npos) << head.out;
  EXPECT_NE(head.out.find("labels: \"value\" \"gradmag\""), std::string::npos);
  EXPECT_NE(head.out.find("centerings: cell cell"), std::string::npos);
  // Re-encoded as ASCII by unu (its "-f text" prints through %g, which would round the
  // 5000000007 that checks the 64-bit type), then the numbers after the blank line read.
  const auto text = dir / "h.ascii.nrrd";
  const auto conv = volsig::test::run({"teem-unu", "save", "-f", "nrrd", "-e", "ascii", "-i",
                                       (dir / "h.nrrd").string(), "-o", text.string()});
  ASSERT_EQ(conv.exit_code, 0) << conv.err;
  const std::string all = volsig::test::read_text(text);
  std::istringstream in(all.substr(all.find("\n\n") + 2));
  std::vector<std::uint64_t> back;
  for (std::uint64_t c; in >> c;) back.push_back(c);
  EXPECT_EQ(back, h.counts);
}

TEST(Writers, CountsFailuresThrowAndLeaveNoFile) {
  volsig::test::TempDir dir;
  const hist::Histogram h = sample2d();
  EXPECT_THROW(write_counts(h, dir / "h.txt"), Error);
  EXPECT_THROW(write_counts(h, dir / "missing" / "h.csv"), Error);
  EXPECT_THROW(write_counts(h, dir / "missing" / "h.nrrd"), Error);
  fs::create_directory(dir / "h.nrrd");
  EXPECT_THROW(write_counts(h, dir / "h.nrrd"), Error);
  fs::create_directory(dir / "h.csv");
  EXPECT_THROW(write_counts(h, dir / "h.csv"), Error);
  EXPECT_EQ(files_in(dir.path()), 2u);  // just the two folders
  hist::Histogram bad = h;
  bad.counts.pop_back();
  EXPECT_THROW(write_counts(bad, dir / "x.csv"), Error);
  EXPECT_FALSE(fs::exists(dir / "x.csv"));
}

}  // namespace
}  // namespace volsig::picture
