// Volumes: the paper's analytic phantoms (cube, sphere) at any size, byte volumes for timing,
// the MRI head (.den), raw files, stacks of 2-D slices, zero padding. Every bad input throws
// VolumeError naming the file and what is wrong.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <functional>
#include <string>
#include <vector>

#include "programs/volren/frontend/shear.h"

namespace mpsim::volren {

class VolumeError : public std::runtime_error {
 public:
  VolumeError(const std::string& source, const std::string& what);
  const std::string& source() const { return source_; }

 private:
  std::string source_;
};

enum class SampleType { U8, U16, F32 };
const char* to_string(SampleType t);
int bytes_per_sample(SampleType t);
double max_sample_value(SampleType t);  // 255, 65535, or 1 for float data

// A scalar volume, x fastest, then y, then z. Values are held as float; for U8/U16 volumes they
// are exactly the integers of the data.
struct Volume {
  Int3 dims{0, 0, 0};
  SampleType type = SampleType::U8;
  std::vector<float> values;

  Volume() = default;
  Volume(const Int3& d, SampleType t);
  size_t size() const { return values.size(); }
  size_t index(int32_t x, int32_t y, int32_t z) const {
    return static_cast<size_t>(x) + static_cast<size_t>(dims[0]) *
                                        (static_cast<size_t>(y) + static_cast<size_t>(dims[1]) * z);
  }
  bool inside(int32_t x, int32_t y, int32_t z) const {
    return x >= 0 && y >= 0 && z >= 0 && x < dims[0] && y < dims[1] && z < dims[2];
  }
  float at(int32_t x, int32_t y, int32_t z) const { return values[index(x, y, z)]; }
  // Outside the volume every sample reads 0 (the renderer's edge rule).
  float at_or_zero(int32_t x, int32_t y, int32_t z) const {
    return inside(x, y, z) ? values[index(x, y, z)] : 0.0f;
  }
  float& ref(int32_t x, int32_t y, int32_t z) { return values[index(x, y, z)]; }
};

// ----- Analytic phantoms (paper section 4) -----
enum class PhantomKind { Cube, Sphere };
struct Phantom {
  PhantomKind kind = PhantomKind::Cube;
  Vec3 centre{0, 0, 0};
  // Cube: inside when cube_lo <= p_a <= cube_hi on every axis; a face not inside (lower or
  // upper) makes that comparison strict. Sphere: value peak * (1 - |p - centre| / radius)
  // inside the radius, 0 outside.
  double cube_lo = 0, cube_hi = 0;
  bool lower_face_inside = true, upper_face_inside = true;
  double radius = 0;
  double peak = 65535;
  double evaluate(const Vec3& p) const;
};

// How the open readings of the paper's phantoms are taken (see programs/volren/FILTER_ERROR.md).
struct PhantomGeometry {
  // Centre at the middle voxel position (n - 1) / 2, or at n / 2 (cube and sphere apart).
  bool cube_centre_on_middle_voxel = true;
  bool sphere_centre_on_middle_voxel = true;
  // Where the cube's analytic faces lie, for width w (64 in 128^3) and lowest voxel lo = n/4.
  enum class CubeFaces {
    OnVoxelCentres,   // [lo, lo + w - 1], faces inside: w voxels, analytic width w - 1
    HalfOpen,         // [lo, lo + w): the loop bounds; w voxels, analytic width w
    HalfVoxelBeyond,  // [lo - 1/2, lo + w - 1/2]: w voxels, analytic width w about the middle
    Open,             // (lo, lo + w - 1): faces outside; w - 2 voxels
    OpenAboutCentre,  // |x - c| < w/2 about the cube's centre c: analytic width w, w - 1 voxels
                      // when c is a lattice point (33..95 in 128^3 with c = n/2)
  };
  CubeFaces cube_faces = CubeFaces::OnVoxelCentres;
};
// The paper's objects scaled to an n^3 volume: cube of width n/2, sphere of diameter n/2, both
// centred, peak = the sample type's maximum (65535 for U16, 255 for U8, 1 for float).
Phantom paper_phantom(PhantomKind kind, int n, SampleType type,
                      const PhantomGeometry& geometry = PhantomGeometry{});

enum class Quantisation { Round, Truncate };
// The discrete volume: the analytic object sampled at the voxel centres (integer points), turned
// into the sample type by rounding (floor(v + 1/2)) or truncation.
Volume sample_phantom(const Phantom& phantom, const Int3& dims, SampleType type,
                      Quantisation q = Quantisation::Round);

// ----- Files -----
// VolPack's .den format (denfile.c): a 62-byte header of 16-bit words (version 1, or 0x0100 when
// byte-swapped; orig/extr/map min, max, len triples; warps) and a 32-bit voxel count, then 8-bit
// voxels, x fastest. Dimensions are map_len.
Volume load_den(const std::string& path);
// A .den file's header alone (the size checks of load_den included, the samples not read).
struct DenHeader {
  Int3 dims;
  uint32_t voxels;
};
DenHeader read_den_header(const std::string& path);
void save_den(const std::string& path, const Volume& v);  // U8 volumes only

enum class Endian { Little, Big };
// Raw samples, x fastest; the file size must be exactly dims * bytes per sample.
Volume load_raw(const std::string& path, const Int3& dims, SampleType type,
                Endian endian = Endian::Little);
void save_raw(const std::string& path, const Volume& v, Endian endian = Endian::Little);

// 2-D slices (any format OpenImageIO reads), one per z, all the same size and one channel (or
// the first channel of several, when allow_multichannel). The type follows the first image:
// 8-bit -> U8, 16-bit -> U16, other -> F32.
Volume load_slices(const std::vector<std::string>& files, bool allow_multichannel = false);
// The same, naming slice z only when it is read (a count is checked against the first slice's
// size before any other is named).
Volume load_slices(size_t count, const std::function<std::string(size_t)>& file_of, bool allow_multichannel = false);
// printf-style pattern with one integer conversion, e.g. "head/slice%03d.png", first..first+count-1.
std::vector<std::string> expand_slice_pattern(const std::string& pattern, int first, int count);

// Zero padding, centred: the old volume sits at offset (new - old) / 2 (rounded down).
Volume pad_to(const Volume& v, const Int3& dims);

// The MRI head of VolPack's examples (brainsmall.den, 128 x 128 x 84), found in this order:
// MPSIM_HEAD_VOLUME (a path), then the file list dpkg keeps for libvolpack1-dev (wherever the
// package put it). A slim image may list it but not have it (dpkg's path-exclude of
// /usr/share/doc); then a VolumeError says how to get it. `dpkg_info` is dpkg's database, for tests.
std::string find_head_volume(const std::string& dpkg_info = "/var/lib/dpkg/info");

// A volume from a command-line spec:
//   phantom:cube:N[:u8|u16|f32]   phantom:sphere:N[:u8|u16|f32]   (default u16; N^3)
//   bytes:N                        the cube phantom at 8 bits (the paper timed byte volumes)
//   head                           find_head_volume()
//   PATH.den | den:PATH
//   raw:PATH:NXxNYxNZ:u8|u16le|u16be|f32le|f32be
//   slices:PATTERN:FIRST:COUNT
// optionally followed by "@pad:N" or "@pad:NXxNYxNZ" (zero padding, centred).
Volume load_volume_spec(const std::string& spec);
// What load_volume_spec would give, read no further than headers (one slice of a stack): so that
// a volume too large for the machine or the host is refused before it is made.
struct VolumeShape {
  Int3 dims;
  SampleType type;
};
VolumeShape probe_volume_spec(const std::string& spec);

}  // namespace mpsim::volren
