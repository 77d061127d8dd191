// The permutation M of the lattice: the decomposition's steps quantised in one arithmetic and
// applied to integer points, and the neighbourhood and overlap that measuring M gives (the
// decomposition's own maths is shear.cpp's; both are declared in shear.h).
#include "programs/volren/frontend/shear.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace mpsim::volren {

const char* to_string(ShiftArithmetic a) {
  switch (a) {
    case ShiftArithmetic::Double: return "double";
    case ShiftArithmetic::Float32: return "float32";
    case ShiftArithmetic::Fixed16: return "fixed16";
  }
  return "?";
}

namespace {
int32_t to_q16(double v) {
  const double scaled = std::ldexp(v, kShiftFractionBits);
  if (!(std::abs(scaled) < std::numeric_limits<int32_t>::max()))
    throw std::invalid_argument("shear coefficient or offset too large for Q15.16");
  return static_cast<int32_t>(std::llround(scaled));
}
}  // namespace

LatticePermutation::LatticePermutation(const Decomposition& d, ShiftArithmetic arithmetic,
                                       int32_t max_abs_coordinate)
    : arithmetic_(arithmetic) {
  for (const auto& s : d.steps) {
    QuantisedStep q;
    q.kind = s.kind;
    if (s.kind == LatticeStep::Kind::Permute) {
      q.perm = s.perm;
      q.translation = s.translation;
      q.exact = true;
      steps_.push_back(q);
      continue;
    }
    q.axis = s.axis;
    int k = 0;
    for (int j = 0; j < 3; ++j)
      if (j != s.axis) q.other_axes[k++] = j;
    q.exact = s.exact;
    for (int i = 0; i < 2; ++i) {
      q.coef_f64[i] = s.coef[q.other_axes[i]];
      q.coef_f32[i] = static_cast<float>(q.coef_f64[i]);
      q.coef_q16[i] = to_q16(q.coef_f64[i]);
    }
    q.offset_f64 = s.offset;
    q.offset_f32 = static_cast<float>(s.offset);
    q.offset_q16 = to_q16(s.offset);
    if (arithmetic == ShiftArithmetic::Fixed16) {
      int64_t worst = std::llabs(q.coef_q16[0]) * int64_t{max_abs_coordinate} +
                      std::llabs(q.coef_q16[1]) * int64_t{max_abs_coordinate} +
                      std::llabs(q.offset_q16) + (int64_t{1} << (kShiftFractionBits - 1));
      if (worst > std::numeric_limits<int32_t>::max())
        throw std::invalid_argument("shear coefficients too large for Q15.16 shifts");
    }
    steps_.push_back(q);
  }
}

namespace {

template <ShiftArithmetic A>
inline int32_t shift_in(const QuantisedStep& s, const Int3& p) {
  const int32_t u = p[s.other_axes[0]], v = p[s.other_axes[1]];
  if constexpr (A == ShiftArithmetic::Double) {
    double sum = s.coef_f64[0] * u + s.coef_f64[1] * v;
    sum = sum + s.offset_f64;
    return static_cast<int32_t>(std::floor(sum + 0.5));
  } else if constexpr (A == ShiftArithmetic::Float32) {
    const float cu = s.coef_f32[0] * static_cast<float>(u);
    const float cv = s.coef_f32[1] * static_cast<float>(v);
    float sum = cu + cv;
    sum = sum + s.offset_f32;
    return static_cast<int32_t>(std::floor(sum + 0.5f));
  } else {
    const int32_t sum = s.coef_q16[0] * u + s.coef_q16[1] * v + s.offset_q16;
    // Arithmetic right shift: floor((sum + 1/2) / 2^16).
    return (sum + (int32_t{1} << (kShiftFractionBits - 1))) >> kShiftFractionBits;
  }
}

template <ShiftArithmetic A>
Int3 apply_steps(const std::vector<QuantisedStep>& steps, Int3 p) {
  for (const auto& s : steps) {
    if (s.kind == LatticeStep::Kind::Permute) {
      Int3 q;
      for (int a = 0; a < 3; ++a) q[a] = s.perm.sign[a] * p[s.perm.source[a]] + s.translation[a];
      p = q;
    } else {
      p[s.axis] += shift_in<A>(s, p);
    }
  }
  return p;
}

}  // namespace

int32_t rounded_shift(const QuantisedStep& s, const Int3& p, ShiftArithmetic a) {
  switch (a) {
    case ShiftArithmetic::Double: return shift_in<ShiftArithmetic::Double>(s, p);
    case ShiftArithmetic::Float32: return shift_in<ShiftArithmetic::Float32>(s, p);
    case ShiftArithmetic::Fixed16: return shift_in<ShiftArithmetic::Fixed16>(s, p);
  }
  return 0;
}

namespace {

template <ShiftArithmetic A>
void apply_steps_soa(const std::vector<QuantisedStep>& steps, int32_t* x, int32_t* y, int32_t* z, size_t n) {
  int32_t* c[3] = {x, y, z};
  for (const auto& s : steps) {
    if (s.kind == LatticeStep::Kind::Permute) {
      for (size_t i = 0; i < n; ++i) {
        const int32_t p[3] = {x[i], y[i], z[i]};
        for (int a = 0; a < 3; ++a) c[a][i] = s.perm.sign[a] * p[s.perm.source[a]] + s.translation[a];
      }
      continue;
    }
    int32_t* __restrict out = c[s.axis];
    const int32_t* __restrict u = c[s.other_axes[0]];
    const int32_t* __restrict v = c[s.other_axes[1]];
    for (size_t i = 0; i < n; ++i) {
      if constexpr (A == ShiftArithmetic::Double) {
        double sum = s.coef_f64[0] * u[i] + s.coef_f64[1] * v[i];
        sum = sum + s.offset_f64;
        out[i] += static_cast<int32_t>(std::floor(sum + 0.5));
      } else if constexpr (A == ShiftArithmetic::Float32) {
        const float cu = s.coef_f32[0] * static_cast<float>(u[i]);
        const float cv = s.coef_f32[1] * static_cast<float>(v[i]);
        float sum = cu + cv;
        sum = sum + s.offset_f32;
        out[i] += static_cast<int32_t>(std::floor(sum + 0.5f));
      } else {
        const int32_t sum = s.coef_q16[0] * u[i] + s.coef_q16[1] * v[i] + s.offset_q16;
        out[i] += (sum + (int32_t{1} << (kShiftFractionBits - 1))) >> kShiftFractionBits;
      }
    }
  }
}

}  // namespace

void LatticePermutation::apply(int32_t* x, int32_t* y, int32_t* z, size_t count) const {
  switch (arithmetic_) {
    case ShiftArithmetic::Double: apply_steps_soa<ShiftArithmetic::Double>(steps_, x, y, z, count); break;
    case ShiftArithmetic::Float32: apply_steps_soa<ShiftArithmetic::Float32>(steps_, x, y, z, count); break;
    case ShiftArithmetic::Fixed16: apply_steps_soa<ShiftArithmetic::Fixed16>(steps_, x, y, z, count); break;
  }
}

Int3 LatticePermutation::apply(Int3 p) const {
  switch (arithmetic_) {
    case ShiftArithmetic::Double: return apply_steps<ShiftArithmetic::Double>(steps_, p);
    case ShiftArithmetic::Float32: return apply_steps<ShiftArithmetic::Float32>(steps_, p);
    case ShiftArithmetic::Fixed16: return apply_steps<ShiftArithmetic::Fixed16>(steps_, p);
  }
  return p;
}

Neighbourhood measure_neighbourhood(const Decomposition& d, const Int3& dims,
                                    ShiftArithmetic arithmetic) {
  LatticePermutation m(d, arithmetic);
  Affine inv = d.target.inverse();
  Neighbourhood nb;
  double best2 = 0;
  const size_t slab = size_t(dims[0]) * dims[1];
  std::vector<int32_t> qx(slab), qy(slab), qz(slab);
  for (int32_t z = 0; z < dims[2]; ++z) {
    size_t k = 0;
    for (int32_t y = 0; y < dims[1]; ++y)
      for (int32_t x = 0; x < dims[0]; ++x, ++k) {
        qx[k] = x;
        qy[k] = y;
        qz[k] = z;
      }
    m.apply(qx.data(), qy.data(), qz.data(), slab);
    k = 0;
    for (int32_t y = 0; y < dims[1]; ++y)
      for (int32_t x = 0; x < dims[0]; ++x, ++k) {
        Vec3 back = inv.apply(Vec3{double(qx[k]), double(qy[k]), double(qz[k])});
        Vec3 delta{back[0] - x, back[1] - y, back[2] - z};
        double e2 = 0;
        for (int a = 0; a < 3; ++a) {
          nb.max_abs[a] = std::max(nb.max_abs[a], std::abs(delta[a]));
          e2 += delta[a] * delta[a];
        }
        best2 = std::max(best2, e2);
      }
  }
  nb.max_euclidean = std::sqrt(best2);
  return nb;
}

Overlap trilinear_overlap(const Neighbourhood& c, double slack) {
  Overlap o;
  for (int a = 0; a < 3; ++a) {
    double reach = c.max_abs[a] + slack;
    o.below[a] = static_cast<int32_t>(std::ceil(reach));
    o.above[a] = static_cast<int32_t>(std::floor(reach)) + 1;
  }
  return o;
}

Overlap trilinear_overlap(const Decomposition& d) {
  return trilinear_overlap(neighbourhood_bound(d), kOverlapSlack);
}

}  // namespace mpsim::volren
