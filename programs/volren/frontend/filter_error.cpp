#include "programs/volren/frontend/filter_error.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mpsim::volren {

const char* to_string(RaySet r) {
  switch (r) {
    case RaySet::All: return "all rays";
    case RaySet::ThroughVolume: return "rays through the volume";
    case RaySet::HitObject: return "rays hitting the object";
    case RaySet::NonzeroError: return "rays with error";
  }
  return "?";
}

const char* to_string(OutputRounding r) {
  switch (r) {
    case OutputRounding::None: return "kept as float";
    case OutputRounding::Truncate: return "truncated";
    case OutputRounding::Round: return "rounded";
  }
  return "?";
}

const char* to_string(ErrorFilter f) {
  switch (f) {
    case ErrorFilter::Zoh: return "zoh";
    case ErrorFilter::Multipass: return "multipass";
    case ErrorFilter::Trilinear: return "trilinear";
  }
  return "?";
}

RayError ray_error(const Volume& res, const Phantom& object, const ViewTransform& view,
                   const ErrorReading& reading, std::vector<float>* per_ray) {
  const Int3 s = view.spec().screen_dims;
  if (res.dims != s) throw std::invalid_argument("resampled volume is not the screen box");
  if (per_ray) per_ray->assign(size_t(s[0]) * s[1], 0.0f);
  double total = 0, worst = 0;
  int64_t rays = 0;
  for (int32_t y = 0; y < s[1]; ++y)
    for (int32_t x = 0; x < s[0]; ++x) {
      double sum = 0;
      bool in_volume = false, in_object = false;
      for (int32_t z = 0; z < s[2]; ++z) {
        const Vec3 p = view.reconstruct(Int3{x, y, z});
        double v = res.at(x, y, z);
        if (reading.output == OutputRounding::Truncate) v = std::floor(v);
        else if (reading.output == OutputRounding::Round) v = std::floor(v + 0.5);
        const double truth = object.evaluate(p);
        sum += std::abs(v - truth);
        if (truth > 0) in_object = true;
        bool inside = true;
        for (int a = 0; a < 3; ++a)
          inside = inside && p[a] >= 0 && p[a] <= view.spec().volume_dims[a] - 1;
        in_volume = in_volume || inside;
      }
      bool counts = true;
      switch (reading.rays) {
        case RaySet::All: break;
        case RaySet::ThroughVolume: counts = in_volume; break;
        case RaySet::HitObject: counts = in_object; break;
        case RaySet::NonzeroError: counts = sum > 0; break;
      }
      if (!counts) continue;
      if (per_ray) (*per_ray)[size_t(y) * s[0] + x] = static_cast<float>(sum);
      ++rays;
      total += sum;
      worst = std::max(worst, sum);
    }
  RayError e;
  e.rays = rays;
  e.mean = rays ? total / rays : 0;
  e.max = worst;
  return e;
}

namespace {

Mat3 rotation_matrix_single_precision(const EulerDegrees& e) {
  const float to_rad = 3.14159265f / 180.0f;
  auto rx = [&](float a) { float s = std::sin(a), c = std::cos(a); return std::array<std::array<float, 3>, 3>{{{1, 0, 0}, {0, c, -s}, {0, s, c}}}; };
  auto ry = [&](float a) { float s = std::sin(a), c = std::cos(a); return std::array<std::array<float, 3>, 3>{{{c, 0, s}, {0, 1, 0}, {-s, 0, c}}}; };
  auto rz = [&](float a) { float s = std::sin(a), c = std::cos(a); return std::array<std::array<float, 3>, 3>{{{c, -s, 0}, {s, c, 0}, {0, 0, 1}}}; };
  auto mul = [](const std::array<std::array<float, 3>, 3>& a, const std::array<std::array<float, 3>, 3>& b) {
    std::array<std::array<float, 3>, 3> m{};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        float acc = 0;
        for (int k = 0; k < 3; ++k) acc = acc + a[i][k] * b[k][j];
        m[i][j] = acc;
      }
    return m;
  };
  const auto x = rx(float(e.x) * to_rad), y = ry(float(e.y) * to_rad), z = rz(float(e.z) * to_rad);
  const auto m = e.order == AxisOrder::XFirst ? mul(z, mul(y, x)) : mul(x, mul(y, z));
  // The float matrix is orthonormal to about 1e-7; make it exactly a rotation nearby (Gram-Schmidt
  // on its rows in double) so that the decomposition's det = 1 premise holds.
  Mat3 out;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out[i][j] = m[i][j];
  auto normalise = [](std::array<double, 3>& v) {
    double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (double& c : v) c /= n;
  };
  normalise(out[0]);
  double d = out[1][0] * out[0][0] + out[1][1] * out[0][1] + out[1][2] * out[0][2];
  for (int j = 0; j < 3; ++j) out[1][j] -= d * out[0][j];
  normalise(out[1]);
  out[2] = {out[0][1] * out[1][2] - out[0][2] * out[1][1], out[0][2] * out[1][0] - out[0][0] * out[1][2],
            out[0][0] * out[1][1] - out[0][1] * out[1][0]};
  return out;
}

Volume trilinear_double(const Volume& src, const ViewTransform& view) {
  const Int3 s = view.spec().screen_dims;
  Volume out(s, SampleType::F32);
  for (int32_t z = 0; z < s[2]; ++z)
    for (int32_t y = 0; y < s[1]; ++y)
      for (int32_t x = 0; x < s[0]; ++x) {
        const Vec3 p = view.reconstruct(Int3{x, y, z});
        const double bx = std::floor(p[0]), by = std::floor(p[1]), bz = std::floor(p[2]);
        const double fx = p[0] - bx, fy = p[1] - by, fz = p[2] - bz;
        const int32_t x0 = int32_t(bx), y0 = int32_t(by), z0 = int32_t(bz);
        double acc = 0;
        for (int k = 0; k < 2; ++k)
          for (int j = 0; j < 2; ++j)
            for (int i = 0; i < 2; ++i) {
              double w = (i ? fx : 1 - fx) * (j ? fy : 1 - fy) * (k ? fz : 1 - fz);
              acc += w * src.at_or_zero(x0 + i, y0 + j, z0 + k);
            }
        out.ref(x, y, z) = static_cast<float>(acc);
      }
  return out;
}

Volume zoh_double(const Volume& src, const ViewTransform& view) {
  const Int3 s = view.spec().screen_dims;
  Volume out(s, SampleType::F32);
  for (int32_t z = 0; z < s[2]; ++z)
    for (int32_t y = 0; y < s[1]; ++y)
      for (int32_t x = 0; x < s[0]; ++x) {
        const Vec3 p = view.reconstruct(Int3{x, y, z});
        out.ref(x, y, z) = src.at_or_zero(int32_t(std::floor(p[0] + 0.5)), int32_t(std::floor(p[1] + 0.5)),
                                          int32_t(std::floor(p[2] + 0.5)));
      }
  return out;
}

}  // namespace

RayError filter_error(ErrorFilter filter, PhantomKind kind, int n, const EulerDegrees& angles,
                      const ErrorReading& reading, std::vector<float>* per_ray) {
  const SampleType type = SampleType::U16;
  const Phantom object = paper_phantom(kind, n, type, reading.geometry);
  const Int3 dims{n, n, n};
  const Volume volume = sample_phantom(object, dims, type, reading.quantisation);
  EulerDegrees oriented = angles;
  if (!reading.order_for_multipass_only || filter == ErrorFilter::Multipass) oriented.order = reading.order;
  ViewSpec spec = default_view(dims, oriented);
  if (reading.single_precision_matrix) {
    spec.use_matrix = true;
    spec.matrix = rotation_matrix_single_precision(oriented);
  }
  for (int a = 0; a < 3; ++a) {
    if (!reading.rotation_centre_on_middle_voxel) spec.rotation_centre[a] = n / 2.0;
    if (!reading.screen_centre_on_middle_voxel) spec.screen_centre[a] = n / 2.0;
  }
  const ViewTransform view(spec);
  Volume resampled;
  switch (filter) {
    case ErrorFilter::Zoh:
      resampled = reading.double_precision ? zoh_double(volume, view)
                                           : warp_zoh(volume, view, Arithmetic::Float32);
      break;
    case ErrorFilter::Trilinear:
      if (reading.double_precision) {
        resampled = trilinear_double(volume, view);
      } else {
        const Decomposition d = decompose_view(view, ShearSequence::ULUConditioned);
        const LatticePermutation m(d, ShiftArithmetic::Float32);
        const EdgeRing ring = edge_ring_for(volume, d, [](float v) { return v != 0.0f; });
        resampled = warp_foh(volume, view, m, Arithmetic::Float32, nullptr, ring);
      }
      break;
    case ErrorFilter::Multipass:
      resampled = warp_multipass(volume, view, Arithmetic::Float32, reading.multipass);
      break;
  }
  return ray_error(resampled, object, view, reading, per_ray);
}

ErrorTable error_table(int n, const std::vector<EulerDegrees>& angles, const ErrorReading& reading) {
  ErrorTable t;
  if (angles.empty()) return t;
  const ErrorFilter filters[3] = {ErrorFilter::Zoh, ErrorFilter::Multipass, ErrorFilter::Trilinear};
  const PhantomKind kinds[2] = {PhantomKind::Cube, PhantomKind::Sphere};
  for (int f = 0; f < 3; ++f)
    for (int k = 0; k < 2; ++k) {
      double sum = 0, worst = 0;
      for (const auto& a : angles) {
        RayError e = filter_error(filters[f], kinds[k], n, a, reading);
        sum += e.mean;
        worst = std::max(worst, e.max);
      }
      t.mean[f][k] = sum / angles.size();
      t.max[f][k] = worst;
    }
  return t;
}

ErrorReading paper_reading() {
  ErrorReading r;
  r.rotation_centre_on_middle_voxel = false;
  r.screen_centre_on_middle_voxel = false;
  r.geometry.sphere_centre_on_middle_voxel = false;
  // The cube about the same lattice point as the sphere and the rotation: |x - n/2| < n/4, open
  // faces 64 apart, voxels n/4 + 1 .. 3n/4 - 1 (FILTER_ERROR.md, "the cube").
  r.geometry.cube_centre_on_middle_voxel = false;
  r.geometry.cube_faces = PhantomGeometry::CubeFaces::OpenAboutCentre;
  // What the measuring program stores is 16-bit, converted as C converts (truncation): the
  // phantoms and every multipass pass (a shear pass writes a volume the next one reads). The
  // direct filters' samples are compared with the object as computed, in float.
  r.quantisation = Quantisation::Truncate;
  r.output = OutputRounding::None;
  r.multipass.intermediate = MultipassOptions::Intermediate::Truncate;
  return r;
}

PaperTables paper_tables(int n, const ErrorReading& reading, const std::vector<EulerDegrees>& angles) {
  PaperTables t;
  t.table2 = error_table(n, angles, reading);
  t.table3 = error_table(n, {EulerDegrees{kTable3Angle, kTable3Angle, kTable3Angle}}, reading);
  return t;
}

std::vector<double> PaperTables::percent_differences() const {
  std::vector<double> d;
  for (int f = 0; f < 3; ++f)
    for (int k = 0; k < 2; ++k) {
      d.push_back(100 * (table2.mean[f][k] / PaperErrorNumbers::table2_mean[f][k] - 1));
      d.push_back(100 * (table3.mean[f][k] / PaperErrorNumbers::table3_mean[f][k] - 1));
      d.push_back(100 * (table3.max[f][k] / PaperErrorNumbers::table3_max[f][k] - 1));
    }
  return d;
}

double PaperTables::mean_abs_percent() const {
  double s = 0;
  auto d = percent_differences();
  for (double v : d) s += std::abs(v);
  return s / d.size();
}

double PaperTables::max_abs_percent() const {
  double m = 0;
  for (double v : percent_differences()) m = std::max(m, std::abs(v));
  return m;
}

std::vector<EulerDegrees> diagonal_rotations(double first, double last, double step) {
  std::vector<EulerDegrees> out;
  if (step <= 0) throw std::invalid_argument("rotation step must be positive");
  for (int i = 0;; ++i) {
    double a = first + i * step;
    if (a > last + 1e-9) break;
    out.push_back(EulerDegrees{a, a, a});
  }
  return out;
}

}  // namespace mpsim::volren
