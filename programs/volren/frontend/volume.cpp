#include "programs/volren/frontend/volume.h"

#include "isa/files.h"
#include "sim/image_file/image_file.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>

namespace mpsim::volren {

std::string find_head_volume(const std::string& dpkg_info) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (const char* env = std::getenv("MPSIM_HEAD_VOLUME"); env && *env) {
    if (!fs::is_regular_file(env, ec)) throw VolumeError("head", std::string("MPSIM_HEAD_VOLUME=") + env + " is not a file");
    return env;
  }
  // The package's own list of its files (libvolpack1-dev.list, or with an architecture suffix).
  std::vector<std::string> listed;
  for (const auto& e : fs::directory_iterator(dpkg_info, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("libvolpack1-dev", 0) != 0 || e.path().extension() != ".list") continue;
    std::ifstream list(e.path());
    for (std::string line; std::getline(list, line);)
      if (fs::path(line).filename() == "brainsmall.den") listed.push_back(line);
  }
  std::sort(listed.begin(), listed.end());
  for (const std::string& path : listed)
    if (fs::is_regular_file(path, ec)) return path;
  const std::string how = "install Debian's libvolpack1-dev (scripts/install-deps.sh does), or set MPSIM_HEAD_VOLUME to a copy of brainsmall.den";
  if (!listed.empty())
    throw VolumeError("head", "libvolpack1-dev lists " + listed.front() +
                                  " but it is not on disk (a dpkg path-exclude for /usr/share/doc in /etc/dpkg/dpkg.cfg.d drops it): "
                                  "reinstall the package without that exclusion, or set MPSIM_HEAD_VOLUME to a copy of brainsmall.den");
  throw VolumeError("head", "VolPack's MRI head (brainsmall.den) is not installed: " + how);
}

namespace {

// .den header (denfile.c): 29 16-bit words then one 32-bit count.
constexpr int kDenHeaderWords = 29;
constexpr int kDenHeaderBytes = kDenHeaderWords * 2 + 4;
constexpr uint16_t kDenVersion = 1;
constexpr uint16_t kDenVersionSwapped = 0x0100;
constexpr int kDenMapLenWord = 1 + 8 * 3;  // version, then 8 triples before map_len
// A volume larger than this many voxels is almost certainly a misread header.
constexpr int64_t kMaxVoxels = int64_t{1} << 31;

std::string dims_text(const Int3& d) {
  std::ostringstream os;
  os << d[0] << "x" << d[1] << "x" << d[2];
  return os.str();
}

// Saturates instead of wrapping (4194304 x 2097152 x 2097152 is 2^64), for dimensions of any sign.
int64_t voxel_count(const Int3& d) {
  uint64_t n = 1;
  for (int a = 0; a < 3; ++a) n = saturating_mul(n, uint64_t(std::max(d[a], 0)));
  return int64_t(std::min<uint64_t>(n, uint64_t(INT64_MAX)));
}

void check_dims(const std::string& source, const Int3& d) {
  for (int a = 0; a < 3; ++a)
    if (d[a] <= 0)
      throw VolumeError(source, "dimensions " + dims_text(d) + " must all be positive");
  if (voxel_count(d) > kMaxVoxels)
    throw VolumeError(source, "dimensions " + dims_text(d) + " are too large (at most 2^31 voxels)");
  check_host_memory(uint64_t(voxel_count(d)) * sizeof(float), "a " + dims_text(d) + " volume");
}

// At most max_bytes of the file, with its size checked before any is read.
std::vector<unsigned char> read_file(const std::string& path, uint64_t max_bytes) {
  try {
    return read_file_bounded(path, max_bytes, "volume file");
  } catch (const FileError& e) {
    throw VolumeError(e.path(), e.reason());
  }
}

// The first n bytes of a file (fewer when it is shorter).
std::vector<unsigned char> read_head(const std::string& path, size_t n) {
  std::ifstream in;
  try {
    check_readable(path, "volume file");
  } catch (const FileError& e) {
    throw VolumeError(e.path(), e.reason());
  }
  in.open(path, std::ios::binary);
  if (!in) throw VolumeError(path, std::string("cannot open: ") + std::strerror(errno));
  std::vector<unsigned char> head(n);
  in.read(reinterpret_cast<char*>(head.data()), std::streamsize(n));
  head.resize(size_t(in.gcount()));
  return head;
}

uint16_t read_u16(const unsigned char* p, bool big) {
  return big ? uint16_t((p[0] << 8) | p[1]) : uint16_t(p[0] | (p[1] << 8));
}
uint32_t read_u32(const unsigned char* p, bool big) {
  return big ? (uint32_t(p[0]) << 24) | (uint32_t(p[1]) << 16) | (uint32_t(p[2]) << 8) | p[3]
             : uint32_t(p[0]) | (uint32_t(p[1]) << 8) | (uint32_t(p[2]) << 16) | (uint32_t(p[3]) << 24);
}
void put_u16(unsigned char* p, uint16_t v, bool big) {
  if (big) { p[0] = v >> 8; p[1] = v & 0xff; } else { p[0] = v & 0xff; p[1] = v >> 8; }
}
void put_u32(unsigned char* p, uint32_t v, bool big) {
  for (int i = 0; i < 4; ++i) p[big ? 3 - i : i] = (v >> (8 * i)) & 0xff;
}

int parse_int(const std::string& spec, const std::string& text, const char* what) {
  try {
    size_t used = 0;
    long v = std::stol(text, &used);
    if (used != text.size() || v <= 0 || v > std::numeric_limits<int32_t>::max()) throw 0;
    return static_cast<int>(v);
  } catch (...) {
    throw VolumeError(spec, std::string("bad ") + what + " '" + text + "'");
  }
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

Int3 parse_dims(const std::string& spec, const std::string& text) {
  std::vector<std::string> parts = split(text, 'x');
  if (parts.size() == 1) {
    int n = parse_int(spec, parts[0], "size");
    return Int3{n, n, n};
  }
  if (parts.size() != 3) throw VolumeError(spec, "dimensions '" + text + "' are not NXxNYxNZ");
  return Int3{parse_int(spec, parts[0], "x size"), parse_int(spec, parts[1], "y size"),
              parse_int(spec, parts[2], "z size")};
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

void write_volume_file(const std::string& path, const std::vector<unsigned char>& bytes) {
  try {
    write_file_atomically(path, std::string(bytes.begin(), bytes.end()));
  } catch (const FileError& e) {
    throw VolumeError(e.path(), e.reason());
  }
}

}  // namespace

VolumeError::VolumeError(const std::string& source, const std::string& what)
    : std::runtime_error(source + ": " + what), source_(source) {}

const char* to_string(SampleType t) {
  switch (t) {
    case SampleType::U8: return "u8";
    case SampleType::U16: return "u16";
    case SampleType::F32: return "f32";
  }
  return "?";
}

int bytes_per_sample(SampleType t) {
  switch (t) {
    case SampleType::U8: return 1;
    case SampleType::U16: return 2;
    case SampleType::F32: return 4;
  }
  return 0;
}

double max_sample_value(SampleType t) {
  switch (t) {
    case SampleType::U8: return 255;
    case SampleType::U16: return 65535;
    case SampleType::F32: return 1;
  }
  return 0;
}

Volume::Volume(const Int3& d, SampleType t) : dims(d), type(t) {
  values.assign(static_cast<size_t>(voxel_count(d)), 0.0f);
}

double Phantom::evaluate(const Vec3& p) const {
  if (kind == PhantomKind::Cube) {
    for (int a = 0; a < 3; ++a) {
      if (lower_face_inside ? p[a] < cube_lo : p[a] <= cube_lo) return 0;
      if (upper_face_inside ? p[a] > cube_hi : p[a] >= cube_hi) return 0;
    }
    return peak;
  }
  double dx = p[0] - centre[0], dy = p[1] - centre[1], dz = p[2] - centre[2];
  double d = std::sqrt(dx * dx + dy * dy + dz * dz);
  if (d >= radius) return 0;
  return peak * (1 - d / radius);
}

Phantom paper_phantom(PhantomKind kind, int n, SampleType type, const PhantomGeometry& g) {
  if (n < 4) throw std::invalid_argument("phantom size must be at least 4");
  Phantom ph;
  ph.kind = kind;
  const bool middle = kind == PhantomKind::Cube ? g.cube_centre_on_middle_voxel : g.sphere_centre_on_middle_voxel;
  double c = middle ? (n - 1) / 2.0 : n / 2.0;
  ph.centre = Vec3{c, c, c};
  const double width = n / 2.0;  // 64 in 128^3: the cube's width, the sphere's diameter
  ph.radius = width / 2;
  // The cube's lowest voxel: centred on the middle voxel position when n/2 is even.
  const double lo = std::floor(c - (width - 1) / 2 + 0.5);
  switch (g.cube_faces) {
    case PhantomGeometry::CubeFaces::OnVoxelCentres:
      ph.cube_lo = lo;
      ph.cube_hi = lo + width - 1;
      break;
    case PhantomGeometry::CubeFaces::HalfOpen:
      ph.cube_lo = lo;
      ph.cube_hi = lo + width;
      ph.upper_face_inside = false;
      break;
    case PhantomGeometry::CubeFaces::HalfVoxelBeyond:
      ph.cube_lo = lo - 0.5;
      ph.cube_hi = lo + width - 0.5;
      break;
    case PhantomGeometry::CubeFaces::Open:
      ph.cube_lo = lo;
      ph.cube_hi = lo + width - 1;
      ph.lower_face_inside = ph.upper_face_inside = false;
      break;
    case PhantomGeometry::CubeFaces::OpenAboutCentre:
      ph.cube_lo = c - width / 2;
      ph.cube_hi = c + width / 2;
      ph.lower_face_inside = ph.upper_face_inside = false;
      break;
  }
  ph.peak = max_sample_value(type);
  return ph;
}

Volume sample_phantom(const Phantom& ph, const Int3& dims, SampleType type, Quantisation q) {
  check_dims("phantom", dims);
  Volume v(dims, type);
  for (int32_t z = 0; z < dims[2]; ++z)
    for (int32_t y = 0; y < dims[1]; ++y)
      for (int32_t x = 0; x < dims[0]; ++x) {
        double val = ph.evaluate(Vec3{double(x), double(y), double(z)});
        if (type != SampleType::F32)
          val = q == Quantisation::Round ? std::floor(val + 0.5) : std::floor(val);
        v.ref(x, y, z) = static_cast<float>(val);
      }
  return v;
}

// The size of a regular file, or -1 for a pipe or a device, which cannot tell it.
int64_t size_if_known(const std::string& path) {
  try {
    return int64_t(regular_file_size(path, "volume file"));
  } catch (const FileError&) {
    return -1;
  }
}

DenHeader read_den_header(const std::string& path) {
  std::vector<unsigned char> bytes = read_head(path, kDenHeaderBytes);
  if (bytes.size() < 2) throw VolumeError(path, "empty file, not a .den volume");
  uint16_t version = read_u16(bytes.data(), false);
  bool big;
  if (version == kDenVersion) {
    big = false;
  } else if (version == kDenVersionSwapped) {
    big = true;
  } else {
    std::ostringstream os;
    os << "not a .den volume (version word 0x" << std::hex << version << ", expected 0x1)";
    throw VolumeError(path, os.str());
  }
  if (bytes.size() < static_cast<size_t>(kDenHeaderBytes)) {
    std::ostringstream os;
    os << "truncated .den header (" << bytes.size() << " bytes, needs " << kDenHeaderBytes << ")";
    throw VolumeError(path, os.str());
  }
  Int3 dims;
  for (int a = 0; a < 3; ++a)
    dims[a] = static_cast<int16_t>(read_u16(bytes.data() + 2 * (kDenMapLenWord + a), big));
  uint32_t count = read_u32(bytes.data() + 2 * kDenHeaderWords, big);
  for (int a = 0; a < 3; ++a)
    if (dims[a] <= 0) throw VolumeError(path, "header gives dimensions " + dims_text(dims) + ", not all positive");
  if (int64_t{count} != voxel_count(dims)) {
    std::ostringstream os;
    os << "inconsistent header: voxel count " << count << " but dimensions " << dims_text(dims);
    throw VolumeError(path, os.str());
  }
  return DenHeader{dims, count};
}

Volume load_den(const std::string& path) {
  const DenHeader h = read_den_header(path);
  const Int3 dims = h.dims;
  const uint32_t count = h.voxels;
  check_dims(path, dims);
  const size_t expected = kDenHeaderBytes + size_t{count};
  auto wrong_size = [&](uint64_t size) {
    std::ostringstream os;
    os << (size < expected ? "truncated" : "too long") << ": " << size << " bytes, a " << dims_text(dims) << " .den volume has " << expected;
    return VolumeError(path, os.str());
  };
  int64_t known = size_if_known(path);
  if (known >= 0 && uint64_t(known) != expected) throw wrong_size(uint64_t(known));
  std::vector<unsigned char> bytes = read_file(path, expected);
  if (bytes.size() != expected) throw wrong_size(bytes.size());
  Volume v(dims, SampleType::U8);
  for (size_t i = 0; i < count; ++i) v.values[i] = bytes[kDenHeaderBytes + i];
  return v;
}

void save_den(const std::string& path, const Volume& v) {
  if (v.type != SampleType::U8) throw VolumeError(path, ".den volumes hold 8-bit samples only");
  for (int a = 0; a < 3; ++a)
    if (v.dims[a] > std::numeric_limits<int16_t>::max())
      throw VolumeError(path, "dimensions too large for a .den header");
  std::vector<unsigned char> out(kDenHeaderBytes + v.size());
  auto word = [&](int i, int value) { put_u16(out.data() + 2 * i, static_cast<uint16_t>(value), false); };
  word(0, kDenVersion);
  // orig, extr, map: min (0), max (n - 1), len (n); then warps = 0
  for (int triple = 0; triple < 3; ++triple) {
    int base = 1 + triple * 9;
    for (int a = 0; a < 3; ++a) {
      word(base + a, 0);
      word(base + 3 + a, v.dims[a] - 1);
      word(base + 6 + a, v.dims[a]);
    }
  }
  word(28, 0);
  put_u32(out.data() + 2 * kDenHeaderWords, static_cast<uint32_t>(v.size()), false);
  for (size_t i = 0; i < v.size(); ++i)
    out[kDenHeaderBytes + i] = static_cast<unsigned char>(std::clamp(v.values[i], 0.0f, 255.0f));
  write_volume_file(path, out);
}

Volume load_raw(const std::string& path, const Int3& dims, SampleType type, Endian endian) {
  check_dims(path, dims);
  const size_t bps = bytes_per_sample(type);
  const size_t expected = static_cast<size_t>(voxel_count(dims)) * bps;
  int64_t known = size_if_known(path);
  std::vector<unsigned char> bytes;
  if (known < 0 || uint64_t(known) == expected) bytes = read_file(path, expected);
  if (known >= 0 && uint64_t(known) != expected) {
    std::ostringstream os;
    os << known << " bytes, but " << dims_text(dims) << " " << to_string(type) << " samples need " << expected;
    throw VolumeError(path, os.str());
  }
  if (bytes.size() != expected) {
    std::ostringstream os;
    os << bytes.size() << " bytes, but " << dims_text(dims) << " " << to_string(type)
       << " samples need " << expected;
    throw VolumeError(path, os.str());
  }
  Volume v(dims, type);
  const bool big = endian == Endian::Big;
  for (size_t i = 0; i < v.size(); ++i) {
    const unsigned char* p = bytes.data() + i * bps;
    switch (type) {
      case SampleType::U8: v.values[i] = p[0]; break;
      case SampleType::U16: v.values[i] = read_u16(p, big); break;
      case SampleType::F32: {
        uint32_t u = read_u32(p, big);
        float f;
        std::memcpy(&f, &u, sizeof f);
        if (!std::isfinite(f)) {
          std::ostringstream os;
          os << "sample " << i << " is not a finite number";
          throw VolumeError(path, os.str());
        }
        v.values[i] = f;
        break;
      }
    }
  }
  return v;
}

void save_raw(const std::string& path, const Volume& v, Endian endian) {
  const size_t bps = bytes_per_sample(v.type);
  std::vector<unsigned char> out(v.size() * bps);
  const bool big = endian == Endian::Big;
  for (size_t i = 0; i < v.size(); ++i) {
    unsigned char* p = out.data() + i * bps;
    switch (v.type) {
      case SampleType::U8: p[0] = static_cast<unsigned char>(std::clamp(v.values[i], 0.0f, 255.0f)); break;
      case SampleType::U16: put_u16(p, static_cast<uint16_t>(std::clamp(v.values[i], 0.0f, 65535.0f)), big); break;
      case SampleType::F32: {
        uint32_t u;
        std::memcpy(&u, &v.values[i], sizeof u);
        put_u32(p, u, big);
        break;
      }
    }
  }
  write_volume_file(path, out);
}

Volume load_slices(const std::vector<std::string>& files, bool allow_multichannel) {
  return load_slices(files.size(), [&](size_t z) { return files[z]; }, allow_multichannel);
}

Volume load_slices(size_t count, const std::function<std::string(size_t)>& file_of, bool allow_multichannel) {
  if (count == 0) throw VolumeError("slices", "no slice files given");
  if (count > size_t(std::numeric_limits<int32_t>::max())) throw VolumeError(file_of(0), "too many slices");
  Volume v;
  std::string first;
  for (size_t z = 0; z < count; ++z) {
    const std::string f = file_of(z);
    if (z == 0) first = f;
    image_file::Pixels img;
    try {
      img = image_file::read(f);
    } catch (const image_file::Error& e) {
      throw VolumeError(f, e.what());
    }
    if (img.depth > 1) throw VolumeError(f, "is a 3-D image; slices must be 2-D");
    if (img.channels != 1 && !allow_multichannel) {
      std::ostringstream os;
      os << "has " << img.channels << " channels; slices must have one";
      throw VolumeError(f, os.str());
    }
    if (z == 0) {
      SampleType t = SampleType::F32;
      if (img.stored == image_file::PixelType::U8) t = SampleType::U8;
      else if (img.stored == image_file::PixelType::U16) t = SampleType::U16;
      Int3 dims{img.width, img.height, static_cast<int32_t>(count)};
      check_dims(f, dims);
      v = Volume(dims, t);
    } else if (img.width != v.dims[0] || img.height != v.dims[1]) {
      std::ostringstream os;
      os << "is " << img.width << "x" << img.height << ", but the first slice (" << first
         << ") is " << v.dims[0] << "x" << v.dims[1];
      throw VolumeError(f, os.str());
    }
    const std::vector<float>& pixels = img.values;
    const double scale = v.type == SampleType::F32 ? 1.0 : max_sample_value(v.type);
    for (int32_t y = 0; y < v.dims[1]; ++y)
      for (int32_t x = 0; x < v.dims[0]; ++x) {
        double val = pixels[(size_t(y) * img.width + x) * img.channels] * scale;
        // OIIO hands integer images over as value / max; undo that exactly.
        if (v.type != SampleType::F32) val = std::floor(val + 0.5);
        v.ref(x, y, static_cast<int32_t>(z)) = static_cast<float>(val);
      }
  }
  return v;
}

namespace {
void check_slice_pattern(const std::string& pattern, int count);
std::string slice_file(const std::string& pattern, int64_t number);
}  // namespace

std::vector<std::string> expand_slice_pattern(const std::string& pattern, int first, int count) {
  check_slice_pattern(pattern, count);
  std::vector<std::string> out;
  for (int i = 0; i < count; ++i) out.push_back(slice_file(pattern, int64_t{first} + i));
  return out;
}

namespace {

void check_slice_pattern(const std::string& pattern, int count) {
  size_t conversions = 0;
  // To the last character: a '%' there is a conversion without its letter, which snprintf may
  // not be given.
  for (size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] != '%') continue;
    if (pattern[i + 1] == '%') { ++i; continue; }
    size_t j = i + 1;
    while (j < pattern.size() && (std::isdigit(static_cast<unsigned char>(pattern[j])) || pattern[j] == '0')) ++j;
    if (j >= pattern.size() || (pattern[j] != 'd' && pattern[j] != 'i'))
      throw VolumeError(pattern, "slice pattern may only hold one %d conversion");
    ++conversions;
  }
  if (conversions != 1) throw VolumeError(pattern, "slice pattern needs exactly one %d conversion");
  if (count <= 0) throw VolumeError(pattern, "slice count must be positive");
}

std::string slice_file(const std::string& pattern, int64_t number) {
  if (number > std::numeric_limits<int>::max() || number < std::numeric_limits<int>::min())
    throw VolumeError(pattern, "slice number " + std::to_string(number) + " is out of range");
  char buf[4096];
  int n = std::snprintf(buf, sizeof buf, pattern.c_str(), int(number));
  if (n < 0 || n >= static_cast<int>(sizeof buf)) throw VolumeError(pattern, "slice file name too long");
  return buf;
}

}  // namespace

Volume pad_to(const Volume& v, const Int3& dims) {
  for (int a = 0; a < 3; ++a)
    if (dims[a] < v.dims[a])
      throw VolumeError("pad", "cannot pad a " + dims_text(v.dims) + " volume to the smaller " + dims_text(dims));
  check_dims("pad", dims);
  Volume out(dims, v.type);
  Int3 off;
  for (int a = 0; a < 3; ++a) off[a] = (dims[a] - v.dims[a]) / 2;
  for (int32_t z = 0; z < v.dims[2]; ++z)
    for (int32_t y = 0; y < v.dims[1]; ++y)
      for (int32_t x = 0; x < v.dims[0]; ++x) out.ref(x + off[0], y + off[1], z + off[2]) = v.at(x, y, z);
  return out;
}

namespace {

// A volume spec's parts, checked for syntax; nothing is read.
struct VolumeSpec {
  enum Kind { Phantom, Bytes, Head, Den, Raw, Slices } kind = Phantom;
  PhantomKind phantom = PhantomKind::Cube;
  int n = 0;
  SampleType type = SampleType::U16;
  Endian endian = Endian::Little;
  std::string path, pattern;
  Int3 dims{};
  int first = 0, count = 0;
  bool padded = false;
  Int3 pad{};
};

VolumeSpec parse_volume_spec(const std::string& full) {
  VolumeSpec vs;
  std::string spec = full;
  size_t at = full.rfind("@pad:");
  if (at != std::string::npos) {
    spec = full.substr(0, at);
    vs.padded = true;
    vs.pad = parse_dims(full, full.substr(at + 5));
  }
  std::vector<std::string> parts = split(spec, ':');
  if (parts[0] == "phantom") {
    if (parts.size() < 3 || parts.size() > 4)
      throw VolumeError(full, "expected phantom:cube|sphere:N[:u8|u16|f32]");
    vs.kind = VolumeSpec::Phantom;
    if (parts[1] == "cube") vs.phantom = PhantomKind::Cube;
    else if (parts[1] == "sphere") vs.phantom = PhantomKind::Sphere;
    else throw VolumeError(full, "unknown phantom '" + parts[1] + "' (cube or sphere)");
    vs.n = parse_int(full, parts[2], "phantom size");
    if (vs.n < 4) throw VolumeError(full, "phantom size must be at least 4");
    vs.type = SampleType::U16;
    if (parts.size() == 4) {
      if (parts[3] == "u8") vs.type = SampleType::U8;
      else if (parts[3] == "u16") vs.type = SampleType::U16;
      else if (parts[3] == "f32") vs.type = SampleType::F32;
      else throw VolumeError(full, "unknown sample type '" + parts[3] + "' (u8, u16, f32)");
    }
    vs.dims = Int3{vs.n, vs.n, vs.n};
  } else if (parts[0] == "bytes") {
    if (parts.size() != 2) throw VolumeError(full, "expected bytes:N");
    vs.kind = VolumeSpec::Bytes;
    vs.n = parse_int(full, parts[1], "size");
    if (vs.n < 4) throw VolumeError(full, "size must be at least 4");
    vs.type = SampleType::U8;
    vs.dims = Int3{vs.n, vs.n, vs.n};
  } else if (spec == "head") {
    vs.kind = VolumeSpec::Head;
    vs.path = find_head_volume();
    vs.type = SampleType::U8;
  } else if (parts[0] == "den") {
    if (parts.size() < 2) throw VolumeError(full, "expected den:PATH");
    vs.kind = VolumeSpec::Den;
    vs.path = spec.substr(4);
    vs.type = SampleType::U8;
  } else if (parts[0] == "raw") {
    if (parts.size() != 4) throw VolumeError(full, "expected raw:PATH:NXxNYxNZ:u8|u16le|u16be|f32le|f32be");
    vs.kind = VolumeSpec::Raw;
    vs.path = parts[1];
    vs.dims = parse_dims(full, parts[2]);
    const std::string& ty = parts[3];
    if (ty == "u8") vs.type = SampleType::U8;
    else if (ty == "u16le" || ty == "u16") vs.type = SampleType::U16;
    else if (ty == "u16be") { vs.type = SampleType::U16; vs.endian = Endian::Big; }
    else if (ty == "f32le" || ty == "f32") vs.type = SampleType::F32;
    else if (ty == "f32be") { vs.type = SampleType::F32; vs.endian = Endian::Big; }
    else throw VolumeError(full, "unknown raw sample type '" + ty + "'");
  } else if (parts[0] == "slices") {
    if (parts.size() != 4) throw VolumeError(full, "expected slices:PATTERN:FIRST:COUNT");
    vs.kind = VolumeSpec::Slices;
    vs.pattern = parts[1];
    try {
      size_t used = 0;
      vs.first = std::stoi(parts[2], &used);
      if (used != parts[2].size()) throw 0;
    } catch (...) {
      throw VolumeError(full, "bad first slice number '" + parts[2] + "'");
    }
    vs.count = parse_int(full, parts[3], "slice count");
    check_slice_pattern(vs.pattern, vs.count);
  } else if (ends_with(spec, ".den")) {
    vs.kind = VolumeSpec::Den;
    vs.path = spec;
    vs.type = SampleType::U8;
  } else {
    throw VolumeError(full, "unknown volume (phantom:cube:N, phantom:sphere:N, bytes:N, head, "
                            "PATH.den, raw:PATH:DIMS:TYPE, slices:PATTERN:FIRST:COUNT)");
  }
  return vs;
}

}  // namespace

VolumeShape probe_volume_spec(const std::string& full) {
  VolumeSpec vs = parse_volume_spec(full);
  VolumeShape shape{vs.dims, vs.type};
  switch (vs.kind) {
    case VolumeSpec::Phantom: case VolumeSpec::Bytes: case VolumeSpec::Raw: break;
    case VolumeSpec::Head: case VolumeSpec::Den: shape.dims = read_den_header(vs.path).dims; break;
    case VolumeSpec::Slices: {
      const std::string f = slice_file(vs.pattern, vs.first);
      image_file::Pixels img;
      try {
        img = image_file::read(f);
      } catch (const image_file::Error& e) {
        throw VolumeError(f, e.what());
      }
      shape.dims = Int3{img.width, img.height, vs.count};
      shape.type = img.stored == image_file::PixelType::U8 ? SampleType::U8
                   : img.stored == image_file::PixelType::U16 ? SampleType::U16 : SampleType::F32;
      break;
    }
  }
  check_dims(full, shape.dims);
  if (vs.padded) {
    for (int a = 0; a < 3; ++a)
      if (vs.pad[a] < shape.dims[a])
        throw VolumeError("pad", "cannot pad a " + dims_text(shape.dims) + " volume to the smaller " + dims_text(vs.pad));
    check_dims("pad", vs.pad);
    shape.dims = vs.pad;
  }
  return shape;
}

Volume load_volume_spec(const std::string& full) {
  VolumeSpec vs = parse_volume_spec(full);
  if (vs.padded) check_dims("pad", vs.pad);  // before a large volume is made to be padded
  Volume v;
  switch (vs.kind) {
    case VolumeSpec::Phantom: v = sample_phantom(paper_phantom(vs.phantom, vs.n, vs.type), vs.dims, vs.type); break;
    case VolumeSpec::Bytes:
      v = sample_phantom(paper_phantom(PhantomKind::Cube, vs.n, SampleType::U8), vs.dims, SampleType::U8);
      break;
    case VolumeSpec::Head: case VolumeSpec::Den: v = load_den(vs.path); break;
    case VolumeSpec::Raw: v = load_raw(vs.path, vs.dims, vs.type, vs.endian); break;
    case VolumeSpec::Slices:
      // Named one at a time: the first slice's size bounds the count before the rest are read.
      v = load_slices(size_t(vs.count), [&](size_t z) { return slice_file(vs.pattern, int64_t{vs.first} + int64_t(z)); });
      break;
  }
  if (vs.padded) v = pad_to(v, vs.pad);
  return v;
}

}  // namespace mpsim::volren
