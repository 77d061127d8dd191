#include "programs/volren/frontend/view.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mpsim::volren {

const char* to_string(Arithmetic a) {
  switch (a) {
    case Arithmetic::Float32: return "float32";
    case Arithmetic::Fixed8: return "fixed8";
  }
  return "?";
}

bool parse_arithmetic(const std::string& t, Arithmetic* out) {
  if (t == "float32" || t == "float") {
    *out = Arithmetic::Float32;
    return true;
  }
  if (t == "fixed8" || t == "fixed") {
    *out = Arithmetic::Fixed8;
    return true;
  }
  return false;
}

ShiftArithmetic shift_arithmetic(Arithmetic a) {
  return a == Arithmetic::Float32 ? ShiftArithmetic::Float32 : ShiftArithmetic::Fixed16;
}

ViewSpec default_view(const Int3& volume_dims, const EulerDegrees& angles) {
  ViewSpec v;
  v.angles = angles;
  v.volume_dims = volume_dims;
  int side = std::max({volume_dims[0], volume_dims[1], volume_dims[2]});
  v.screen_dims = Int3{side, side, side};
  for (int a = 0; a < 3; ++a) {
    v.rotation_centre[a] = (volume_dims[a] - 1) / 2.0;
    v.screen_centre[a] = (side - 1) / 2.0;
  }
  return v;
}

namespace {
// Centres beyond this are not a volume's: keeps 2c and r * 2^16 far inside int32.
constexpr double kMaxFixedCentre = 4096;
bool is_half_integer_multiple(double v) {
  double twice = 2 * v;
  return twice == std::round(twice) && std::abs(v) < kMaxFixedCentre;
}
}  // namespace

ViewTransform::ViewTransform(const ViewSpec& spec) : spec_(spec) {
  for (int a = 0; a < 3; ++a) {
    if (spec.volume_dims[a] <= 0 || spec.screen_dims[a] <= 0)
      throw std::invalid_argument("view: volume and screen dimensions must be positive");
  }
  rotation_ = spec.use_matrix ? spec.matrix : rotation_matrix(spec.angles);
  if (!is_rotation(rotation_)) throw std::invalid_argument("view: the matrix is not a rotation");
  Mat3 inv = transpose(rotation_);
  fixed_ok_ = true;
  for (int a = 0; a < 3; ++a) {
    for (int j = 0; j < 3; ++j) {
      inv_f32_[a][j] = static_cast<float>(inv[a][j]);
      inv_q15_[a][j] = static_cast<int32_t>(std::lround(std::ldexp(inv[a][j], kRotationFractionBits)));
    }
    r_f32_[a] = static_cast<float>(spec.rotation_centre[a]);
    c_f32_[a] = static_cast<float>(spec.screen_centre[a]);
    fixed_ok_ = fixed_ok_ && is_half_integer_multiple(spec.rotation_centre[a]) &&
                is_half_integer_multiple(spec.screen_centre[a]);
    c2_[a] = static_cast<int32_t>(std::lround(2 * spec.screen_centre[a]));
    r_q16_[a] = static_cast<int32_t>(std::lround(std::ldexp(spec.rotation_centre[a], kPointFractionBits)));
  }
}

Affine ViewTransform::forward() const {
  Affine t;
  t.linear = rotation_;
  Vec3 rr = multiply(rotation_, spec_.rotation_centre);
  for (int a = 0; a < 3; ++a) t.translation[a] = spec_.screen_centre[a] - rr[a];
  return t;
}

Affine ViewTransform::inverse() const { return forward().inverse(); }

Vec3 ViewTransform::reconstruct(const Int3& s) const {
  Vec3 d{s[0] - spec_.screen_centre[0], s[1] - spec_.screen_centre[1], s[2] - spec_.screen_centre[2]};
  Vec3 p{0, 0, 0};
  for (int a = 0; a < 3; ++a) {
    p[a] = rotation_[0][a] * d[0] + rotation_[1][a] * d[1] + rotation_[2][a] * d[2];
    p[a] += spec_.rotation_centre[a];
  }
  return p;
}

Float3 ViewTransform::reconstruct_f32(const Int3& s) const {
  const float d0 = static_cast<float>(s[0]) - c_f32_[0];
  const float d1 = static_cast<float>(s[1]) - c_f32_[1];
  const float d2 = static_cast<float>(s[2]) - c_f32_[2];
  float out[3];
  for (int a = 0; a < 3; ++a) {
    float acc = inv_f32_[a][0] * d0;
    acc = acc + inv_f32_[a][1] * d1;
    acc = acc + inv_f32_[a][2] * d2;
    out[a] = acc + r_f32_[a];
  }
  return Float3{out[0], out[1], out[2]};
}

std::array<int32_t, 3> ViewTransform::reconstruct_q16(const Int3& s) const {
  if (!fixed_ok_)
    throw std::invalid_argument("fixed-point view needs centres that are multiples of 1/2");
  const int32_t h0 = 2 * s[0] - c2_[0], h1 = 2 * s[1] - c2_[1], h2 = 2 * s[2] - c2_[2];
  std::array<int32_t, 3> out;
  for (int a = 0; a < 3; ++a) {
    // Q1.15 times halves is Q16; three terms and the centre stay far inside int32 for screens
    // up to 1024 a side.
    out[a] = inv_q15_[a][0] * h0 + inv_q15_[a][1] * h1 + inv_q15_[a][2] * h2 + r_q16_[a];
  }
  return out;
}

bool ViewTransform::in_screen(const Int3& p) const {
  for (int a = 0; a < 3; ++a)
    if (p[a] < 0 || p[a] >= spec_.screen_dims[a]) return false;
  return true;
}

bool ViewTransform::in_volume(const Int3& p) const {
  for (int a = 0; a < 3; ++a)
    if (p[a] < 0 || p[a] >= spec_.volume_dims[a]) return false;
  return true;
}

Decomposition decompose_view(const ViewTransform& view, ShearSequence sequence) {
  if (view.spec().use_matrix)
    return decompose_rotation(view.rotation(), view.spec().rotation_centre, view.spec().screen_centre,
                              sequence);
  return decompose_rotation(view.spec().angles, view.spec().rotation_centre,
                            view.spec().screen_centre, sequence);
}

Overlap measure_trilinear_overlap(const ViewTransform& view, const Decomposition& d,
                                  Arithmetic arithmetic, const Int3& ring) {
  LatticePermutation m(d, shift_arithmetic(arithmetic));
  Overlap o;
  const Int3 n = view.spec().volume_dims;
  for (int32_t z = -ring[2]; z < n[2] + ring[2]; ++z)
    for (int32_t y = -ring[1]; y < n[1] + ring[1]; ++y)
      for (int32_t x = -ring[0]; x < n[0] + ring[0]; ++x) {
        const Int3 p{x, y, z};
        const Int3 q = m.apply(p);
        int32_t base[3];
        if (arithmetic == Arithmetic::Float32) {
          Float3 f = view.reconstruct_f32(q);
          for (int a = 0; a < 3; ++a) base[a] = static_cast<int32_t>(std::floor(f[a]));
        } else {
          auto f = view.reconstruct_q16(q);
          for (int a = 0; a < 3; ++a) base[a] = f[a] >> kPointFractionBits;
        }
        for (int a = 0; a < 3; ++a) {
          o.below[a] = std::max(o.below[a], p[a] - base[a]);
          o.above[a] = std::max(o.above[a], base[a] + 1 - p[a]);
        }
      }
  return o;
}

}  // namespace mpsim::volren
