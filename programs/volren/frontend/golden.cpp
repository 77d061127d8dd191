#include "programs/volren/frontend/golden.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mpsim::volren {

namespace {

constexpr int kWeightMask = (1 << kWeightBits) - 1;
constexpr int kQ15One = 1 << 15;              // Fixed8 compositing: 1.0
constexpr int kQ15Half = 1 << 14;
constexpr float kByteMax = 255.0f;

Volume like(const Int3& dims, SampleType t) { return Volume(dims, t); }

SampleType output_type(const Volume& src, Arithmetic a) {
  return a == Arithmetic::Float32 ? SampleType::F32 : src.type;
}

void require_integer_data(const Volume& v, Arithmetic a) {
  if (a == Arithmetic::Fixed8 && v.type == SampleType::F32)
    throw std::invalid_argument("the fixed-point variant needs integer (u8/u16) data");
}

int32_t sample_int(const Volume& v, int32_t x, int32_t y, int32_t z) {
  return static_cast<int32_t>(v.at_or_zero(x, y, z));
}

}  // namespace

// ----- PPS -----

float Ramp::evaluate(float x) const {
  if (points.empty()) return 0;
  if (x <= points.front().first) return points.front().second;
  if (x >= points.back().first) return points.back().second;
  for (size_t i = 0; i + 1 < points.size(); ++i) {
    const auto& [x0, y0] = points[i];
    const auto& [x1, y1] = points[i + 1];
    if (x >= x0 && x < x1) {
      float t = (x - x0) / (x1 - x0);
      return y0 + t * (y1 - y0);
    }
  }
  return points.back().second;
}

TransferFunction TransferFunction::scaled_for(SampleType t) {
  TransferFunction tf;
  float scale = static_cast<float>(max_sample_value(t) / kByteMax);
  for (auto* r : {&tf.density, &tf.gradient})
    for (auto& p : r->points) p.first *= scale;
  return tf;
}

Shading Shading::headlight(const ViewTransform& view) {
  Shading s;
  const Mat3& r = view.rotation();
  s.light = Vec3{-r[2][0], -r[2][1], -r[2][2]};
  s.eye = s.light;
  return s;
}

ShadedVolume pps(const Volume& v, const TransferFunction& tf, const Shading& sh, Arithmetic arith) {
  const Int3 n = v.dims;
  ShadedVolume out{like(n, SampleType::F32), like(n, SampleType::F32)};
  const float lx = static_cast<float>(sh.light[0]), ly = static_cast<float>(sh.light[1]),
              lz = static_cast<float>(sh.light[2]);
  Vec3 h{sh.light[0] + sh.eye[0], sh.light[1] + sh.eye[1], sh.light[2] + sh.eye[2]};
  double hn = std::sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
  if (hn > 0)
    for (double& c : h) c /= hn;
  const float hx = static_cast<float>(h[0]), hy = static_cast<float>(h[1]), hz = static_cast<float>(h[2]);
  for (int32_t z = 0; z < n[2]; ++z)
    for (int32_t y = 0; y < n[1]; ++y)
      for (int32_t x = 0; x < n[0]; ++x) {
        const float gx = (v.at_or_zero(x + 1, y, z) - v.at_or_zero(x - 1, y, z)) * 0.5f;
        const float gy = (v.at_or_zero(x, y + 1, z) - v.at_or_zero(x, y - 1, z)) * 0.5f;
        const float gz = (v.at_or_zero(x, y, z + 1) - v.at_or_zero(x, y, z - 1)) * 0.5f;
        const float mag = std::sqrt((gx * gx + gy * gy) + gz * gz);
        float alpha = tf.density.evaluate(v.at(x, y, z));
        if (tf.use_gradient) alpha = alpha * tf.gradient.evaluate(mag);
        float nx = 0, ny = 0, nz = 0;
        if (mag > 0) {
          const float inv = 1.0f / mag;
          nx = -gx * inv;
          ny = -gy * inv;
          nz = -gz * inv;
        }
        const float ndl = std::max(0.0f, (nx * lx + ny * ly) + nz * lz);
        const float ndh = std::max(0.0f, (nx * hx + ny * hy) + nz * hz);
        float power = sh.specular_exponent > 0 ? ndh : 1.0f;
        for (int k = 2; k <= sh.specular_exponent; ++k) power = power * ndh;
        float intensity = sh.ambient + sh.diffuse * ndl;
        intensity = intensity + sh.specular * power;
        intensity = std::min(intensity, 1.0f);
        out.alpha.ref(x, y, z) = alpha;
        out.intensity.ref(x, y, z) = intensity;
      }
  if (arith == Arithmetic::Fixed8) {
    for (Volume* c : {&out.alpha, &out.intensity}) {
      c->type = SampleType::U8;
      for (float& f : c->values) f = std::floor(f * kByteMax + 0.5f);
    }
  }
  return out;
}

// ----- VWS -----

float trilinear_f32(const Volume& v, const Float3& p) {
  const float fx0 = std::floor(p.x), fy0 = std::floor(p.y), fz0 = std::floor(p.z);
  const int32_t x0 = static_cast<int32_t>(fx0), y0 = static_cast<int32_t>(fy0), z0 = static_cast<int32_t>(fz0);
  const float fx = p.x - fx0, fy = p.y - fy0, fz = p.z - fz0;
  const float v000 = v.at_or_zero(x0, y0, z0), v100 = v.at_or_zero(x0 + 1, y0, z0);
  const float v010 = v.at_or_zero(x0, y0 + 1, z0), v110 = v.at_or_zero(x0 + 1, y0 + 1, z0);
  const float v001 = v.at_or_zero(x0, y0, z0 + 1), v101 = v.at_or_zero(x0 + 1, y0, z0 + 1);
  const float v011 = v.at_or_zero(x0, y0 + 1, z0 + 1), v111 = v.at_or_zero(x0 + 1, y0 + 1, z0 + 1);
  const float c00 = v000 + fx * (v100 - v000);
  const float c10 = v010 + fx * (v110 - v010);
  const float c01 = v001 + fx * (v101 - v001);
  const float c11 = v011 + fx * (v111 - v011);
  const float c0 = c00 + fy * (c10 - c00);
  const float c1 = c01 + fy * (c11 - c01);
  return c0 + fz * (c1 - c0);
}

int32_t trilinear_fixed(const Volume& v, const std::array<int32_t, 3>& p) {
  const int32_t x0 = p[0] >> kPointFractionBits, y0 = p[1] >> kPointFractionBits,
                z0 = p[2] >> kPointFractionBits;
  constexpr int kDrop = kPointFractionBits - kWeightBits;
  const int32_t fx = (p[0] >> kDrop) & kWeightMask, fy = (p[1] >> kDrop) & kWeightMask,
                fz = (p[2] >> kDrop) & kWeightMask;
  const int32_t c00 = lerp_fixed(sample_int(v, x0, y0, z0), sample_int(v, x0 + 1, y0, z0), fx);
  const int32_t c10 = lerp_fixed(sample_int(v, x0, y0 + 1, z0), sample_int(v, x0 + 1, y0 + 1, z0), fx);
  const int32_t c01 = lerp_fixed(sample_int(v, x0, y0, z0 + 1), sample_int(v, x0 + 1, y0, z0 + 1), fx);
  const int32_t c11 = lerp_fixed(sample_int(v, x0, y0 + 1, z0 + 1), sample_int(v, x0 + 1, y0 + 1, z0 + 1), fx);
  const int32_t c0 = lerp_fixed(c00, c10, fy);
  const int32_t c1 = lerp_fixed(c01, c11, fy);
  return lerp_fixed(c0, c1, fz);
}

EdgeRing edge_ring_for(const Volume& data, const Decomposition& d, const std::function<bool(float)>& visible) {
  // The box of the visible voxels, in one pass.
  const Int3 n = data.dims;
  Int3 lo = n, hi{-1, -1, -1};
  for (int32_t z = 0; z < n[2]; ++z)
    for (int32_t y = 0; y < n[1]; ++y)
      for (int32_t x = 0; x < n[0]; ++x)
        if (visible(data.at(x, y, z))) {
          const int32_t p[3] = {x, y, z};
          for (int a = 0; a < 3; ++a) {
            lo[a] = std::min(lo[a], p[a]);
            hi[a] = std::max(hi[a], p[a]);
          }
        }
  const Neighbourhood c = neighbourhood_bound(d, false);
  EdgeRing ring;
  for (int a = 0; a < 3; ++a) {
    // Where no rounding moves this axis's coordinates, they stay integers: no ring.
    if (hi[a] < 0 || c.max_abs[a] == 0) continue;
    const int32_t width = 1 + static_cast<int32_t>(std::floor(c.max_abs[a] + kOverlapSlack));
    // A ring point's footprint reaches at most `width` voxels into the volume (one more kept
    // for the renderer's arithmetic).
    if (lo[a] <= width || hi[a] >= n[a] - 1 - width) ring.width[a] = width;
  }
  return ring;
}

bool may_be_opaque(const TransferFunction& tf, float density) { return tf.density.evaluate(density) != 0.0f; }

Volume warp_foh(const Volume& src, const ViewTransform& view, const LatticePermutation& m,
                Arithmetic arith, WarpStats* stats, const EdgeRing& ring) {
  require_integer_data(src, arith);
  if (m.arithmetic() != shift_arithmetic(arith))
    throw std::invalid_argument("the permutation's shift arithmetic does not match the renderer's");
  const Int3 n = src.dims;
  if (n != view.spec().volume_dims) throw std::invalid_argument("volume and view dimensions differ");
  Volume out = like(view.spec().screen_dims, output_type(src, arith));
  WarpStats local;
  const Int3 r = ring.width;
  // One z-slab of lattice points at a time, computed over the slab as the PE array would.
  const int32_t wx = n[0] + 2 * r[0], wy = n[1] + 2 * r[1];
  const size_t slab = size_t(wx) * wy;
  std::vector<int32_t> dx(slab), dy(slab), dz(slab);
  for (int32_t z = -r[2]; z < n[2] + r[2]; ++z) {
    size_t k = 0;
    for (int32_t y = -r[1]; y < n[1] + r[1]; ++y)
      for (int32_t x = -r[0]; x < n[0] + r[0]; ++x, ++k) {
        dx[k] = x;
        dy[k] = y;
        dz[k] = z;
      }
    m.apply(dx.data(), dy.data(), dz.data(), slab);
    k = 0;
    for (int32_t y = -r[1]; y < n[1] + r[1]; ++y)
      for (int32_t x = -r[0]; x < n[0] + r[0]; ++x, ++k) {
        const bool in_ring = !src.inside(x, y, z);
        const Int3 dest{dx[k], dy[k], dz[k]};
        if (!view.in_screen(dest)) {
          if (!in_ring) ++local.dropped;
          continue;
        }
        int32_t base[3];
        float value;
        if (arith == Arithmetic::Float32) {
          const Float3 p = view.reconstruct_f32(dest);
          for (int a = 0; a < 3; ++a) base[a] = static_cast<int32_t>(std::floor(p[a]));
          value = trilinear_f32(src, p);
        } else {
          const auto p = view.reconstruct_q16(dest);
          for (int a = 0; a < 3; ++a) base[a] = p[a] >> kPointFractionBits;
          value = static_cast<float>(trilinear_fixed(src, p));
        }
        if (in_ring) {
          bool touches = true;
          for (int a = 0; a < 3; ++a) touches = touches && base[a] >= -1 && base[a] < n[a];
          if (!touches) continue;
        } else {
          const int32_t own[3] = {x, y, z};
          for (int a = 0; a < 3; ++a) {
            local.footprint.below[a] = std::max(local.footprint.below[a], own[a] - base[a]);
            local.footprint.above[a] = std::max(local.footprint.above[a], base[a] + 1 - own[a]);
          }
        }
        ++local.sent;
        out.ref(dest[0], dest[1], dest[2]) = value;
      }
  }
  if (stats) *stats = local;
  return out;
}

Volume warp_trilinear_backward(const Volume& src, const ViewTransform& view, Arithmetic arith) {
  require_integer_data(src, arith);
  const Int3 s = view.spec().screen_dims;
  Volume out = like(s, output_type(src, arith));
  for (int32_t z = 0; z < s[2]; ++z)
    for (int32_t y = 0; y < s[1]; ++y)
      for (int32_t x = 0; x < s[0]; ++x) {
        const Int3 q{x, y, z};
        out.ref(x, y, z) = arith == Arithmetic::Float32
                               ? trilinear_f32(src, view.reconstruct_f32(q))
                               : static_cast<float>(trilinear_fixed(src, view.reconstruct_q16(q)));
      }
  return out;
}

Volume warp_zoh(const Volume& src, const ViewTransform& view, Arithmetic arith) {
  require_integer_data(src, arith);
  const Int3 s = view.spec().screen_dims;
  Volume out = like(s, output_type(src, arith));
  for (int32_t z = 0; z < s[2]; ++z)
    for (int32_t y = 0; y < s[1]; ++y)
      for (int32_t x = 0; x < s[0]; ++x) {
        const Int3 q{x, y, z};
        int32_t nearest[3];
        if (arith == Arithmetic::Float32) {
          const Float3 p = view.reconstruct_f32(q);
          for (int a = 0; a < 3; ++a) nearest[a] = static_cast<int32_t>(std::floor(p[a] + 0.5f));
        } else {
          const auto p = view.reconstruct_q16(q);
          for (int a = 0; a < 3; ++a)
            nearest[a] = (p[a] + (1 << (kPointFractionBits - 1))) >> kPointFractionBits;
        }
        out.ref(x, y, z) = src.at_or_zero(nearest[0], nearest[1], nearest[2]);
      }
  return out;
}

namespace {

// A grid of samples placed at integer positions origin + index in the current space.
struct Grid {
  Int3 origin{0, 0, 0};
  Volume data;
  float at_or_zero(const Int3& p) const {
    return data.at_or_zero(p[0] - origin[0], p[1] - origin[1], p[2] - origin[2]);
  }
};

Grid fixed_grid(const Int3& dims, SampleType t) { return Grid{Int3{0, 0, 0}, Volume(dims, t)}; }

// The grid a shear pass writes: the input's extent along the sheared axis moved by the range of
// shifts over the input's extent in the other two coordinates, one sample of margin each side.
Grid grown_grid_for_shear(const Grid& in, const QuantisedStep& s) {
  double lo = 0, hi = 0;
  bool first = true;
  for (int cu = 0; cu < 2; ++cu)
    for (int cv = 0; cv < 2; ++cv) {
      int ua = s.other_axes[0], va = s.other_axes[1];
      double u = in.origin[ua] + (cu ? in.data.dims[ua] - 1 : 0);
      double v = in.origin[va] + (cv ? in.data.dims[va] - 1 : 0);
      double shift = s.coef_f64[0] * u + s.coef_f64[1] * v + s.offset_f64;
      lo = first ? shift : std::min(lo, shift);
      hi = first ? shift : std::max(hi, shift);
      first = false;
    }
  Grid out;
  out.origin = in.origin;
  Int3 dims = in.data.dims;
  const int a = s.axis;
  out.origin[a] = in.origin[a] + static_cast<int32_t>(std::floor(lo)) - 1;
  dims[a] = in.data.dims[a] + static_cast<int32_t>(std::ceil(hi) - std::floor(lo)) + 2;
  out.data = Volume(dims, in.data.type);
  return out;
}

Grid grown_grid_for_permutation(const Grid& in, const QuantisedStep& s) {
  Int3 lo{0, 0, 0}, hi{0, 0, 0};
  for (int a = 0; a < 3; ++a) {
    int src = s.perm.source[a];
    int32_t e0 = s.perm.sign[a] * in.origin[src] + s.translation[a];
    int32_t e1 = s.perm.sign[a] * (in.origin[src] + in.data.dims[src] - 1) + s.translation[a];
    lo[a] = std::min(e0, e1);
    hi[a] = std::max(e0, e1);
  }
  Grid out;
  out.origin = lo;
  out.data = Volume(Int3{hi[0] - lo[0] + 1, hi[1] - lo[1] + 1, hi[2] - lo[2] + 1}, in.data.type);
  return out;
}

void shear_pass(const Grid& in, Grid* out, const QuantisedStep& s, Arithmetic arith) {
  const Int3 d = out->data.dims;
  const int a = s.axis, ua = s.other_axes[0], va = s.other_axes[1];
  for (int32_t k = 0; k < d[2]; ++k)
    for (int32_t j = 0; j < d[1]; ++j)
      for (int32_t i = 0; i < d[0]; ++i) {
        Int3 p{out->origin[0] + i, out->origin[1] + j, out->origin[2] + k};
        Int3 lo = p, hi = p;
        float value;
        if (arith == Arithmetic::Float32) {
          const float cu = s.coef_f32[0] * static_cast<float>(p[ua]);
          const float cv = s.coef_f32[1] * static_cast<float>(p[va]);
          float shift = cu + cv;
          shift = shift + s.offset_f32;
          const float src = static_cast<float>(p[a]) - shift;
          const float base = std::floor(src);
          const float f = src - base;
          lo[a] = static_cast<int32_t>(base);
          hi[a] = lo[a] + 1;
          const float v0 = in.at_or_zero(lo), v1 = in.at_or_zero(hi);
          value = v0 + f * (v1 - v0);
        } else {
          const int32_t shift = s.coef_q16[0] * p[ua] + s.coef_q16[1] * p[va] + s.offset_q16;
          const int32_t src = p[a] * (1 << kShiftFractionBits) - shift;
          lo[a] = src >> kShiftFractionBits;
          hi[a] = lo[a] + 1;
          const int32_t f = (src >> (kShiftFractionBits - kWeightBits)) & kWeightMask;
          value = static_cast<float>(lerp_fixed(static_cast<int32_t>(in.at_or_zero(lo)),
                                                static_cast<int32_t>(in.at_or_zero(hi)), f));
        }
        out->data.ref(i, j, k) = value;
      }
}

// Samples outside a grid read 0, so dropping all-zero borders changes no result; it keeps the
// grown grids from swelling pass after pass.
void crop_to_support(Grid* g) {
  const Int3 d = g->data.dims;
  Int3 lo{d[0], d[1], d[2]}, hi{-1, -1, -1};
  for (int32_t z = 0; z < d[2]; ++z)
    for (int32_t y = 0; y < d[1]; ++y)
      for (int32_t x = 0; x < d[0]; ++x) {
        if (g->data.at(x, y, z) == 0.0f) continue;
        lo = Int3{std::min(lo[0], x), std::min(lo[1], y), std::min(lo[2], z)};
        hi = Int3{std::max(hi[0], x), std::max(hi[1], y), std::max(hi[2], z)};
      }
  if (hi[0] < 0) {
    g->data = Volume(Int3{1, 1, 1}, g->data.type);
    return;
  }
  if (lo == Int3{0, 0, 0} && hi == Int3{d[0] - 1, d[1] - 1, d[2] - 1}) return;
  Grid out;
  out.origin = Int3{g->origin[0] + lo[0], g->origin[1] + lo[1], g->origin[2] + lo[2]};
  out.data = Volume(Int3{hi[0] - lo[0] + 1, hi[1] - lo[1] + 1, hi[2] - lo[2] + 1}, g->data.type);
  for (int32_t z = 0; z < out.data.dims[2]; ++z)
    for (int32_t y = 0; y < out.data.dims[1]; ++y)
      for (int32_t x = 0; x < out.data.dims[0]; ++x)
        out.data.ref(x, y, z) = g->data.at(x + lo[0], y + lo[1], z + lo[2]);
  *g = std::move(out);
}

void permutation_pass(const Grid& in, Grid* out, const QuantisedStep& s) {
  const SignedPermutation inv = s.perm.inverse();
  const Int3 d = out->data.dims;
  for (int32_t k = 0; k < d[2]; ++k)
    for (int32_t j = 0; j < d[1]; ++j)
      for (int32_t i = 0; i < d[0]; ++i) {
        Int3 p{out->origin[0] + i, out->origin[1] + j, out->origin[2] + k};
        Int3 shifted{p[0] - s.translation[0], p[1] - s.translation[1], p[2] - s.translation[2]};
        Int3 q;
        for (int a = 0; a < 3; ++a) q[a] = inv.sign[a] * shifted[inv.source[a]];
        out->data.ref(i, j, k) = in.at_or_zero(q);
      }
}

}  // namespace

std::vector<QuantisedStep> multipass_steps(const ViewTransform& view, Arithmetic arith, const MultipassOptions& options) {
  if (options.sequence != ShearSequence::NineShear && options.sequence != ShearSequence::NineShearQuarterTurns)
    throw std::invalid_argument("multipass uses the nine-shear sequences");
  const EulerDegrees angles =
      view.spec().use_matrix ? euler_from_matrix(view.rotation()) : view.spec().angles;
  Decomposition d = decompose_nine_shear(angles, view.spec().rotation_centre, view.spec().screen_centre,
                                         options.sequence == ShearSequence::NineShearQuarterTurns,
                                         options.mirrored_pairs);
  return LatticePermutation(d, shift_arithmetic(arith)).steps();
}

Volume warp_multipass(const Volume& src, const ViewTransform& view, Arithmetic arith,
                      const MultipassOptions& options) {
  return warp_multipass_with_box(src, view, arith, options, nullptr);
}

Volume warp_multipass_with_box(const Volume& src, const ViewTransform& view, Arithmetic arith,
                               const MultipassOptions& options, Box3* box) {
  require_integer_data(src, arith);
  const std::vector<QuantisedStep> steps = multipass_steps(view, arith, options);
  const SampleType t = output_type(src, arith);
  Grid cur{Int3{0, 0, 0}, src};
  cur.data.type = t;
  Int3 lo{0, 0, 0}, hi{src.dims[0] - 1, src.dims[1] - 1, src.dims[2] - 1};
  for (const auto& s : steps) {
    Grid next = options.clip_to_volume_box
                    ? fixed_grid(src.dims, t)
                    : (s.kind == LatticeStep::Kind::Shear ? grown_grid_for_shear(cur, s)
                                                          : grown_grid_for_permutation(cur, s));
    if (s.kind == LatticeStep::Kind::Shear) shear_pass(cur, &next, s, arith);
    else permutation_pass(cur, &next, s);
    cur = std::move(next);
    if (!options.clip_to_volume_box) crop_to_support(&cur);
    if (arith == Arithmetic::Float32 && options.intermediate != MultipassOptions::Intermediate::None) {
      const bool trunc = options.intermediate == MultipassOptions::Intermediate::Truncate;
      for (float& v : cur.data.values) v = trunc ? std::floor(v) : std::floor(v + 0.5f);
    }
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], cur.origin[a]);
      hi[a] = std::max(hi[a], cur.origin[a] + cur.data.dims[a] - 1);
    }
  }
  if (box) {
    box->lo = lo;
    for (int a = 0; a < 3; ++a) box->size[a] = hi[a] - lo[a] + 1;
  }
  const Int3 sd = view.spec().screen_dims;
  Volume out(sd, t);
  for (int32_t z = 0; z < sd[2]; ++z)
    for (int32_t y = 0; y < sd[1]; ++y)
      for (int32_t x = 0; x < sd[0]; ++x) out.ref(x, y, z) = cur.at_or_zero(Int3{x, y, z});
  return out;
}

// ----- CS -----

const char* to_string(Compositing c) { return c == Compositing::Over ? "over" : "max"; }
bool parse_compositing(const std::string& t, Compositing* out) {
  if (t == "over") { *out = Compositing::Over; return true; }
  if (t == "max" || t == "mip") { *out = Compositing::Maximum; return true; }
  return false;
}

namespace {

struct PartialF {
  float e, t;
};
struct PartialQ {
  int32_t e, t;
};

PartialF over(const PartialF& front, const PartialF& back) {
  return PartialF{front.e + front.t * back.e, front.t * back.t};
}
int32_t mul_q15(int32_t a, int32_t b) { return (a * b + kQ15Half) >> 15; }
PartialQ over(const PartialQ& front, const PartialQ& back) {
  return PartialQ{front.e + mul_q15(front.t, back.e), mul_q15(front.t, back.t)};
}
constexpr int32_t kByteMaxInt = 255;
// v / 255 in Q1.15, rounded half up (adding half the divisor before the division).
int32_t q15_from_byte(int32_t v) { return (v * kQ15One + kByteMaxInt / 2) / kByteMaxInt; }

template <class P, class Combine>
P tree(std::vector<P> parts, Combine combine) {
  while (parts.size() > 1) {
    std::vector<P> next;
    for (size_t i = 0; i < parts.size(); i += 2)
      next.push_back(i + 1 < parts.size() ? combine(parts[i], parts[i + 1]) : parts[i]);
    parts.swap(next);
  }
  return parts.front();
}

}  // namespace

std::vector<uint8_t> Image::to_u8() const {
  std::vector<uint8_t> out(value.size());
  for (size_t i = 0; i < value.size(); ++i) {
    if (arithmetic == Arithmetic::Float32) {
      float v = std::clamp(value[i], 0.0f, 1.0f);
      out[i] = static_cast<uint8_t>(std::floor(v * kByteMax + 0.5f));
    } else {
      int32_t v = static_cast<int32_t>(value[i]);
      out[i] = static_cast<uint8_t>(std::clamp((v * kByteMaxInt + kQ15Half) >> 15, 0, kByteMaxInt));
    }
  }
  return out;
}

Image composite(const Volume& alpha, const Volume& intensity, Compositing mode, Arithmetic arith,
                int segment_length) {
  if (alpha.dims != intensity.dims) throw std::invalid_argument("alpha and intensity differ in size");
  const Int3 d = alpha.dims;
  const int depth = d[2];
  const int seg = segment_length <= 0 ? depth : std::min(segment_length, depth);
  Image img;
  img.width = d[0];
  img.height = d[1];
  img.arithmetic = arith;
  img.value.assign(size_t(d[0]) * d[1], 0.0f);
  img.transparency.assign(size_t(d[0]) * d[1], arith == Arithmetic::Float32 ? 1.0f : float(kQ15One));
  for (int32_t y = 0; y < d[1]; ++y)
    for (int32_t x = 0; x < d[0]; ++x) {
      const size_t px = size_t(y) * d[0] + x;
      if (arith == Arithmetic::Float32) {
        std::vector<PartialF> parts;
        for (int z0 = 0; z0 < depth; z0 += seg) {
          PartialF acc{0.0f, 1.0f};
          for (int z = z0; z < std::min(z0 + seg, depth); ++z) {
            const float a = alpha.at(x, y, z);
            const float e = a * intensity.at(x, y, z);
            if (mode == Compositing::Over) acc = over(acc, PartialF{e, 1.0f - a});
            else acc.e = std::max(acc.e, e);
          }
          parts.push_back(acc);
        }
        PartialF r = mode == Compositing::Over
                         ? tree(parts, [](const PartialF& f, const PartialF& b) { return over(f, b); })
                         : tree(parts, [](const PartialF& f, const PartialF& b) {
                             return PartialF{std::max(f.e, b.e), 1.0f};
                           });
        img.value[px] = r.e;
        img.transparency[px] = r.t;
      } else {
        std::vector<PartialQ> parts;
        for (int z0 = 0; z0 < depth; z0 += seg) {
          PartialQ acc{0, kQ15One};
          for (int z = z0; z < std::min(z0 + seg, depth); ++z) {
            const int32_t a = q15_from_byte(static_cast<int32_t>(alpha.at(x, y, z)));
            const int32_t i = q15_from_byte(static_cast<int32_t>(intensity.at(x, y, z)));
            const int32_t e = mul_q15(a, i);
            if (mode == Compositing::Over) acc = over(acc, PartialQ{e, kQ15One - a});
            else acc.e = std::max(acc.e, e);
          }
          parts.push_back(acc);
        }
        PartialQ r = mode == Compositing::Over
                         ? tree(parts, [](const PartialQ& f, const PartialQ& b) { return over(f, b); })
                         : tree(parts, [](const PartialQ& f, const PartialQ& b) {
                             return PartialQ{std::max(f.e, b.e), kQ15One};
                           });
        img.value[px] = static_cast<float>(r.e);
        img.transparency[px] = static_cast<float>(r.t);
      }
    }
  return img;
}

// ----- Whole frames -----

const char* to_string(Filter f) {
  switch (f) {
    case Filter::Foh: return "foh";
    case Filter::Zoh: return "zoh";
    case Filter::Multipass: return "multipass";
  }
  return "?";
}
bool parse_filter(const std::string& t, Filter* out) {
  if (t == "foh" || t == "trilinear") { *out = Filter::Foh; return true; }
  if (t == "zoh") { *out = Filter::Zoh; return true; }
  if (t == "multipass") { *out = Filter::Multipass; return true; }
  return false;
}

Frame render(const Volume& density, const ViewSpec& spec, const RenderOptions& o) {
  ViewTransform view(spec);
  Frame f;
  Shading shading = o.headlight ? Shading::headlight(view) : o.shading;
  if (o.headlight) {
    shading.ambient = o.shading.ambient;
    shading.diffuse = o.shading.diffuse;
    shading.specular = o.shading.specular;
    shading.specular_exponent = o.shading.specular_exponent;
  }
  f.shaded = pps(density, o.transfer, shading, o.arithmetic);
  switch (o.filter) {
    case Filter::Foh: {
      f.decomposition = decompose_view(view, o.permutation);
      LatticePermutation m(f.decomposition, shift_arithmetic(o.arithmetic));
      EdgeRing ring;
      if (o.edge_ring)
        ring = edge_ring_for(density, f.decomposition, [&](float v) { return may_be_opaque(o.transfer, v); });
      f.ring = ring;
      f.warped_alpha = warp_foh(f.shaded.alpha, view, m, o.arithmetic, &f.stats, ring);
      f.warped_intensity = warp_foh(f.shaded.intensity, view, m, o.arithmetic, nullptr, ring);
      break;
    }
    case Filter::Zoh:
      f.warped_alpha = warp_zoh(f.shaded.alpha, view, o.arithmetic);
      f.warped_intensity = warp_zoh(f.shaded.intensity, view, o.arithmetic);
      break;
    case Filter::Multipass:
      f.warped_alpha = warp_multipass(f.shaded.alpha, view, o.arithmetic, o.multipass);
      f.warped_intensity = warp_multipass(f.shaded.intensity, view, o.arithmetic, o.multipass);
      break;
  }
  f.image = composite(f.warped_alpha, f.warped_intensity, o.compositing, o.arithmetic, o.segment_length);
  return f;
}

}  // namespace mpsim::volren
