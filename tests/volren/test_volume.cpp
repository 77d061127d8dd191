// Volumes: the phantoms' geometry, and every loader on good and bad files (each bad input must
// throw VolumeError naming the file and what is wrong).
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "programs/volren/frontend/volume.h"

namespace mpsim::volren {
namespace {

namespace fs = std::filesystem;

class TempDir {
 public:
  TempDir() {
    path_ = fs::temp_directory_path() / ("volren_test_" + std::to_string(::getpid()) + "_" +
                                         std::to_string(counter_++));
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
  static inline int counter_ = 0;
};

void write_bytes(const std::string& path, const std::vector<unsigned char>& bytes) {
  std::ofstream f(path, std::ios::binary);
  f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

// Expects a VolumeError whose message names `file` and contains `what`.
template <class F>
void expect_volume_error(F&& f, const std::string& file, const std::string& what) {
  try {
    f();
    ADD_FAILURE() << "no error for " << file;
  } catch (const VolumeError& e) {
    std::string msg = e.what();
    EXPECT_NE(msg.find(file), std::string::npos) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
  }
}

// A .den header (denfile.c layout) for the given dimensions and voxel count.
std::vector<unsigned char> den_header(int nx, int ny, int nz, uint32_t count, uint16_t version = 1) {
  std::vector<unsigned char> h(62, 0);
  auto w = [&](int i, int v) {
    h[2 * i] = v & 0xff;
    h[2 * i + 1] = (v >> 8) & 0xff;
  };
  w(0, version);
  const int d[3] = {nx, ny, nz};
  for (int t = 0; t < 3; ++t)
    for (int a = 0; a < 3; ++a) {
      w(1 + 9 * t + 3 + a, d[a] - 1);
      w(1 + 9 * t + 6 + a, d[a]);
    }
  for (int i = 0; i < 4; ++i) h[58 + i] = (count >> (8 * i)) & 0xff;
  return h;
}

TEST(Phantom, CubeAndSphereAt128) {
  Phantom cube = paper_phantom(PhantomKind::Cube, 128, SampleType::U16);
  Volume v = sample_phantom(cube, Int3{128, 128, 128}, SampleType::U16);
  size_t inside = 0;
  for (float f : v.values) inside += f == 65535.0f;
  EXPECT_EQ(inside, size_t(64) * 64 * 64);  // width 64 voxels
  EXPECT_EQ(v.at(32, 32, 32), 65535.0f);
  EXPECT_EQ(v.at(95, 95, 95), 65535.0f);
  EXPECT_EQ(v.at(31, 64, 64), 0.0f);
  EXPECT_EQ(v.at(96, 64, 64), 0.0f);

  PhantomGeometry at_n_half;
  at_n_half.sphere_centre_on_middle_voxel = false;
  Phantom sphere = paper_phantom(PhantomKind::Sphere, 128, SampleType::U16, at_n_half);
  EXPECT_EQ(sphere.radius, 32);
  EXPECT_EQ(sphere.centre[0], 64);
  Volume s = sample_phantom(sphere, Int3{128, 128, 128}, SampleType::U16);
  EXPECT_EQ(s.at(64, 64, 64), 65535.0f);  // the centre voxel holds the peak
  EXPECT_EQ(s.at(64 + 16, 64, 64), 32768.0f);  // half way out: 65535 / 2 rounded
  size_t nonzero = 0;
  for (float f : s.values) nonzero += f > 0;
  const double volume = 4.0 / 3.0 * M_PI * 32 * 32 * 32;
  EXPECT_NEAR(double(nonzero), volume, 0.01 * volume);
}

TEST(Phantom, ScalesWithSizeAndType) {
  Volume v = sample_phantom(paper_phantom(PhantomKind::Cube, 32, SampleType::U8), Int3{32, 32, 32}, SampleType::U8);
  size_t inside = 0;
  for (float f : v.values) inside += f == 255.0f;
  EXPECT_EQ(inside, size_t(16) * 16 * 16);
  Phantom s = paper_phantom(PhantomKind::Sphere, 64, SampleType::F32);
  EXPECT_EQ(s.radius, 16);
  EXPECT_EQ(s.peak, 1.0);
}

TEST(Phantom, AnalyticReadings) {
  PhantomGeometry g;
  g.cube_faces = PhantomGeometry::CubeFaces::HalfOpen;
  Phantom c = paper_phantom(PhantomKind::Cube, 128, SampleType::U16, g);
  EXPECT_EQ(c.evaluate(Vec3{32, 64, 64}), 65535);
  EXPECT_EQ(c.evaluate(Vec3{95.9, 64, 64}), 65535);
  EXPECT_EQ(c.evaluate(Vec3{96, 64, 64}), 0);
  g.cube_faces = PhantomGeometry::CubeFaces::OnVoxelCentres;
  c = paper_phantom(PhantomKind::Cube, 128, SampleType::U16, g);
  EXPECT_EQ(c.evaluate(Vec3{95, 64, 64}), 65535);
  EXPECT_EQ(c.evaluate(Vec3{95.1, 64, 64}), 0);
  g.cube_faces = PhantomGeometry::CubeFaces::HalfVoxelBeyond;
  c = paper_phantom(PhantomKind::Cube, 128, SampleType::U16, g);
  EXPECT_EQ(c.evaluate(Vec3{31.5, 64, 64}), 65535);
  EXPECT_EQ(c.evaluate(Vec3{95.6, 64, 64}), 0);
}

// make test installs libvolpack1-dev; without the head this fails with find_head_volume's advice.
TEST(Den, LoadsTheMriHead) {
  Volume v = load_den(find_head_volume());
  EXPECT_EQ(v.dims, (Int3{128, 128, 84}));
  EXPECT_EQ(v.type, SampleType::U8);
  // Independent figures, from reading the file's bytes after the 62-byte header in Python.
  double sum = 0, mx = 0;
  for (float f : v.values) {
    sum += f;
    mx = std::max(mx, double(f));
  }
  EXPECT_EQ(sum, 19284185.0);
  EXPECT_EQ(mx, 202.0);
  EXPECT_EQ(v.at(0, 0, 0), 2.0f);
  EXPECT_EQ(v.at(64, 64, 42), 65.0f);

  Volume padded = pad_to(v, Int3{128, 128, 128});
  EXPECT_EQ(padded.at(64, 64, 42 + 22), 65.0f);  // (128 - 84) / 2 = 22 slices before
  EXPECT_EQ(padded.at(0, 0, 21), 0.0f);
  EXPECT_EQ(padded.at(0, 0, 22), 2.0f);
}

TEST(Den, RoundTripAndByteSwappedHeader) {
  TempDir dir;
  Volume v(Int3{3, 4, 5}, SampleType::U8);
  for (size_t i = 0; i < v.size(); ++i) v.values[i] = float(i % 251);
  save_den(dir.file("a.den"), v);
  Volume back = load_den(dir.file("a.den"));
  EXPECT_EQ(back.dims, v.dims);
  EXPECT_EQ(back.values, v.values);

  // The same header written big-endian: version word 0x0100.
  std::vector<unsigned char> h = den_header(3, 4, 5, 60);
  for (size_t i = 0; i < 58; i += 2) std::swap(h[i], h[i + 1]);
  std::swap(h[58], h[61]);
  std::swap(h[59], h[60]);
  h.resize(62 + 60, 7);
  write_bytes(dir.file("be.den"), h);
  Volume be = load_den(dir.file("be.den"));
  EXPECT_EQ(be.dims, (Int3{3, 4, 5}));
  EXPECT_EQ(be.values[0], 7.0f);
}

TEST(Den, BadFiles) {
  TempDir dir;
  expect_volume_error([&] { load_den(dir.file("missing.den")); }, "missing.den", "cannot open");
  write_bytes(dir.file("empty.den"), {});
  expect_volume_error([&] { load_den(dir.file("empty.den")); }, "empty.den", "empty file");
  write_bytes(dir.file("png.den"), {0x89, 'P', 'N', 'G', 0, 0, 0, 0});
  expect_volume_error([&] { load_den(dir.file("png.den")); }, "png.den", "not a .den volume");
  std::vector<unsigned char> h = den_header(2, 2, 2, 8);
  write_bytes(dir.file("short.den"), std::vector<unsigned char>(h.begin(), h.begin() + 30));
  expect_volume_error([&] { load_den(dir.file("short.den")); }, "short.den", "truncated .den header");
  std::vector<unsigned char> bad = den_header(2, 2, 2, 9);
  bad.resize(62 + 9);
  write_bytes(dir.file("count.den"), bad);
  expect_volume_error([&] { load_den(dir.file("count.den")); }, "count.den", "inconsistent header");
  std::vector<unsigned char> zero = den_header(0, 2, 2, 0);
  write_bytes(dir.file("zero.den"), zero);
  expect_volume_error([&] { load_den(dir.file("zero.den")); }, "zero.den", "not all positive");
  std::vector<unsigned char> cut = den_header(2, 2, 2, 8);
  cut.resize(62 + 5);
  write_bytes(dir.file("cut.den"), cut);
  expect_volume_error([&] { load_den(dir.file("cut.den")); }, "cut.den", "truncated: 67 bytes");
  std::vector<unsigned char> longer = den_header(2, 2, 2, 8);
  longer.resize(62 + 9);
  write_bytes(dir.file("long.den"), longer);
  expect_volume_error([&] { load_den(dir.file("long.den")); }, "long.den", "too long");
}

TEST(Raw, GoodFiles) {
  TempDir dir;
  write_bytes(dir.file("a.u16"), {1, 0, 0, 1, 0xff, 0xff, 2, 0});
  Volume le = load_raw(dir.file("a.u16"), Int3{2, 2, 1}, SampleType::U16, Endian::Little);
  EXPECT_EQ(le.values, (std::vector<float>{1, 256, 65535, 2}));
  Volume be = load_raw(dir.file("a.u16"), Int3{4, 1, 1}, SampleType::U16, Endian::Big);
  EXPECT_EQ(be.values, (std::vector<float>{256, 1, 65535, 512}));
  Volume u8 = load_raw(dir.file("a.u16"), Int3{2, 2, 2}, SampleType::U8);
  EXPECT_EQ(u8.at(1, 1, 1), 0.0f);
  EXPECT_EQ(u8.at(0, 0, 1), 255.0f);
  Volume f(Int3{2, 1, 1}, SampleType::F32);
  f.values = {0.25f, -3.5f};
  save_raw(dir.file("f.raw"), f, Endian::Big);
  EXPECT_EQ(load_raw(dir.file("f.raw"), Int3{2, 1, 1}, SampleType::F32, Endian::Big).values, f.values);
}

TEST(Raw, BadFiles) {
  TempDir dir;
  write_bytes(dir.file("seven.raw"), std::vector<unsigned char>(7, 1));
  expect_volume_error([&] { load_raw(dir.file("seven.raw"), Int3{2, 2, 2}, SampleType::U8); }, "seven.raw",
                      "7 bytes, but 2x2x2 u8 samples need 8");
  expect_volume_error([&] { load_raw(dir.file("seven.raw"), Int3{0, 2, 2}, SampleType::U8); }, "seven.raw",
                      "must all be positive");
  expect_volume_error([&] { load_raw(dir.file("nope.raw"), Int3{1, 1, 1}, SampleType::U8); }, "nope.raw",
                      "cannot open");
  const float nan = std::nanf("");
  std::vector<unsigned char> b(4);
  std::memcpy(b.data(), &nan, 4);
  write_bytes(dir.file("nan.raw"), b);
  expect_volume_error([&] { load_raw(dir.file("nan.raw"), Int3{1, 1, 1}, SampleType::F32); }, "nan.raw",
                      "not a finite number");
}

void write_png(const std::string& path, int w, int h, int channels, OIIO::TypeDesc type, int value) {
  auto out = OIIO::ImageOutput::create(path);
  ASSERT_TRUE(out);
  OIIO::ImageSpec spec(w, h, channels, type);
  ASSERT_TRUE(out->open(path, spec));
  std::vector<uint16_t> px16(size_t(w) * h * channels, uint16_t(value));
  std::vector<uint8_t> px8(size_t(w) * h * channels, uint8_t(value));
  if (type == OIIO::TypeDesc::UINT16) out->write_image(type, px16.data());
  else out->write_image(type, px8.data());
  out->close();
}

TEST(Slices, LoadsAStack) {
  TempDir dir;
  for (int z = 0; z < 3; ++z) write_png(dir.file("s" + std::to_string(z) + ".png"), 5, 4, 1, OIIO::TypeDesc::UINT8, 10 * z + 1);
  Volume v = load_slices(expand_slice_pattern(dir.file("s%d.png"), 0, 3));
  EXPECT_EQ(v.dims, (Int3{5, 4, 3}));
  EXPECT_EQ(v.type, SampleType::U8);
  EXPECT_EQ(v.at(4, 3, 2), 21.0f);
  for (int z = 0; z < 2; ++z) write_png(dir.file("w" + std::to_string(z) + ".png"), 3, 3, 1, OIIO::TypeDesc::UINT16, 40000);
  Volume w = load_slices({dir.file("w0.png"), dir.file("w1.png")});
  EXPECT_EQ(w.type, SampleType::U16);
  EXPECT_EQ(w.at(1, 1, 1), 40000.0f);
  Volume spec = load_volume_spec("slices:" + dir.file("s%d.png") + ":1:2");
  EXPECT_EQ(spec.dims, (Int3{5, 4, 2}));
  EXPECT_EQ(spec.at(0, 0, 0), 11.0f);
}

TEST(Slices, BadStacks) {
  TempDir dir;
  write_png(dir.file("a.png"), 5, 4, 1, OIIO::TypeDesc::UINT8, 1);
  write_png(dir.file("b.png"), 6, 4, 1, OIIO::TypeDesc::UINT8, 1);
  write_png(dir.file("rgb.png"), 5, 4, 3, OIIO::TypeDesc::UINT8, 1);
  expect_volume_error([&] { load_slices({dir.file("a.png"), dir.file("b.png")}); }, "b.png",
                      "is 6x4, but the first slice");
  expect_volume_error([&] { load_slices({dir.file("rgb.png")}); }, "rgb.png", "has 3 channels");
  expect_volume_error([&] { load_slices({dir.file("a.png"), dir.file("gone.png")}); }, "gone.png",
                      "cannot read as an image");
  write_bytes(dir.file("junk.png"), {1, 2, 3, 4, 5});
  expect_volume_error([&] { load_slices({dir.file("junk.png")}); }, "junk.png", "cannot");
  expect_volume_error([&] { expand_slice_pattern("x%s.png", 0, 2); }, "x%s.png", "one %d conversion");
  expect_volume_error([&] { expand_slice_pattern("x.png", 0, 2); }, "x.png", "exactly one %d");
  expect_volume_error([&] { expand_slice_pattern("x%d%", 0, 2); }, "x%d%", "one %d conversion");  // a '%' without its letter
  expect_volume_error([&] { load_slices({}); }, "slices", "no slice files");
}

TEST(Pad, CentresAndRefusesShrinking) {
  Volume v(Int3{2, 3, 4}, SampleType::U8);
  v.ref(1, 2, 3) = 9;
  Volume p = pad_to(v, Int3{5, 5, 5});
  EXPECT_EQ(p.at(1 + 1, 2 + 1, 3 + 0), 9.0f);
  expect_volume_error([&] { pad_to(v, Int3{1, 5, 5}); }, "pad", "cannot pad a 2x3x4 volume to the smaller 1x5x5");
}

TEST(Spec, ParsesAndRejects) {
  EXPECT_EQ(load_volume_spec("phantom:cube:16").type, SampleType::U16);
  EXPECT_EQ(load_volume_spec("phantom:sphere:16:u8").type, SampleType::U8);
  EXPECT_EQ(load_volume_spec("bytes:8").dims, (Int3{8, 8, 8}));
  EXPECT_EQ(load_volume_spec("phantom:cube:8@pad:12").dims, (Int3{12, 12, 12}));
  EXPECT_EQ(load_volume_spec("phantom:cube:8@pad:8x10x12").dims, (Int3{8, 10, 12}));
  expect_volume_error([] { load_volume_spec("phantom:torus:16"); }, "phantom:torus:16", "unknown phantom 'torus'");
  expect_volume_error([] { load_volume_spec("phantom:cube:x"); }, "phantom:cube:x", "bad phantom size 'x'");
  expect_volume_error([] { load_volume_spec("phantom:cube:2"); }, "phantom:cube:2", "at least 4");
  expect_volume_error([] { load_volume_spec("phantom:cube:16:u12"); }, "phantom:cube:16:u12", "unknown sample type");
  expect_volume_error([] { load_volume_spec("raw:/nonexistent/x:16:u8"); }, "/nonexistent/x", "cannot open");
  expect_volume_error([] { load_volume_spec("raw:/x:4x4:u8"); }, "raw:/x:4x4:u8", "not NXxNYxNZ");
  expect_volume_error([] { load_volume_spec("raw:/x:4x4x4:s9"); }, "raw:/x:4x4x4:s9", "unknown raw sample type");
  expect_volume_error([] { load_volume_spec("volume.nii"); }, "volume.nii", "unknown volume");
  expect_volume_error([] { load_volume_spec("phantom:cube:8@pad:4"); }, "pad", "smaller");
  EXPECT_EQ(load_volume_spec("head@pad:128").dims, (Int3{128, 128, 128}));
}

// The head is looked up through dpkg's file list of the package, wherever it put it, and a
// missing one is an error that says how to get it.
TEST(HeadVolume, FoundThroughThePackagesFileListOrTheEnvironment) {
  const char* saved = std::getenv("MPSIM_HEAD_VOLUME");
  const std::string saved_value = saved ? saved : "";
  unsetenv("MPSIM_HEAD_VOLUME");
  const fs::path dir = fs::temp_directory_path() / ("mpsim-head-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "info");
  const fs::path den = dir / "elsewhere" / "brainsmall.den";
  fs::create_directories(den.parent_path());
  std::ofstream(den) << "x";
  auto message = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const VolumeError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string info = (dir / "info").string();
  EXPECT_NE(message([&] { find_head_volume(info); }).find("head: VolPack's MRI head (brainsmall.den) is not installed: install Debian's libvolpack1-dev"),
            std::string::npos);
  std::ofstream(dir / "info" / "libvolpack1-dev:amd64.list") << "/usr/include/volpack.h\n" << (dir / "gone" / "brainsmall.den").string() << "\n";
  EXPECT_NE(message([&] { find_head_volume(info); }).find("brainsmall.den but it is not on disk"), std::string::npos);
  std::ofstream(dir / "info" / "libvolpack1-dev:amd64.list") << "/usr/include/volpack.h\n" << den.string() << "\n";
  EXPECT_EQ(find_head_volume(info), den.string());
  setenv("MPSIM_HEAD_VOLUME", (dir / "nothing.den").c_str(), 1);
  EXPECT_NE(message([&] { find_head_volume(info); }).find("MPSIM_HEAD_VOLUME=" + (dir / "nothing.den").string() + " is not a file"),
            std::string::npos);
  setenv("MPSIM_HEAD_VOLUME", den.c_str(), 1);
  EXPECT_EQ(find_head_volume("/nonexistent"), den.string());
  if (saved) setenv("MPSIM_HEAD_VOLUME", saved_value.c_str(), 1);
  else unsetenv("MPSIM_HEAD_VOLUME");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace mpsim::volren
