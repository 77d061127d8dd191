// volren-host: the renderer's golden model on the host, and the measurements behind
// programs/volren/MATHS.md and FILTER_ERROR.md (tables printed as Markdown).
//
//   volren-host render --volume SPEC [--filter foh|zoh|multipass] [--rotate X,Y,Z]
//                      [--composite over|max] [--arith float32|fixed8] [--sequence ulu|nine-shear|
//                      nine-shear-quarter] [--segment L] [--image out.png] [--format u8|u16|f32]
//                      [--dump-warped PREFIX]
//   volren-host decompose --rotate X,Y,Z [--size N] [--sequence S]
//   volren-host neighbourhood [--size N] [--step DEG] [--max DEG] [--measure-size N]
//   volren-host coefficients [--count N] [--size N]
//   volren-host filter-error [--size N] [--step DEG] [--images PREFIX] [--jitter]
//   volren-host sensitivity [--size N] [--step DEG]
//   volren-host resample --volume SPEC --rotate X,Y,Z --filter zoh|trilinear|foh --out PREFIX
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <iostream>
#include <algorithm>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "isa/files.h"
#include "programs/volren/frontend/filter_error.h"
#include "programs/volren/frontend/golden.h"
#include "programs/volren/frontend/image_io.h"
#include "programs/volren/frontend/shear.h"
#include "programs/volren/frontend/view.h"
#include "programs/volren/frontend/volume.h"
#include "mpsim_version.h"

using namespace mpsim::volren;

namespace {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Args {
  std::map<std::string, std::string> values;
  std::set<std::string> flags;
  std::set<std::string> used;

  std::string get(const std::string& k, const std::string& def = "") {
    used.insert(k);
    auto it = values.find(k);
    return it == values.end() ? def : it->second;
  }
  bool has(const std::string& k) {
    used.insert(k);
    return values.count(k) || flags.count(k);
  }
  int get_int(const std::string& k, int def) {
    std::string v = get(k);
    if (v.empty()) return def;
    try {
      size_t used_chars = 0;
      int r = std::stoi(v, &used_chars);
      if (used_chars != v.size()) throw 0;
      return r;
    } catch (...) {
      throw UsageError("--" + k + ": not an integer: '" + v + "'");
    }
  }
  double get_double(const std::string& k, double def) {
    std::string v = get(k);
    if (v.empty()) return def;
    try {
      size_t used_chars = 0;
      double r = std::stod(v, &used_chars);
      if (used_chars != v.size()) throw 0;
      return r;
    } catch (...) {
      throw UsageError("--" + k + ": not a number: '" + v + "'");
    }
  }
  void check_all_used() const {
    for (const auto& [k, v] : values)
      if (!used.count(k)) throw UsageError("unknown option --" + k);
    for (const auto& k : flags)
      if (!used.count(k)) throw UsageError("unknown option --" + k);
  }
};

// Options that take no value.
const std::set<std::string> kFlags = {"jitter", "no-headlight"};

Args parse_args(int argc, char** argv, int first) {
  Args a;
  for (int i = first; i < argc; ++i) {
    std::string s = argv[i];
    if (s.rfind("--", 0) != 0) throw UsageError("unexpected argument '" + s + "'");
    std::string key = s.substr(2);
    std::string value;
    size_t eq = key.find('=');
    if (eq != std::string::npos) {
      value = key.substr(eq + 1);
      key = key.substr(0, eq);
      a.values[key] = value;
    } else if (kFlags.count(key)) {
      a.flags.insert(key);
    } else {
      if (i + 1 >= argc) throw UsageError("--" + key + " needs a value");
      a.values[key] = argv[++i];
    }
  }
  return a;
}

EulerDegrees parse_rotation(const std::string& text) {
  EulerDegrees e;
  double v[3];
  std::stringstream ss(text);
  std::string item;
  int n = 0;
  while (std::getline(ss, item, ',')) {
    if (n >= 3) throw UsageError("--rotate: expected X,Y,Z degrees, got '" + text + "'");
    try {
      size_t used = 0;
      v[n] = std::stod(item, &used);
      if (used != item.size()) throw 0;
    } catch (...) {
      throw UsageError("--rotate: not a number: '" + item + "'");
    }
    ++n;
  }
  if (n != 3) throw UsageError("--rotate: expected X,Y,Z degrees, got '" + text + "'");
  e.x = v[0];
  e.y = v[1];
  e.z = v[2];
  return e;
}

ShearSequence parse_sequence(const std::string& t) {
  ShearSequence s;
  if (!parse_shear_sequence(t, &s))
    throw UsageError("--sequence: unknown '" + t + "' (ulu, nine-shear, nine-shear-quarter, ulu-paper)");
  return s;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void print_decomposition(const Decomposition& d, const Int3& dims) {
  std::printf("sequence %s: %s\n", to_string(d.sequence), d.choice.c_str());
  std::printf("%zu steps, %d rounded, largest coefficient %.6f\n", d.steps.size(), d.rounded_steps(),
              d.max_abs_coefficient());
  LatticePermutation f32(d, ShiftArithmetic::Float32);
  LatticePermutation q16(d, ShiftArithmetic::Fixed16);
  std::printf("| # | step | axis | reads | coefficients (double) | offset | float32 bits | Q15.16 |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (size_t i = 0; i < d.steps.size(); ++i) {
    const LatticeStep& s = d.steps[i];
    const QuantisedStep& q = f32.steps()[i];
    const QuantisedStep& k = q16.steps()[i];
    if (s.kind == LatticeStep::Kind::Permute) {
      std::printf("| %zu | permute | - | - | out = (%s%c, %s%c, %s%c) | (%d, %d, %d) | exact | exact |\n", i + 1,
                  s.perm.sign[0] < 0 ? "-" : "", "xyz"[s.perm.source[0]], s.perm.sign[1] < 0 ? "-" : "",
                  "xyz"[s.perm.source[1]], s.perm.sign[2] < 0 ? "-" : "", "xyz"[s.perm.source[2]],
                  s.translation[0], s.translation[1], s.translation[2]);
      continue;
    }
    uint32_t b0, b1, bo;
    std::memcpy(&b0, &q.coef_f32[0], 4);
    std::memcpy(&b1, &q.coef_f32[1], 4);
    std::memcpy(&bo, &q.offset_f32, 4);
    std::printf("| %zu | %s | %c | %c, %c | %.12f, %.12f | %.9f | %08x %08x %08x | %d %d %d |\n", i + 1,
                s.exact ? "exact shift" : "shear", "xyz"[s.axis], "xyz"[q.other_axes[0]],
                "xyz"[q.other_axes[1]], q.coef_f64[0], q.coef_f64[1], s.offset, b0, b1, bo, k.coef_q16[0],
                k.coef_q16[1], k.offset_q16);
  }
  Neighbourhood b = neighbourhood_bound(d);
  std::printf("C bound (per axis x, y, z | Euclidean): %.3f %.3f %.3f | %.3f\n", b.max_abs[0], b.max_abs[1],
              b.max_abs[2], b.max_euclidean);
  Neighbourhood m = measure_neighbourhood(d, dims, ShiftArithmetic::Float32);
  std::printf("C measured on %dx%dx%d (float32 shifts): %.3f %.3f %.3f | %.3f\n", dims[0], dims[1], dims[2],
              m.max_abs[0], m.max_abs[1], m.max_abs[2], m.max_euclidean);
  Overlap o = trilinear_overlap(d);
  std::printf("trilinear overlap (guaranteed): below %d %d %d, above %d %d %d\n", o.below[0], o.below[1],
              o.below[2], o.above[0], o.above[1], o.above[2]);
}

int cmd_decompose(Args& a) {
  EulerDegrees e = parse_rotation(a.get("rotate", "0,0,0"));
  int n = a.get_int("size", 128);
  ShearSequence seq = parse_sequence(a.get("sequence", "ulu"));
  a.check_all_used();
  ViewTransform view(default_view(Int3{n, n, n}, e));
  print_decomposition(decompose_view(view, seq), Int3{n, n, n});
  return 0;
}

// C as a function of angle: rotations about x, y, z alone and about all three at once.
int cmd_neighbourhood(Args& a) {
  int n = a.get_int("size", 128);
  int measure = a.get_int("measure-size", 64);
  double step = a.get_double("step", 5);
  double max_deg = a.get_double("max", 90);
  a.check_all_used();
  const double c = (n - 1) / 2.0;
  const double cm = (measure - 1) / 2.0;
  const Vec3 centre{c, c, c}, centre_m{cm, cm, cm};
  const ShearSequence seqs[] = {ShearSequence::NineShear, ShearSequence::NineShearQuarterTurns,
                                ShearSequence::ULUConditioned, ShearSequence::ULUPaper};
  const char* axes[] = {"x", "y", "z", "x,y,z"};
  std::printf("C = max |p - T^-1(M p)|, max over axes of the per-axis bound, and measured on %d^3 "
              "(float32 shifts), bound / measured; Euclidean bound in brackets\n\n",
              measure);
  std::printf("| axes | angle |");
  for (auto s : seqs) std::printf(" %s |", to_string(s));
  std::printf("\n|---|---|");
  for (size_t i = 0; i < 4; ++i) std::printf("---|");
  std::printf("\n");
  for (int ax = 0; ax < 4; ++ax)
    for (double deg = 0; deg <= max_deg + 1e-9; deg += step) {
      EulerDegrees e;
      if (ax == 0 || ax == 3) e.x = deg;
      if (ax == 1 || ax == 3) e.y = deg;
      if (ax == 2 || ax == 3) e.z = deg;
      std::printf("| %s | %g |", axes[ax], deg);
      for (auto s : seqs) {
        try {
          Decomposition d = decompose_rotation(e, centre, centre, s);
          Neighbourhood b = neighbourhood_bound(d);
          Neighbourhood m = measure_neighbourhood(decompose_rotation(e, centre_m, centre_m, s),
                                                  Int3{measure, measure, measure}, ShiftArithmetic::Float32);
          double bm = std::max({b.max_abs[0], b.max_abs[1], b.max_abs[2]});
          double mm = std::max({m.max_abs[0], m.max_abs[1], m.max_abs[2]});
          std::printf(" %.2f / %.2f [%.2f] |", bm, mm, b.max_euclidean);
        } catch (const SingularDecomposition&) {
          std::printf(" singular |");
        }
      }
      std::printf("\n");
    }
  return 0;
}

// Coefficient sizes, rounded passes and C bounds over uniformly random rotations.
int cmd_coefficients(Args& a) {
  int count = a.get_int("count", 5000);
  int n = a.get_int("size", 128);
  a.check_all_used();
  if (count <= 0) throw UsageError("--count must be positive");
  const double c = (n - 1) / 2.0;
  const Vec3 centre{c, c, c};
  std::printf("%d uniformly random rotations (unit quaternions), %d^3 centres\n\n", count, n);
  std::printf("| sequence | largest coefficient: median / 99%% / max | per-axis C bound: median / 99%% / max "
              "| Euclidean bound: median / max | rounded passes (count) | singular |\n|---|---|---|---|---|---|\n");
  for (auto seq : {ShearSequence::NineShear, ShearSequence::NineShearQuarterTurns, ShearSequence::ULUConditioned,
                   ShearSequence::ULUPaper}) {
    std::mt19937 rng(11);
    std::normal_distribution<double> g;
    std::vector<double> coef, axis, eucl;
    std::map<int, int> rounded;
    int singular = 0;
    for (int i = 0; i < count; ++i) {
      double w = g(rng), x = g(rng), y = g(rng), z = g(rng);
      const double norm = std::sqrt(w * w + x * x + y * y + z * z);
      w /= norm, x /= norm, y /= norm, z /= norm;
      const Mat3 r{{{1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)},
                    {2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)},
                    {2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)}}};
      try {
        Decomposition d = decompose_rotation(r, centre, centre, seq);
        Neighbourhood b = neighbourhood_bound(d);
        coef.push_back(d.max_abs_coefficient());
        axis.push_back(std::max({b.max_abs[0], b.max_abs[1], b.max_abs[2]}));
        eucl.push_back(b.max_euclidean);
        ++rounded[d.rounded_steps()];
      } catch (const SingularDecomposition&) {
        ++singular;
      }
    }
    auto q = [](std::vector<double> v, double f) {
      if (v.empty()) return 0.0;
      std::sort(v.begin(), v.end());
      return v[size_t(f * (v.size() - 1))];
    };
    std::printf("| %s | %.2f / %.2f / %.2f | %.2f / %.2f / %.2f | %.2f / %.2f |", to_string(seq), q(coef, .5),
                q(coef, .99), q(coef, 1), q(axis, .5), q(axis, .99), q(axis, 1), q(eucl, .5), q(eucl, 1));
    for (auto [k, v] : rounded) std::printf(" %d (%d)", k, v);
    std::printf(" | %d |\n", singular);
  }
  return 0;
}

const char* kFilterNames[3] = {"zoh", "multipass", "trilinear"};
const char* kObjectNames[2] = {"cube", "sphere"};

void print_tables(const PaperTables& t) {
  std::printf("Table II (mean over rays, averaged over the rotations)\n\n");
  std::printf("| filter | cube | paper | diff | sphere | paper | diff |\n|---|---|---|---|---|---|---|\n");
  for (int f = 0; f < 3; ++f) {
    std::printf("| %s |", kFilterNames[f]);
    for (int k = 0; k < 2; ++k) {
      double v = t.table2.mean[f][k], p = PaperErrorNumbers::table2_mean[f][k];
      std::printf(" %.0f | %.0f | %+.1f%% |", v, p, 100 * (v / p - 1));
    }
    std::printf("\n");
  }
  std::printf("\nTable III (45, 45, 45 degrees)\n\n");
  std::printf("| filter | cube mean | paper | diff | cube max | paper | diff | sphere mean | paper | diff | "
              "sphere max | paper | diff |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (int f = 0; f < 3; ++f) {
    std::printf("| %s |", kFilterNames[f]);
    for (int k = 0; k < 2; ++k) {
      double m = t.table3.mean[f][k], pm = PaperErrorNumbers::table3_mean[f][k];
      double x = t.table3.max[f][k], px = PaperErrorNumbers::table3_max[f][k];
      std::printf(" %.0f | %.0f | %+.1f%% | %.0f | %.0f | %+.1f%% |", m, pm, 100 * (m / pm - 1), x, px,
                  100 * (x / px - 1));
    }
    std::printf("\n");
  }
  std::printf("\nover the 18 published numbers: mean |diff| %.2f%%, largest %.1f%%\n", t.mean_abs_percent(),
              t.max_abs_percent());
}

int cmd_filter_error(Args& a) {
  int n = a.get_int("size", 128);
  double step = a.get_double("step", kTable2Step);
  std::string images = a.get("images");
  bool jitter = a.has("jitter");
  a.check_all_used();
  auto t0 = std::chrono::steady_clock::now();
  ErrorReading r = paper_reading();
  PaperTables t = paper_tables(n, r, diagonal_rotations(kTable2First, kTable2Last, step));
  std::printf("reading: paper_reading() (programs/volren/FILTER_ERROR.md); %d^3, Table II angles %g..%g "
              "step %g\n\n",
              n, kTable2First, kTable2Last, step);
  print_tables(t);
  if (jitter) {
    // The maxima at exactly 45 degrees sit on a lattice alignment; how they move nearby.
    std::printf("\nTable III maxima near 45 degrees (a, a, a)\n\n| filter | object |");
    const double near[] = {44.9, 44.95, 45.0, 45.05, 45.1};
    for (double d : near) std::printf(" %g |", d);
    std::printf(" paper |\n|---|---|---|---|---|---|---|---|\n");
    const ErrorFilter filters[3] = {ErrorFilter::Zoh, ErrorFilter::Multipass, ErrorFilter::Trilinear};
    for (int f = 0; f < 3; ++f)
      for (int k = 0; k < 2; ++k) {
        std::printf("| %s | %s |", kFilterNames[f], kObjectNames[k]);
        for (double d : near)
          std::printf(" %.0f |", filter_error(filters[f], k ? PhantomKind::Sphere : PhantomKind::Cube, n,
                                              EulerDegrees{d, d, d}, r)
                                     .max);
        std::printf(" %.0f |\n", PaperErrorNumbers::table3_max[f][k]);
      }
  }
  if (!images.empty()) {
    const ErrorFilter filters[3] = {ErrorFilter::Zoh, ErrorFilter::Multipass, ErrorFilter::Trilinear};
    for (int k = 0; k < 2; ++k) {
      // One scale per object, the largest error of the three filters, as Figure 15 ramps them.
      std::vector<std::vector<float>> maps(3);
      float top = 0;
      for (int f = 0; f < 3; ++f) {
        RayError e = filter_error(filters[f], k ? PhantomKind::Sphere : PhantomKind::Cube, n,
                                  EulerDegrees{45, 45, 45}, r, &maps[f]);
        top = std::max(top, static_cast<float>(e.max));
      }
      for (int f = 0; f < 3; ++f) {
        std::string path = images + "_" + kFilterNames[f] + "_" + kObjectNames[k] + ".png";
        write_map(path, n, n, maps[f], top);
        std::printf("wrote %s\n", path.c_str());
      }
    }
  }
  std::printf("\n(%.1f s)\n", seconds_since(t0));
  return 0;
}

int cmd_sensitivity(Args& a) {
  int n = a.get_int("size", 128);
  double step = a.get_double("step", kTable2Step);
  a.check_all_used();
  auto angles = diagonal_rotations(kTable2First, kTable2Last, step);
  struct Row {
    std::string name;
    std::function<void(ErrorReading&)> change;
    std::vector<EulerDegrees> table2 = {};
  };
  using CF = PhantomGeometry::CubeFaces;
  auto loop_bound_cube = [](CF faces) {
    return [faces](ErrorReading& r) {
      r.geometry.cube_centre_on_middle_voxel = true;
      r.geometry.cube_faces = faces;
    };
  };
  std::vector<Row> rows = {
      {"the reading (paper_reading())", [](ErrorReading&) {}},
      {"rotation and screen centre at (n-1)/2", [](ErrorReading& r) { r.rotation_centre_on_middle_voxel = r.screen_centre_on_middle_voxel = true; }},
      {"screen centre at (n-1)/2", [](ErrorReading& r) { r.screen_centre_on_middle_voxel = true; }},
      {"sphere centre at (n-1)/2", [](ErrorReading& r) { r.geometry.sphere_centre_on_middle_voxel = true; }},
      {"all centres at (n-1)/2", [](ErrorReading& r) { r.rotation_centre_on_middle_voxel = r.screen_centre_on_middle_voxel = r.geometry.sphere_centre_on_middle_voxel = true; }},
      // The cube on the loop bounds' voxels n/4 .. 3n/4 - 1 (centred on (n - 1)/2), faces four ways.
      {"cube [n/4, 3n/4 - 1], faces through the outer voxels", loop_bound_cube(CF::OnVoxelCentres)},
      {"cube half-open [n/4, 3n/4)", loop_bound_cube(CF::HalfOpen)},
      {"cube [n/4 - 1/2, 3n/4 - 1/2]", loop_bound_cube(CF::HalfVoxelBeyond)},
      {"cube open (n/4, 3n/4 - 1)", loop_bound_cube(CF::Open)},
      {"phantom voxels rounded", [](ErrorReading& r) { r.quantisation = Quantisation::Round; }},
      {"resampled values truncated to 16 bits", [](ErrorReading& r) { r.output = OutputRounding::Truncate; }},
      {"resampled values rounded to 16 bits", [](ErrorReading& r) { r.output = OutputRounding::Round; }},
      {"multipass intermediates kept as float", [](ErrorReading& r) { r.multipass.intermediate = MultipassOptions::Intermediate::None; }},
      {"multipass intermediates rounded", [](ErrorReading& r) { r.multipass.intermediate = MultipassOptions::Intermediate::Round; }},
      {"nothing stored as integers (all float)", [](ErrorReading& r) { r.quantisation = Quantisation::Round; r.output = OutputRounding::None; r.multipass.intermediate = MultipassOptions::Intermediate::None; }},
      {"multipass: mirrored Paeth pairs", [](ErrorReading& r) { r.multipass.mirrored_pairs = true; }},
      {"multipass: grids clipped to the volume box", [](ErrorReading& r) { r.multipass.clip_to_volume_box = true; }},
      {"rays hitting the object only", [](ErrorReading& r) { r.rays = RaySet::HitObject; }},
      {"rays with error only", [](ErrorReading& r) { r.rays = RaySet::NonzeroError; }},
      {"z rotated first (R = Rx Ry Rz)", [](ErrorReading& r) { r.order = AxisOrder::ZFirst; }},
      {"multipass alone rotates z first", [](ErrorReading& r) { r.order = AxisOrder::ZFirst; r.order_for_multipass_only = true; }},
      {"rotation matrix in single precision", [](ErrorReading& r) { r.single_precision_matrix = true; }},
      {"zoh and trilinear in double", [](ErrorReading& r) { r.double_precision = true; }},
      {"Table II in 1-degree steps", [](ErrorReading&) {}, diagonal_rotations(kTable2First, kTable2Last, 1)},
  };
  std::printf("Percent differences from the paper, one change at a time from paper_reading(), %d^3.\n"
              "Columns: filter/object, T2 = Table II mean, T3 = Table III mean, max = Table III max.\n\n",
              n);
  std::printf("| change |");
  for (int f = 0; f < 3; ++f)
    for (int k = 0; k < 2; ++k) std::printf(" %s %s T2 | T3 | max |", kFilterNames[f], kObjectNames[k]);
  std::printf(" mean abs | worst |\n|---|");
  for (int i = 0; i < 18 + 2; ++i) std::printf("---|");
  std::printf("\n");
  for (const auto& row : rows) {
    auto t0 = std::chrono::steady_clock::now();
    ErrorReading r = paper_reading();
    row.change(r);
    PaperTables t = paper_tables(n, r, row.table2.empty() ? angles : row.table2);
    std::printf("| %s |", row.name.c_str());
    for (double d : t.percent_differences()) std::printf(" %+.1f |", d);
    std::printf(" %.2f | %.1f |\n", t.mean_abs_percent(), t.max_abs_percent());
    std::fflush(stdout);
    std::fprintf(stderr, "%s: %.1f s\n", row.name.c_str(), seconds_since(t0));
  }
  return 0;
}

TransferFunction default_transfer(SampleType t) { return TransferFunction::scaled_for(t); }

int cmd_render(Args& a) {
  std::string spec = a.get("volume");
  if (spec.empty()) throw UsageError("render needs --volume");
  RenderOptions o;
  if (!parse_filter(a.get("filter", "foh"), &o.filter)) throw UsageError("--filter: foh, zoh or multipass");
  if (!parse_compositing(a.get("composite", "over"), &o.compositing)) throw UsageError("--composite: over or max");
  if (!parse_arithmetic(a.get("arith", "float32"), &o.arithmetic)) throw UsageError("--arith: float32 or fixed8");
  o.permutation = parse_sequence(a.get("sequence", "ulu"));
  o.segment_length = a.get_int("segment", 0);
  EulerDegrees e = parse_rotation(a.get("rotate", "0,0,0"));
  std::string image = a.get("image");
  PixelFormat fmt;
  if (!parse_pixel_format(a.get("format", "u8"), &fmt)) throw UsageError("--format: u8, u16 or f32");
  std::string dump = a.get("dump-warped");
  int screen = a.get_int("screen", 0);
  o.headlight = !a.has("no-headlight");
  a.check_all_used();

  auto t0 = std::chrono::steady_clock::now();
  Volume v = load_volume_spec(spec);
  o.transfer = default_transfer(v.type);
  ViewSpec vs = default_view(v.dims, e);
  if (screen > 0) {
    vs.screen_dims = Int3{screen, screen, screen};
    for (int k = 0; k < 3; ++k) vs.screen_centre[k] = (screen - 1) / 2.0;
  }
  Frame f = render(v, vs, o);
  std::printf("volume %s: %dx%dx%d %s; screen %dx%dx%d; filter %s, %s, %s\n", spec.c_str(), v.dims[0],
              v.dims[1], v.dims[2], to_string(v.type), vs.screen_dims[0], vs.screen_dims[1], vs.screen_dims[2],
              to_string(o.filter), to_string(o.compositing), to_string(o.arithmetic));
  if (o.filter == Filter::Foh) {
    std::printf("permutation: %s, %s\n", to_string(o.permutation), f.decomposition.choice.c_str());
    std::printf("sent %lld, dropped outside the screen box %lld\n", static_cast<long long>(f.stats.sent),
                static_cast<long long>(f.stats.dropped));
    Overlap g = trilinear_overlap(f.decomposition);
    std::printf("trilinear footprint used: below %d %d %d, above %d %d %d (guaranteed overlap: below %d %d %d, "
                "above %d %d %d)\n",
                f.stats.footprint.below[0], f.stats.footprint.below[1], f.stats.footprint.below[2],
                f.stats.footprint.above[0], f.stats.footprint.above[1], f.stats.footprint.above[2], g.below[0],
                g.below[1], g.below[2], g.above[0], g.above[1], g.above[2]);
  }
  if (!image.empty()) {
    write_image(image, f.image, fmt);
    std::printf("wrote %s (%dx%d)\n", image.c_str(), f.image.width, f.image.height);
  }
  if (!dump.empty()) {
    for (auto [name, vol] : {std::pair<const char*, const Volume*>{"alpha", &f.warped_alpha},
                             std::pair<const char*, const Volume*>{"intensity", &f.warped_intensity}}) {
      std::string raw = dump + "_" + name + ".raw";
      save_raw(raw, *vol);
      std::ostringstream side;
      side << "{\"dims\": [" << vol->dims[0] << ", " << vol->dims[1] << ", " << vol->dims[2] << "], \"type\": \""
           << (vol->type == SampleType::F32 ? "f32le" : vol->type == SampleType::U16 ? "u16le" : "u8")
           << "\", \"axis_order\": \"x fastest, then y, then z (the view direction)\"}\n";
      mpsim::write_file_atomically(raw + ".json", side.str());
      std::printf("wrote %s (+ .json)\n", raw.c_str());
    }
  }
  std::printf("host time %.3f s\n", seconds_since(t0));
  return 0;
}

// For the scipy reference test: the input volume and its zoh / trilinear resampling, raw float32,
// and the affine map in scipy's convention (input = matrix . output + offset).
int cmd_resample(Args& a) {
  std::string spec = a.get("volume");
  std::string out = a.get("out");
  EulerDegrees e = parse_rotation(a.get("rotate", "0,0,0"));
  std::string filter = a.get("filter", "trilinear");
  a.check_all_used();
  if (spec.empty() || out.empty()) throw UsageError("resample needs --volume and --out");
  Volume v = load_volume_spec(spec);
  ViewTransform view(default_view(v.dims, e));
  Volume r;
  if (filter == "zoh") {
    r = warp_zoh(v, view, Arithmetic::Float32);
  } else if (filter == "trilinear") {
    r = warp_trilinear_backward(v, view, Arithmetic::Float32);
  } else if (filter == "foh") {
    // The permutation warp: screen samples that no voxel maps to stay 0.
    Decomposition d = decompose_view(view, ShearSequence::ULUConditioned);
    r = warp_foh(v, view, LatticePermutation(d, ShiftArithmetic::Float32), Arithmetic::Float32);
  } else {
    throw UsageError("--filter: zoh, trilinear or foh");
  }
  Volume vin = v;
  vin.type = SampleType::F32;
  save_raw(out + "_input.raw", vin);
  save_raw(out + "_output.raw", r);
  Affine inv = view.inverse();
  std::ostringstream j;
  j.precision(17);
  j << "{\"input_dims\": [" << v.dims[0] << ", " << v.dims[1] << ", " << v.dims[2] << "], \"output_dims\": ["
    << r.dims[0] << ", " << r.dims[1] << ", " << r.dims[2] << "], \"filter\": \"" << filter
    << "\", \"matrix_xyz\": [";
  for (int i = 0; i < 3; ++i)
    j << (i ? ", " : "") << "[" << inv.linear[i][0] << ", " << inv.linear[i][1] << ", " << inv.linear[i][2] << "]";
  j << "], \"offset_xyz\": [" << inv.translation[0] << ", " << inv.translation[1] << ", " << inv.translation[2]
    << "]}\n";
  mpsim::write_file_atomically(out + ".json", j.str());
  std::printf("wrote %s_input.raw, %s_output.raw, %s.json\n", out.c_str(), out.c_str(), out.c_str());
  return 0;
}

void usage(std::FILE* to) {
  std::fprintf(to,
               "usage: volren-host COMMAND [options]\n"
               "       volren-host --version\n"
               "  render --volume SPEC [--filter foh|zoh|multipass] [--rotate X,Y,Z] [--composite over|max]\n"
               "         [--arith float32|fixed8] [--sequence ulu|nine-shear|nine-shear-quarter] [--segment L]\n"
               "         [--image out.png] [--format u8|u16|f32] [--screen N] [--dump-warped PREFIX] [--no-headlight]\n"
               "  decompose --rotate X,Y,Z [--size N] [--sequence S]\n"
               "  neighbourhood [--size N] [--step DEG] [--max DEG] [--measure-size N]\n"
               "  coefficients [--count N] [--size N]\n"
               "  filter-error [--size N] [--step DEG] [--images PREFIX] [--jitter]\n"
               "  sensitivity [--size N] [--step DEG]\n"
               "  resample --volume SPEC --rotate X,Y,Z --filter zoh|trilinear|foh --out PREFIX\n"
               "volume SPEC: phantom:cube:N[:u8|u16|f32], phantom:sphere:N, bytes:N, head, PATH.den,\n"
               "  raw:PATH:NXxNYxNZ:u8|u16le|u16be|f32le|f32be, slices:PATTERN:FIRST:COUNT, each optionally\n"
               "  followed by @pad:N or @pad:NXxNYxNZ\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    usage(stderr);
    return 2;
  }
  std::string cmd = argv[1];
  if (cmd == "-h" || cmd == "--help" || cmd == "help") {
    usage(stdout);
    return 0;
  }
  if (cmd == "--version") {
    std::fputs(mpsim::version_line("volren-host").c_str(), stdout);
    return 0;
  }
  try {
    Args a = parse_args(argc, argv, 2);
    if (cmd == "render") return cmd_render(a);
    if (cmd == "decompose") return cmd_decompose(a);
    if (cmd == "neighbourhood") return cmd_neighbourhood(a);
    if (cmd == "coefficients") return cmd_coefficients(a);
    if (cmd == "filter-error") return cmd_filter_error(a);
    if (cmd == "sensitivity") return cmd_sensitivity(a);
    if (cmd == "resample") return cmd_resample(a);
    throw UsageError("unknown command '" + cmd + "'");
  } catch (const UsageError& e) {
    std::fprintf(stderr, "volren-host: %s\n", e.what());
    usage(stderr);
    return 2;
  } catch (const VolumeError& e) {
    std::fprintf(stderr, "volren-host: error: %s\n", e.what());
    return 1;
  } catch (const ImageError& e) {
    std::fprintf(stderr, "volren-host: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "volren-host: error: %s\n", e.what());
    return 1;
  }
}
