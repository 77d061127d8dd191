// The view transform of EQ 9-12: T = T(c) R T(-r), a rotation about the volume's centre r with
// the output centred at c in a screen box, and its inverse T^-1 = T(r) R^T T(-c), which gives the
// reconstruction point of every screen sample. The exact arithmetic of T^-1 (the renderer must
// reproduce it bit for bit) is in programs/volren/ARITHMETIC.md, section "Reconstruction point".
#pragma once

#include <array>
#include <cstdint>

#include "programs/volren/frontend/shear.h"

namespace mpsim::volren {

// Which arithmetic a renderer variant uses end to end (reconstruction point, resampling,
// compositing; ARITHMETIC.md).
enum class Arithmetic {
  Float32,  // IEEE single throughout
  Fixed8,   // 8-bit data, Q16.16 reconstruction points, 8-bit interpolation weights
};
const char* to_string(Arithmetic a);
bool parse_arithmetic(const std::string& text, Arithmetic* out);
ShiftArithmetic shift_arithmetic(Arithmetic a);

struct ViewSpec {
  EulerDegrees angles;
  // When set, the rotation itself (any rotation matrix); `angles` is then ignored.
  bool use_matrix = false;
  Mat3 matrix = identity3();
  Int3 volume_dims{0, 0, 0};
  Int3 screen_dims{0, 0, 0};
  Vec3 rotation_centre{0, 0, 0};  // r, object space (voxel centres at integers)
  Vec3 screen_centre{0, 0, 0};    // c, screen space
};
// The paper's setup: a cubic screen box whose side is the volume's largest side (128^2 image
// for a 128^3 volume), both centres at the middle voxel position (n - 1) / 2.
ViewSpec default_view(const Int3& volume_dims, const EulerDegrees& angles);

// Fraction bits of the fixed variant's reconstruction points (Q16.16) and of its rotation
// entries (Q1.15, |entry| <= 1); screen offsets p' - c are held in halves (Q.1).
constexpr int kPointFractionBits = 16;
constexpr int kRotationFractionBits = 15;

struct Float3 {
  float x = 0, y = 0, z = 0;
  float operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
};

class ViewTransform {
 public:
  explicit ViewTransform(const ViewSpec& spec);

  const ViewSpec& spec() const { return spec_; }
  const Mat3& rotation() const { return rotation_; }
  Affine forward() const;  // object -> screen, double
  Affine inverse() const;  // screen -> object, double

  // T^-1(p') in double (for analysis and the analytic objects).
  Vec3 reconstruct(const Int3& screen) const;
  // T^-1(p') as the Float32 renderer computes it (ARITHMETIC.md): d = float(p') - c,
  // p = ((m0 d0 + m1 d1) + m2 d2) + r per coordinate, every operation in IEEE single.
  Float3 reconstruct_f32(const Int3& screen) const;
  // T^-1(p') as the Fixed8 renderer computes it, in Q16.16 (int32): sum_j m_q15[a][j] *
  // (2 p'_j - 2 c_j) + r_q16[a]. Needs 2c and 2r integral (throws otherwise, at construction
  // of a Fixed8 path; see fixed_supported()).
  std::array<int32_t, 3> reconstruct_q16(const Int3& screen) const;
  bool fixed_supported() const { return fixed_ok_; }

  // The numbers the renderer receives (exactly these, so that its arithmetic matches).
  const std::array<std::array<float, 3>, 3>& inverse_f32() const { return inv_f32_; }
  const std::array<float, 3>& rotation_centre_f32() const { return r_f32_; }
  const std::array<float, 3>& screen_centre_f32() const { return c_f32_; }
  const std::array<std::array<int32_t, 3>, 3>& inverse_q15() const { return inv_q15_; }
  const std::array<int32_t, 3>& screen_centre_twice() const { return c2_; }
  const std::array<int32_t, 3>& rotation_centre_q16() const { return r_q16_; }

  bool in_screen(const Int3& p) const;
  bool in_volume(const Int3& p) const;

 private:
  ViewSpec spec_;
  Mat3 rotation_;
  std::array<std::array<float, 3>, 3> inv_f32_{};
  std::array<float, 3> r_f32_{}, c_f32_{};
  std::array<std::array<int32_t, 3>, 3> inv_q15_{};
  std::array<int32_t, 3> c2_{}, r_q16_{};
  bool fixed_ok_ = false;
};

// The lattice permutation for a view: M approximates T on the object lattice.
Decomposition decompose_view(const ViewTransform& view, ShearSequence sequence);

// The overlap a PE needs, measured exactly in the renderer's arithmetic: for every object voxel
// p, the trilinear footprint of T^-1(M p) (reconstruct_f32 or _q16) relative to p; with `ring`,
// also for the lattice points that many deep around the volume on each axis.
Overlap measure_trilinear_overlap(const ViewTransform& view, const Decomposition& d,
                                  Arithmetic arithmetic, const Int3& ring = Int3{0, 0, 0});

}  // namespace mpsim::volren
