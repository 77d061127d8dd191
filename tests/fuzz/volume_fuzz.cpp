// The volume loaders (programs/volren/frontend/volume.h). The first byte (modulo 3: '0', '1',
// '2') picks the loader and the rest feeds it:
//   0  a .den file: load_den and read_den_header must agree, and a loaded volume saves and
//      loads back the same;
//   1  a raw file: four more bytes give the dimensions (each -128..127, so that the sizes stay
//      small and the bad ones are reached) and the sample type and byte order; the loader must
//      take exactly the files of the right size, and save_raw gives the same bytes back;
//   2  a volume spec up to the first NUL byte (at most 256 bytes), the file it may read after it.
//      `$` in the spec stands for this target's private directory, which holds the file as f
//      (and, for slice patterns, f0 f1 f2, and f.den). What load_volume_spec gives must have the
//      shape probe_volume_spec told; it is loaded when the probe says it is small.
// A spec that could name a file outside the private directory is not run (a '/', "head", "..",
// a name that exists relative to the working directory), so the target never reads real data.
// Refusals are VolumeError or UserError; anything else is a finding.
#include <sys/stat.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "isa/files.h"
#include "programs/volren/frontend/volume.h"
#include "tests/fuzz/fuzz_common.h"

namespace {

using namespace mpsim;
using namespace mpsim::volren;
namespace fs = std::filesystem;

constexpr const char* kTarget = "volume";
constexpr size_t kMaxSpecBytes = 256;
// A loaded volume is at most this many voxels: the loaders are linear, and larger volumes only
// cost time.
constexpr int64_t kMaxLoadVoxels = int64_t{1} << 18;

const fs::path& dir() {
  static const fs::path d = [] {
    fs::path p = fuzz::private_dir() / "volume";
    fs::create_directories(p);
    for (const char* alias : {"f0", "f1", "f2", "f.den"}) fs::create_symlink("f", p / alias);
    // The host-memory check's budget, fixed so that a run does not depend on this host's free
    // memory (and far below the fuzzer's malloc limit).
    setenv("MPSIM_HOST_MEMORY", "256M", 1);
    return p;
  }();
  return d;
}

int64_t voxels(const Int3& d) { return int64_t(d[0]) * d[1] * d[2]; }

bool same(const Volume& a, const Volume& b) {
  if (a.dims != b.dims || a.type != b.type || a.values.size() != b.values.size()) return false;
  return std::memcmp(a.values.data(), b.values.data(), a.values.size() * sizeof(float)) == 0;
}

void den(const uint8_t* data, size_t size) {
  const fs::path f = dir() / "in.den";
  fuzz::write_bytes(f, data, size);
  DenHeader h{};
  bool header = fuzz::refuses_or_runs<VolumeError>(kTarget, [&] { h = read_den_header(f.string()); });
  Volume v;
  bool loaded = fuzz::refuses_or_runs<VolumeError>(kTarget, [&] { v = load_den(f.string()); });
  if (loaded && !header) fuzz::finding(kTarget, "load_den takes a file whose header read_den_header refuses");
  if (!loaded) return;
  if (v.dims != h.dims || v.size() != h.voxels) fuzz::finding(kTarget, "load_den and read_den_header disagree on the size");
  const fs::path out = dir() / "out.den";
  if (!fuzz::refuses_or_runs<VolumeError>(kTarget, [&] { save_den(out.string(), v); }))
    fuzz::finding(kTarget, "a loaded .den volume does not save");
  Volume back;
  if (!fuzz::refuses_or_runs<VolumeError>(kTarget, [&] { back = load_den(out.string()); }) || !same(v, back))
    fuzz::finding(kTarget, "a .den volume saved and loaded is not the same");
}

void raw(const uint8_t* data, size_t size) {
  if (size < 4) return;
  Int3 dims{int8_t(data[0]), int8_t(data[1]), int8_t(data[2])};
  const SampleType types[] = {SampleType::U8, SampleType::U16, SampleType::F32};
  SampleType type = types[(data[3] & 3) % 3];
  Endian endian = data[3] & 4 ? Endian::Big : Endian::Little;
  data += 4;
  size -= 4;
  const fs::path f = dir() / "in.raw";
  fuzz::write_bytes(f, data, size);
  Volume v;
  bool loaded = fuzz::refuses_or_runs<VolumeError>(kTarget, [&] { v = load_raw(f.string(), dims, type, endian); });
  bool fits = dims[0] > 0 && dims[1] > 0 && dims[2] > 0 && uint64_t(voxels(dims)) * bytes_per_sample(type) == size;
  if (loaded && !fits) fuzz::finding(kTarget, "load_raw takes a file of the wrong size or dimensions that are not positive");
  if (!loaded) {
    if (!fits) return;
    // Of the right size, only a float sample that is not finite is a reason to refuse.
    if (type != SampleType::F32) fuzz::finding(kTarget, "load_raw refuses an integer file of the right size");
    return;
  }
  const fs::path out = dir() / "out.raw";
  if (!fuzz::refuses_or_runs<VolumeError>(kTarget, [&] { save_raw(out.string(), v, endian); }))
    fuzz::finding(kTarget, "a loaded raw volume does not save");
  std::vector<unsigned char> back = read_file_bounded(out.string(), size, "raw");
  if (back.size() != size || std::memcmp(back.data(), data, size) != 0)
    fuzz::finding(kTarget, "a raw volume saved is not the bytes it was loaded from");
}

// Every stretch between separators that is not in the private directory must name nothing
// relative to the working directory, and a field that could be a slice pattern (one with a '%')
// must start in the private directory.
bool stays_private(const std::string& spec) {
  const std::string mine = dir().string() + "/";
  std::vector<size_t> cuts{0};
  for (size_t i = 0; i < spec.size(); ++i)
    if (spec[i] == ':' || spec[i] == '@') cuts.push_back(i + 1);
  for (size_t a : cuts) {
    for (size_t b = a; b <= spec.size(); ++b) {
      if (b != spec.size() && spec[b] != ':' && spec[b] != '@') continue;
      std::string piece = spec.substr(a, b - a);
      struct stat st;
      if (!piece.empty() && piece.rfind(mine, 0) != 0 && lstat(piece.c_str(), &st) == 0) return false;
    }
  }
  size_t start = 0;
  for (;;) {
    size_t end = spec.find(':', start);
    std::string field = spec.substr(start, end == std::string::npos ? std::string::npos : end - start);
    if (field.find('%') != std::string::npos && field.rfind(mine, 0) != 0) return false;
    if (end == std::string::npos) return true;
    start = end + 1;
  }
}

void spec(const uint8_t* data, size_t size) {
  const uint8_t* nul = static_cast<const uint8_t*>(std::memchr(data, 0, size));
  size_t spec_len = nul ? size_t(nul - data) : size;
  if (spec_len > kMaxSpecBytes) return;
  std::string text(reinterpret_cast<const char*>(data), spec_len);
  if (text.find('/') != std::string::npos) return;
  std::string s;
  for (char c : text) s += c == '$' ? dir().string() + "/" : std::string(1, c);
  if (s == "head" || s.rfind("head@", 0) == 0 || s.find("/..") != std::string::npos || !stays_private(s)) return;
  size_t content = nul ? spec_len + 1 : size;
  fuzz::write_bytes(dir() / "f", data + content, size - content);

  VolumeShape shape{};
  if (!fuzz::refuses_or_runs<VolumeError>(kTarget, [&] { shape = probe_volume_spec(s); })) return;
  if (voxels(shape.dims) > kMaxLoadVoxels) return;
  Volume v;
  // The probe reads headers only, so the load may still refuse (a body of the wrong size); what
  // it gives, the probe must have told.
  if (!fuzz::refuses_or_runs<VolumeError>(kTarget, [&] { v = load_volume_spec(s); })) return;
  if (v.dims != shape.dims || v.type != shape.type)
    fuzz::finding(kTarget, "probe_volume_spec and load_volume_spec disagree on '" + s + "'");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  switch (data[0] % 3) {
    case 0: den(data + 1, size - 1); break;
    case 1: raw(data + 1, size - 1); break;
    case 2: spec(data + 1, size - 1); break;
  }
  return 0;
}
