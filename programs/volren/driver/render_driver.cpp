#include "programs/volren/driver/render_driver.h"

#include "isa/files.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "isa/diagnostics.h"
#include "isa/mplc/mplc.h"
#include "sim/host/compile_for.h"
#include "programs/volren/frontend/image_io.h"
#include "programs/volren/frontend/view.h"
#include "programs/volren/frontend/volume.h"

#ifndef MPSIM_DEFAULT_PROGRAMS_DIR
#define MPSIM_DEFAULT_PROGRAMS_DIR "programs"
#endif

namespace mpsim::volren {

namespace {

constexpr int kMaxSteps = 16;       // room in the program for the permutation's steps
constexpr size_t kMemoryRowsInRefusal = 8;  // the largest arrays a "does not fit" names
constexpr int kRampPoints = 4;      // points per transfer-function ramp the program holds
constexpr int kDensityRamp = 0, kGradientRamp = 4;  // where each ramp starts in ramp_x/ramp_y

uint32_t f32_bits(float f) { uint32_t u; std::memcpy(&u, &f, 4); return u; }
float bits_f32(uint32_t u) { float f; std::memcpy(&f, &u, 4); return f; }

// Multipass: the box every intermediate grid fits in, and each PE's part of it.
struct MultipassBox {
  Box3 box{{0, 0, 0}, {1, 1, 1}};
  int bj = 1, bi = 1, bk = 1;
  // Each PE's part of the box under a layout.
  MultipassBox split_over(const Layout& L) const {
    MultipassBox mb = *this;
    mb.bj = (box.size[0] + L.px - 1) / L.px;
    mb.bi = (box.size[1] + L.py - 1) / L.py;
    mb.bk = (box.size[2] + L.pz - 1) / L.pz;
    return mb;
  }
};

// The configuration line that replaces render.mpl's first line (one line: source positions
// below it stay those of the file).
std::string configuration(const ViewSpec& spec, const Layout& L, const RenderRequest& req, SampleType data,
                          const MultipassBox& mb, const EdgeRing& ring = {}) {
  std::ostringstream o;
  auto c = [&](const char* name, long v) { o << "const int " << name << " = " << v << "; "; };
  c("NX", spec.volume_dims[0]); c("NY", spec.volume_dims[1]); c("NZ", spec.volume_dims[2]);
  c("SX", spec.screen_dims[0]); c("SY", spec.screen_dims[1]); c("SZ", spec.screen_dims[2]);
  c("PX", L.px); c("PY", L.py); c("PZ", L.pz);
  c("J", L.j); c("I", L.i); c("K", L.k);
  c("OVL", L.ovl); c("OVH", L.ovh); c("MAXSTEPS", kMaxSteps);
  c("RX", ring.width[0]); c("RY", ring.width[1]); c("RZ", ring.width[2]);
  c("FIXED8", req.arithmetic == Arithmetic::Fixed8);
  c("FILTER", req.filter == Filter::Zoh ? 1 : req.filter == Filter::Multipass ? 2 : 0);
  c("BX0", mb.box.lo[0]); c("BY0", mb.box.lo[1]); c("BZ0", mb.box.lo[2]);
  c("BXN", mb.box.size[0]); c("BYN", mb.box.size[1]); c("BZN", mb.box.size[2]);
  c("BJ", mb.bj); c("BI", mb.bi); c("BK", mb.bk);
  c("COMPOSITE", req.compositing == Compositing::Maximum ? 1 : 0);
  c("PPS_IN_FRAME", req.pps_in_frame);
  c("PPS_ON_HOST", req.pps == RenderRequest::PpsSource::Golden);
  int rays = 1;
  while (rays < L.j * L.i) rays *= 2;
  c("RAYS", rays);
  c("DENS16", data == SampleType::U8 ? 0 : 1);
  c("LOCAL_FOH", req.local_fast_path != RenderRequest::LocalFastPath::None);
  c("LOCAL_ZOH", req.local_fast_path == RenderRequest::LocalFastPath::Both);
  c("WARP_DATA", req.warp_data);
  return o.str();
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw UserError(path + ": error: cannot open the renderer's source");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

isa::Program compile_renderer(const MachineModel& m, const std::string& config, bool optimised) {
  std::string path = renderer_source_path();
  std::string text = read_text(path);
  size_t eol = text.find('\n');
  if (eol == std::string::npos || text.compare(0, 16, "// CONFIGURATION") != 0)
    throw UserError(path + ":1:1: error: the renderer's first line must be the configuration placeholder");
  text = config + text.substr(eol);
  mplc::CompileOptions opt = compile_options_for(m, optimised ? 2 : 0);
  // No limit here: render_on_machine checks the fit itself, and says what would fit.
  opt.pe_memory_bytes = UINT32_MAX;
  Diagnostics diags;
  isa::Program prog = mplc::compile_program(SourceFile(path, text), opt, diags);
  if (diags.has_errors()) throw UserError(diags.format());
  return prog;
}

// Access to the program's data by its names.
class Loader {
 public:
  Loader(Session& s) : s_(s) {}
  uint32_t acu(const std::string& name) const { return s_.data_address(name, isa::Section::Data); }
  uint32_t pe(const std::string& name) const { return s_.data_address(name, isa::Section::PData); }
  void put_u32(const std::string& name, size_t index, uint32_t v) {
    uint32_t a = acu(name) + uint32_t(4 * index);
    std::memcpy(s_.acu_memory().data() + a, &v, 4);
  }
  void put_i32(const std::string& name, size_t index, int32_t v) { put_u32(name, index, uint32_t(v)); }
  void put_f32(const std::string& name, size_t index, float v) { put_u32(name, index, f32_bits(v)); }
  int32_t get_i32(const std::string& name) const {
    int32_t v;
    std::memcpy(&v, s_.acu_memory().data() + acu(name), 4);
    return v;
  }
  double get_f64(const std::string& name) const {
    double v;
    std::memcpy(&v, s_.acu_memory().data() + acu(name), 8);
    return v;
  }
  // Word w of a plural variable on every PE.
  uint32_t* words(const std::string& name, uint32_t w) { return s_.pe().mem_words(pe(name) / 4 + w); }

 private:
  Session& s_;
};

// The passes a fixed-sequence program runs: Paeth's nine shears, or the conditioned U L U's
// six (five rounded, one exact) after its exact cube rotation.
int full_shear_passes(ShearSequence s) { return s == ShearSequence::NineShear || s == ShearSequence::NineShearQuarterTurns ? 9 : 6; }

// The step list with identity shears (zero coefficients and offset: p[axis] += floor(0 + 1/2) =
// 0, exactly) appended until it has the sequence's full number of passes.
std::vector<QuantisedStep> padded_steps(const LatticePermutation& perm, ShearSequence seq, bool fixed) {
  std::vector<QuantisedStep> steps = perm.steps();
  if (!fixed) return steps;
  int shears = 0;
  for (const auto& s : steps) shears += s.kind == LatticeStep::Kind::Shear;
  for (int k = shears; k < full_shear_passes(seq); ++k) {
    QuantisedStep id;
    id.kind = LatticeStep::Kind::Shear;
    id.axis = k % 3;
    id.other_axes = {id.axis == 0 ? 1 : 0, id.axis == 2 ? 1 : 2};
    steps.push_back(id);
  }
  return steps;
}

// A sample of `bytes` (1, 2 or 4) at byte address addr into its lanes of the PE memory word
// that holds it (PE memory's word-interleaved layout).
inline void put_lanes(uint32_t& word, uint32_t addr, uint32_t bytes, uint32_t sample) {
  if (bytes == 4) { word = sample; return; }
  const uint32_t shift = (addr % 4) * 8, mask = (bytes == 1 ? 0xffu : 0xffffu) << shift;
  word = (word & ~mask) | ((sample << shift) & mask);
}

void load_inputs(Loader& ld, Session& s, const Layout& L, const Volume& v, bool with_density, const ViewTransform& view,
                 const std::vector<QuantisedStep>& steps, const RenderOptions& opt, const Shading& shading) {
  PeArrayCore& pe = s.pe();
  const uint32_t n = pe.npe();
  // Which subcube each PE holds: the inverse of the mapping.
  std::vector<int> sub_s(n, -1), sub_r(n, -1), sub_t(n, -1);
  for (int t = 0; t < L.pz; ++t)
    for (int r = 0; r < L.py; ++r)
      for (int q = 0; q < L.px; ++q) {
        uint32_t p = L.iproc(q, r, t);
        sub_s[p] = q; sub_r[p] = r; sub_t[p] = t;
      }
  uint32_t* ms = ld.words("my_s", 0);
  uint32_t* mr = ld.words("my_r", 0);
  uint32_t* mt = ld.words("my_t", 0);
  for (uint32_t p = 0; p < n; ++p) { ms[p] = uint32_t(sub_s[p]); mr[p] = uint32_t(sub_r[p]); mt[p] = uint32_t(sub_t[p]); }
  auto table = [&](const char* name, const std::vector<uint32_t>& values) {
    for (size_t k = 0; k < values.size(); ++k) {
      uint32_t* w = ld.words(name, uint32_t(k));
      for (uint32_t p = 0; p < n; ++p) w[p] = values[k];
    }
  };
  table("map_s", L.map_s);
  table("map_r", L.map_r);
  table("map_t", L.map_t);

  // Density: the extended box plus one voxel each side, 0 outside the volume, in the data's
  // own width (bytes or 16-bit words), packed as PE memory holds them.
  const int ex = L.ext(L.j), ey = L.ext(L.i), ez = L.ext(L.k);
  const int dx = ex + 2, dy = ey + 2, dz = ez + 2;
  const bool wide = v.type != SampleType::U8;
  const uint32_t bytes = wide ? 2 : 1;
  const uint32_t base = ld.pe(wide ? "dens16" : "dens8");
  // Only PPS reads the density: when the front end loads the shading, it stays unwritten.
  for (int z = 0; with_density && z < dz; ++z)
    for (int y = 0; y < dy; ++y)
      for (int x = 0; x < dx; ++x) {
        const uint32_t addr = base + uint32_t((z * dy + y) * dx + x) * bytes;
        uint32_t* w = s.pe().mem_words(addr / 4);
        for (uint32_t p = 0; p < n; ++p) {
          int gx = sub_s[p] * L.j - L.ovl - 1 + x, gy = sub_r[p] * L.i - L.ovl - 1 + y, gz = sub_t[p] * L.k - L.ovl - 1 + z;
          uint32_t sample = uint32_t(v.at_or_zero(gx, gy, gz));
          put_lanes(w[p], addr, bytes, sample);
        }
      }

  // The permutation's steps, as the golden model applies them (plus identity passes).
  if (steps.size() > size_t(kMaxSteps))
    throw UserError("the permutation has " + std::to_string(steps.size()) + " steps; the renderer holds " + std::to_string(kMaxSteps));
  ld.put_i32("nsteps", 0, int32_t(steps.size()));
  for (size_t k = 0; k < steps.size(); ++k) {
    const QuantisedStep& st = steps[k];
    bool is_perm = st.kind == LatticeStep::Kind::Permute;
    ld.put_i32("st_perm", k, is_perm);
    ld.put_i32("st_axis", k, st.axis);
    ld.put_i32("st_u", k, st.other_axes[0]);
    ld.put_i32("st_v", k, st.other_axes[1]);
    ld.put_f32("st_cu", k, st.coef_f32[0]);
    ld.put_f32("st_cv", k, st.coef_f32[1]);
    ld.put_f32("st_off", k, st.offset_f32);
    ld.put_i32("st_qu", k, st.coef_q16[0]);
    ld.put_i32("st_qv", k, st.coef_q16[1]);
    ld.put_i32("st_qoff", k, st.offset_q16);
    for (int a = 0; a < 3; ++a) {
      ld.put_i32("st_src", 3 * k + a, st.perm.source[a]);
      ld.put_i32("st_sign", 3 * k + a, st.perm.sign[a]);
      ld.put_i32("st_tr", 3 * k + a, st.translation[a]);
    }
  }
  // T^-1 in both arithmetics.
  const auto& mf = view.inverse_f32();
  const auto& mq = view.inverse_q15();
  for (int a = 0; a < 3; ++a)
    for (int j = 0; j < 3; ++j) { ld.put_f32("minv", 3 * a + j, mf[a][j]); ld.put_i32("m15", 3 * a + j, mq[a][j]); }
  for (int a = 0; a < 3; ++a) {
    ld.put_f32("cen", a, view.screen_centre_f32()[a]);
    ld.put_f32("rc", a, view.rotation_centre_f32()[a]);
    ld.put_i32("c2", a, view.screen_centre_twice()[a]);
    ld.put_i32("r16", a, view.rotation_centre_q16()[a]);
  }
  // PPS: the transfer function and one light (golden.cpp's pps: light as float, the half
  // vector normalised in double, then rounded).
  auto put_ramp = [&](const Ramp& r, int base, int which) {
    if (r.points.empty() || r.points.size() > size_t(kRampPoints))
      throw UserError("a transfer-function ramp needs 1 to " + std::to_string(kRampPoints) + " points");
    for (size_t k = 0; k < r.points.size(); ++k) {
      ld.put_f32("ramp_x", base + k, r.points[k].first);
      ld.put_f32("ramp_y", base + k, r.points[k].second);
    }
    ld.put_i32("ramp_n", which, int32_t(r.points.size()));
  };
  put_ramp(opt.transfer.density, kDensityRamp, 0);
  put_ramp(opt.transfer.gradient, kGradientRamp, 1);
  ld.put_i32("use_gradient", 0, opt.transfer.use_gradient);
  ld.put_f32("ambient", 0, shading.ambient);
  ld.put_f32("diffuse", 0, shading.diffuse);
  ld.put_f32("specular", 0, shading.specular);
  ld.put_i32("spec_exp", 0, shading.specular_exponent);
  Vec3 h{shading.light[0] + shading.eye[0], shading.light[1] + shading.eye[1], shading.light[2] + shading.eye[2]};
  double hn = std::sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
  if (hn > 0) for (double& c : h) c /= hn;
  for (int a = 0; a < 3; ++a) {
    ld.put_f32("light", a, static_cast<float>(shading.light[a]));
    ld.put_f32("half", a, static_cast<float>(h[a]));
  }
}

// The golden model's shaded volume into every PE's extended box (obj_a, obj_i; 0 outside the
// volume), as render.mpl's pps() leaves it.
void load_shaded(Loader& ld, Session& s, const Layout& L, const ShadedVolume& sv, Arithmetic arith) {
  PeArrayCore& pe = s.pe();
  const uint32_t n = pe.npe();
  std::vector<int> sub_s(n, -1), sub_r(n, -1), sub_t(n, -1);
  for (int t = 0; t < L.pz; ++t)
    for (int r = 0; r < L.py; ++r)
      for (int q = 0; q < L.px; ++q) { uint32_t p = L.iproc(q, r, t); sub_s[p] = q; sub_r[p] = r; sub_t[p] = t; }
  const int ex = L.ext(L.j), ey = L.ext(L.i), ez = L.ext(L.k);
  const bool fixed = arith == Arithmetic::Fixed8;
  const uint32_t base_a = ld.pe(fixed ? "obj_a8" : "obj_a"), base_i = ld.pe(fixed ? "obj_i8" : "obj_i");
  const uint32_t bytes = fixed ? 1 : 4;
  // The element's words on every PE, found once per element: a look-up by name per PE and
  // element was most of a render's host time when PPS is not simulated.
  for (int z = 0; z < ez; ++z)
    for (int y = 0; y < ey; ++y)
      for (int x = 0; x < ex; ++x) {
        const uint32_t e = uint32_t((z * ey + y) * ex + x);
        const uint32_t addr_a = base_a + e * bytes, addr_i = base_i + e * bytes;
        uint32_t* wa = pe.mem_words(addr_a / 4);
        uint32_t* wi = pe.mem_words(addr_i / 4);
        for (uint32_t p = 0; p < n; ++p) {
          int gx = sub_s[p] * L.j - L.ovl + x, gy = sub_r[p] * L.i - L.ovl + y, gz = sub_t[p] * L.k - L.ovl + z;
          float a = sv.alpha.at_or_zero(gx, gy, gz), v = sv.intensity.at_or_zero(gx, gy, gz);
          put_lanes(wa[p], addr_a, bytes, fixed ? uint32_t(uint8_t(a)) : f32_bits(a));
          put_lanes(wi[p], addr_i, bytes, fixed ? uint32_t(uint8_t(v)) : f32_bits(v));
        }
      }
}

// The screen volumes and the image, read back from the PEs.
void read_results(Loader& ld, Session& s, const Layout& L, const ViewSpec& spec, Arithmetic arith,
                  Volume& warped_a, Volume& warped_i, Image& img) {
  const uint32_t n = s.pe().npe();
  const int sx = spec.screen_dims[0], sy = spec.screen_dims[1], sz = spec.screen_dims[2];
  SampleType st = arith == Arithmetic::Float32 ? SampleType::F32 : SampleType::U8;
  warped_a = Volume(spec.screen_dims, st);
  warped_i = Volume(spec.screen_dims, st);
  std::vector<int> sub_s(n), sub_r(n), sub_t(n);
  for (int t = 0; t < L.pz; ++t)
    for (int r = 0; r < L.py; ++r)
      for (int q = 0; q < L.px; ++q) { uint32_t p = L.iproc(q, r, t); sub_s[p] = q; sub_r[p] = r; sub_t[p] = t; }
  PeArrayCore& pe = s.pe();
  // The arrays' addresses once: a name lookup per sample and PE was a tenth of a frame's host time.
  const bool f32 = arith == Arithmetic::Float32;
  const uint32_t scr_a = ld.pe(f32 ? "scr_a" : "scr_a8"), scr_i = ld.pe(f32 ? "scr_i" : "scr_i8");
  for (int k = 0; k < L.k; ++k)
    for (int i = 0; i < L.i; ++i)
      for (int j = 0; j < L.j; ++j) {
        int slot = (k * L.i + i) * L.j + j;
        const uint32_t* wa = f32 ? pe.mem_words(scr_a / 4 + uint32_t(slot)) : nullptr;
        const uint32_t* wi = f32 ? pe.mem_words(scr_i / 4 + uint32_t(slot)) : nullptr;
        for (uint32_t p = 0; p < n; ++p) {
          int x = sub_s[p] * L.j + j, y = sub_r[p] * L.i + i, z = sub_t[p] * L.k + k;
          if (x >= sx || y >= sy || z >= sz) continue;
          if (f32) {
            warped_a.ref(x, y, z) = bits_f32(wa[p]);
            warped_i.ref(x, y, z) = bits_f32(wi[p]);
          } else {
            warped_a.ref(x, y, z) = float(pe.read_mem(p, scr_a + uint32_t(slot), isa::DataType::U8));
            warped_i.ref(x, y, z) = float(pe.read_mem(p, scr_i + uint32_t(slot), isa::DataType::U8));
          }
        }
      }
  img.width = sx;
  img.height = sy;
  img.arithmetic = arith;
  img.value.assign(size_t(sx) * sy, 0.0f);
  img.transparency.assign(size_t(sx) * sy, arith == Arithmetic::Float32 ? 1.0f : 32768.0f);
  std::vector<uint8_t> seen(size_t(sx) * sy, 0);
  const uint32_t* out_base = ld.words("out_base", 0);
  const uint32_t* out_count = ld.words("out_count", 0);
  const uint32_t ray_e = ld.pe(f32 ? "segE" : "qE") / 4, ray_t = ld.pe(f32 ? "segT" : "qT") / 4;
  for (uint32_t p = 0; p < n; ++p) {
    uint32_t base = out_base[p], count = out_count[p];
    for (uint32_t c = base; c < base + count; ++c) {
      if (c >= uint32_t(L.j * L.i)) continue;  // an identity ray of the padding
      int x = sub_s[p] * L.j + int(c) % L.j, y = sub_r[p] * L.i + int(c) / L.j;
      if (x >= sx || y >= sy) continue;
      size_t px = size_t(y) * sx + x;
      if (seen[px]++) throw std::logic_error("two PEs hold ray (" + std::to_string(x) + ", " + std::to_string(y) + ")");
      const uint32_t e = pe.mem_words(ray_e + c)[p], t = pe.mem_words(ray_t + c)[p];
      if (f32) {
        img.value[px] = bits_f32(e);
        img.transparency[px] = bits_f32(t);
      } else {
        img.value[px] = float(int32_t(e));
        img.transparency[px] = float(int32_t(t));
      }
    }
  }
  for (size_t px = 0; px < seen.size(); ++px)
    if (!seen[px]) throw std::logic_error("no PE holds ray " + std::to_string(px) + " after compositing");
}

// The first difference between two volumes, bit for bit ("" when equal).
std::string first_difference(const char* what, const Volume& sim, const Volume& gold) {
  for (int z = 0; z < sim.dims[2]; ++z)
    for (int y = 0; y < sim.dims[1]; ++y)
      for (int x = 0; x < sim.dims[0]; ++x) {
        float a = sim.at(x, y, z), b = gold.at(x, y, z);
        if (f32_bits(a) != f32_bits(b))
          return std::string(what) + " at (" + std::to_string(x) + ", " + std::to_string(y) + ", " + std::to_string(z) +
                 "): simulated " + std::to_string(a) + ", golden " + std::to_string(b);
      }
  return "";
}

std::string image_difference(const Image& sim, const Image& gold) {
  for (size_t k = 0; k < sim.value.size(); ++k) {
    if (f32_bits(sim.value[k]) != f32_bits(gold.value[k]) || f32_bits(sim.transparency[k]) != f32_bits(gold.transparency[k]))
      return "image ray (" + std::to_string(k % sim.width) + ", " + std::to_string(k / sim.width) + "): simulated " +
             std::to_string(sim.value[k]) + "/" + std::to_string(sim.transparency[k]) + ", golden " +
             std::to_string(gold.value[k]) + "/" + std::to_string(gold.transparency[k]);
  }
  return "";
}

// What a render holds on the host, estimated before anything large is made: the PE memory the
// program's data touches, the PE registers, and float volumes of the larger of the volume and
// screen boxes (the volume, its shading, the golden model's warps and frame, the results read
// back: at most ten at once).
uint64_t render_host_bytes(const MachineModel& m, const isa::Program& prog, const Int3& volume, const Int3& screen) {
  uint64_t box = 1;
  for (int a = 0; a < 3; ++a) box = saturating_mul(box, uint64_t(std::max({volume[a], screen[a], 1})));
  uint64_t pe = saturating_mul(m.npe(), saturating_add(prog.pe_data.size(), uint64_t(m.pe.registers) * 4 + m.pe.flags));
  return saturating_add(pe, saturating_mul(box, 10 * sizeof(float)));
}

void dump_warped(const std::string& prefix, const Volume& a, const Volume& i) {
  for (auto [name, v] : {std::pair{"alpha", &a}, std::pair{"intensity", &i}}) {
    std::string raw = prefix + "." + name + ".raw";
    try {
      save_raw(raw, *v);
    } catch (const VolumeError& e) {
      throw UserError(std::string(e.what()));
    }
    nlohmann::json j = {{"file", raw}, {"dims", {v->dims[0], v->dims[1], v->dims[2]}},
                        {"type", to_string(v->type)}, {"order", "x fastest, then y, then z (screen space; rays along +z)"},
                        {"endian", "little"}, {"meaning", std::string("warped ") + name + " before compositing"}};
    write_file_atomically(prefix + "." + name + ".json", j.dump(1) + "\n");
  }
}

}  // namespace

std::string renderer_source_path() {
  if (const char* env = std::getenv("MPSIM_PROGRAMS_DIR")) return std::string(env) + "/volren/render.mpl";
  return std::string(MPSIM_DEFAULT_PROGRAMS_DIR) + "/volren/render.mpl";
}

namespace {

// The request's volume: its size and type at once, its samples only once the machine and the
// host are known to hold it.
class RequestVolume {
 public:
  explicit RequestVolume(const RenderRequest& req) : req_(req) {
    if (req.volume_data) {
      shape_ = VolumeShape{req.volume_data->dims, req.volume_data->type};
      return;
    }
    try {
      shape_ = probe_volume_spec(req.volume);
    } catch (const VolumeError& e) {
      throw UserError(std::string(e.what()));
    }
  }
  const VolumeShape& shape() const { return shape_; }
  const Volume& samples() {
    if (loaded_) return volume_;
    loaded_ = true;
    if (req_.volume_data) {
      volume_ = *req_.volume_data;
      return volume_;
    }
    try {
      volume_ = load_volume_spec(req_.volume);
    } catch (const VolumeError& e) {
      throw UserError(std::string(e.what()));
    }
    if (volume_.dims != shape_.dims || volume_.type != shape_.type)
      throw std::logic_error("internal error: " + req_.volume + " loaded other than its probe said");
    return volume_;
  }

 private:
  const RenderRequest& req_;
  VolumeShape shape_;
  Volume volume_;
  bool loaded_ = false;
};

// The combinations of options and data the renderer does not take, the view's first.
void refuse_unsupported_view(const RenderRequest& req, const VolumeShape& shape, const ViewSpec& spec) {
  if (spec.volume_dims != shape.dims) throw UserError("mpsim render: error: the view is for another volume size");
  if (req.warp_data && req.arithmetic != Arithmetic::Float32)
    throw UserError("mpsim render: error: the data warp (filter study) is float32 only");
}
void refuse_unsupported(const RenderRequest& req, const VolumeShape& shape, const ViewTransform& view) {
  if (req.arithmetic == Arithmetic::Fixed8 && !view.fixed_supported())
    throw UserError("mpsim render: error: the fixed-point variant needs centres on half voxels; this view's are not");
  if (req.arithmetic == Arithmetic::Fixed8 && shape.type != SampleType::U8)
    throw UserError("mpsim render: error: --arith fixed8 renders 8-bit data; " + req.volume + " is " + to_string(shape.type));
  if (shape.type == SampleType::F32)  // the data warp's too: its program reads 8- or 16-bit data
    throw UserError("mpsim render: error: " + req.volume + " holds float samples; the renderer takes 8- or 16-bit data");
  if (req.filter == Filter::Multipass && req.arithmetic != Arithmetic::Float32)
    throw UserError("mpsim render: error: the multipass filter is float32 only");
  if (req.pps == RenderRequest::PpsSource::Golden && req.pps_in_frame)
    throw UserError("mpsim render: error: --pps golden leaves PPS out of the simulation; it cannot be in the frame (--pps-in-frame yes)");
}

RenderOptions options_for(const RenderRequest& req, const VolumeShape& shape) {
  RenderOptions opt;
  opt.filter = req.filter;
  opt.compositing = req.compositing;
  opt.arithmetic = req.arithmetic;
  opt.permutation = req.sequence;
  opt.transfer = TransferFunction::scaled_for(shape.type);
  opt.headlight = true;
  opt.edge_ring = req.edge_ring;
  return opt;
}

// Everything that decides the compiled program's size: the layout, its overlap, the multipass
// grid and the edge ring.
struct Fitted {
  Layout L;
  int ovl = 0, ovh = 0;
  bool measured_overlap = false;
  MultipassBox mb;
  EdgeRing ring;
  isa::Program prog;
};

// What a render needs besides the request: its machine, view and volume, and where they stand.
struct RenderSetup {
  const RenderRequest& req;
  const MachineModel& model;
  const ViewSpec& spec;
  const ViewTransform& view;
  const Decomposition& d;
  const RenderOptions& opt;
  SampleType data;
  int box[3];
};

isa::Program compile_for(const RenderSetup& rs, const Fitted& f, const Layout& L) {
  return compile_renderer(rs.model, configuration(rs.spec, L, rs.req, rs.data, f.mb, f.ring), rs.req.optimised);
}
isa::Program compile_for(const RenderSetup& rs, const Fitted& f) { return compile_for(rs, f, f.L); }

// The multipass filter's grids: the box of the golden model's (opacity and intensity share
// their support: both are 0 outside the volume, and the density ramp makes opacity 0 where
// intensity is not).
MultipassBox multipass_box(const RenderSetup& rs, const Layout& L, const Shading& shading, const Volume& volume) {
  MultipassBox mb;
  Volume probe = volume;
  if (!rs.req.warp_data) {
    ShadedVolume sv = pps(volume, rs.opt.transfer, shading, Arithmetic::Float32);
    probe = sv.intensity;  // the larger support of the two channels
  }
  warp_multipass_with_box(probe, rs.view, Arithmetic::Float32, rs.opt.multipass, &mb.box);
  return mb.split_over(L);
}

// The guaranteed overlap bounds every view of the sequence; this view's exact footprint,
// measured in the renderer's own arithmetic, may be smaller and fit. Measuring walks every
// voxel, so first see whether the least overlap it can give (1/1) would fit at all.
void try_measured_overlap(const RenderSetup& rs, Fitted& f) {
  const RenderRequest& req = rs.req;
  const Layout least = make_layout(rs.model, rs.box, req.shorter_axis, req.mapping, 1, 1);
  if (compile_for(rs, f, least).pe_data.size() > rs.model.pe.memory_bytes) return;
  Overlap exact = measure_trilinear_overlap(rs.view, rs.d, rs.opt.arithmetic);
  int mo_l = 1, mo_h = 1;
  for (int a = 0; a < 3; ++a) { mo_l = std::max(mo_l, exact.below[a]); mo_h = std::max(mo_h, exact.above[a]); }
  if (mo_l < f.ovl || mo_h < f.ovh) {
    f.measured_overlap = true;
    f.ovl = mo_l;
    f.ovh = mo_h;
    f.L = make_layout(rs.model, rs.box, req.shorter_axis, req.mapping, f.ovl, f.ovh);
    f.prog = compile_for(rs, f);
  }
}

// A program too large for the machine's PEs: the refusal, with the machines of the catalogue
// whose PEs would hold it.
[[noreturn]] void refuse_memory(const RenderSetup& rs, const Fitted& f) {
  const RenderRequest& req = rs.req;
  const MachineModel& model = rs.model;
  std::string fits;
  for (const std::string& other : catalogue_models()) {
    try {
      MachineModel m2 = load_machine_model(other);
      Layout L2 = make_layout(m2, rs.box, req.shorter_axis, ClusterMapping::Linear, f.ovl, f.ovh);
      isa::Program p2 = compile_renderer(m2, configuration(rs.spec, L2, req, rs.data, f.mb.split_over(L2)), req.optimised);
      if (p2.pe_data.size() <= m2.pe.memory_bytes) fits += std::string(fits.empty() ? "" : ", ") + other;
    } catch (const UserError&) {
    }
  }
  const Layout& L = f.L;
  throw UserError("mpsim render: error: " + req.volume + " does not fit " + model.name + ": each PE needs " +
                  std::to_string(f.prog.pe_data.size()) + " bytes (a " + std::to_string(L.j) + " x " + std::to_string(L.i) +
                  " x " + std::to_string(L.k) + " subcube, overlap " + std::to_string(f.ovl) + "/" + std::to_string(f.ovh) +
                  ") and has " + std::to_string(model.pe.memory_bytes) + (fits.empty() ? "; no machine of the catalogue holds it" : "; it fits " + fits) +
                  " (or set pe.memory_bytes)\n" + isa::describe_pe_memory(f.prog, model.pe.memory_bytes, kMemoryRowsInRefusal));
}

// The permutation warp also sends the ring of lattice points around the volume that the data's
// faces need; a measured overlap covered the volume's voxels only, so the ring needs its own.
void add_edge_ring(const RenderSetup& rs, const Volume& volume, Fitted& f) {
  const RenderRequest& req = rs.req;
  f.ring = req.warp_data ? edge_ring_for(volume, rs.d, [](float v) { return v != 0.0f; })
                         : edge_ring_for(volume, rs.d, [&](float v) { return may_be_opaque(rs.opt.transfer, v); });
  if (!f.ring.any()) return;
  if (f.measured_overlap) {
    Overlap exact = measure_trilinear_overlap(rs.view, rs.d, rs.opt.arithmetic, f.ring.width);
    for (int a = 0; a < 3; ++a) { f.ovl = std::max(f.ovl, exact.below[a]); f.ovh = std::max(f.ovh, exact.above[a]); }
    f.L = make_layout(rs.model, rs.box, req.shorter_axis, req.mapping, f.ovl, f.ovh);
  }
  f.prog = compile_for(rs, f);
  if (f.prog.pe_data.size() > rs.model.pe.memory_bytes)
    throw UserError("mpsim render: error: " + req.volume + " does not fit " + rs.model.name + " with its edge ring: each PE needs " +
                    std::to_string(f.prog.pe_data.size()) + " bytes (overlap " + std::to_string(f.ovl) + "/" + std::to_string(f.ovh) +
                    ") and has " + std::to_string(rs.model.pe.memory_bytes) + " (or --edge-ring no, or set pe.memory_bytes)\n" +
                    isa::describe_pe_memory(f.prog, rs.model.pe.memory_bytes, kMemoryRowsInRefusal));
}

// The run's results against the golden model's: the data warp against its warps of the data,
// a render against its frame (warped channels, image, and the permutation's sent and dropped).
void check_golden(const RenderRequest& req, const Volume& volume, const ViewSpec& spec, const ViewTransform& view,
                  const LatticePermutation& perm, const RenderOptions& opt, RenderOutcome& out) {
  const Volume& wa = out.warped_alpha;
  const Volume& wi = out.warped_intensity;
  if (req.warp_data) {
    Volume gold = req.filter == Filter::Zoh ? warp_zoh(volume, view, Arithmetic::Float32)
                  : req.filter == Filter::Multipass ? warp_multipass(volume, view, Arithmetic::Float32, opt.multipass)
                                                    : warp_foh(volume, view, perm, Arithmetic::Float32, nullptr, out.ring);
    out.golden_difference = first_difference("warped data", wa, gold);
  } else {
    Frame g = render(volume, spec, opt);
    out.golden_difference = first_difference("warped opacity", wa, g.warped_alpha);
    if (out.golden_difference.empty()) out.golden_difference = first_difference("warped intensity", wi, g.warped_intensity);
    if (out.golden_difference.empty()) out.golden_difference = image_difference(out.image, g.image);
    if (out.golden_difference.empty() && req.filter == Filter::Foh && (out.sent != g.stats.sent || out.dropped != g.stats.dropped))
      out.golden_difference = "sent/dropped " + std::to_string(out.sent) + "/" + std::to_string(out.dropped) + " against the golden model's " +
                              std::to_string(g.stats.sent) + "/" + std::to_string(g.stats.dropped);
  }
  out.golden_checked = true;
  out.golden_equal = out.golden_difference.empty();
}

// The stats' "render" section: what was rendered, how, and what came of it.
nlohmann::json render_section(const RenderRequest& req, const RenderOutcome& out, const Volume& volume, const ViewSpec& spec) {
  const Layout& L = out.layout;
  const EdgeRing& ring = out.ring;
  return {
      {"volume", req.volume},
      {"size", {volume.dims[0], volume.dims[1], volume.dims[2]}},
      {"screen", {spec.screen_dims[0], spec.screen_dims[1], spec.screen_dims[2]}},
      {"filter", to_string(req.filter)},
      {"rotation", {req.rotation.x, req.rotation.y, req.rotation.z}},
      {"composite", to_string(req.compositing)},
      {"arithmetic", to_string(req.arithmetic)},
      {"sequence", to_string(req.sequence)},
      {"mapping", to_string(req.mapping)},
      {"mapping_detail", L.mapping_detail},
      {"build", req.optimised ? "optimised" : "general"},
      {"pps_in_frame", req.pps_in_frame},
      {"pps", req.pps == RenderRequest::PpsSource::Golden ? "golden" : "machine"},
      {"fixed_passes", req.fixed_passes},
      {"warp_data", req.warp_data},
      {"local_fast_path", req.local_fast_path == RenderRequest::LocalFastPath::None ? "no" : req.local_fast_path == RenderRequest::LocalFastPath::Foh ? "foh" : "yes"},
      {"layout", {{"processors", {L.px, L.py, L.pz}}, {"subcube", {L.j, L.i, L.k}}, {"overlap", {L.ovl, L.ovh}}}},
      {"frame_phases", req.pps_in_frame ? nlohmann::json::array({"PPS", "VWS", "CS"}) : nlohmann::json::array({"VWS", "CS"})},
      {"warp_phases", nlohmann::json::array({"VWS"})},
      {"frame_seconds", out.frame_seconds},
      {"warp_seconds", out.warp_seconds},
      {"pps_seconds", out.pps_seconds},
      {"sent", out.sent},
      {"dropped", out.dropped},
      {"edge_ring", {ring.width[0], ring.width[1], ring.width[2]}},
      {"golden", out.golden_checked ? (out.golden_equal ? "equal" : "DIFFERENT: " + out.golden_difference) : "not checked"},
      {"image", req.image_path},
  };
}

void write_render_image(const RenderRequest& req, const Image& image) {
  StagedOutput file(req.image_path);
  try {
    write_image(file.temporary(), image, req.image_format);
  } catch (const UserError&) {
    throw;
  } catch (const std::exception& e) {
    throw UserError(req.image_path + ": error: " + file.in_terms_of_target(e.what()));
  }
  file.commit();
}

}  // namespace

RenderOutcome render_on_machine(const RenderRequest& req) {
  MachineModel model = load_machine_model(req.machine, req.sets);
  RequestVolume source(req);
  const VolumeShape& shape = source.shape();
  ViewSpec spec = req.view ? *req.view : default_view(shape.dims, req.rotation);
  refuse_unsupported_view(req, shape, spec);
  ViewTransform view(spec);
  refuse_unsupported(req, shape, view);
  RenderOptions opt = options_for(req, shape);
  Shading shading = Shading::headlight(view);
  Decomposition d = decompose_view(view, opt.permutation);
  LatticePermutation perm(d, shift_arithmetic(opt.arithmetic));
  RenderSetup rs{req, model, spec, view, d, opt, shape.type, {}};
  for (int a = 0; a < 3; ++a) rs.box[a] = std::max(spec.volume_dims[a], spec.screen_dims[a]);

  Fitted f;
  // Only the permutation warp resamples from local memory; the zero order hold and multipass
  // fetch every voxel from the PE that owns it, so they hold no overlap.
  if (req.filter == Filter::Foh) {
    Overlap ov = trilinear_overlap(d);  // guaranteed for every view of the sequence
    f.ovl = std::max({ov.below[0], ov.below[1], ov.below[2]});
    f.ovh = std::max({ov.above[0], ov.above[1], ov.above[2]});
  }
  f.L = make_layout(model, rs.box, req.shorter_axis, req.mapping, f.ovl, f.ovh);
  opt.segment_length = f.L.k;
  std::vector<QuantisedStep> steps = padded_steps(perm, opt.permutation, req.fixed_passes);
  if (req.filter == Filter::Multipass) {
    steps = multipass_steps(view, Arithmetic::Float32, opt.multipass);
    f.mb = multipass_box(rs, f.L, shading, source.samples());  // the multipass grids need the samples to size them
  }
  f.prog = compile_for(rs, f);
  if (f.prog.pe_data.size() > model.pe.memory_bytes && req.filter == Filter::Foh) try_measured_overlap(rs, f);
  if (f.prog.pe_data.size() > model.pe.memory_bytes) refuse_memory(rs, f);
  check_host_memory(render_host_bytes(model, f.prog, shape.dims, spec.screen_dims), "rendering " + req.volume + " on " + model.name);
  const Volume& volume = source.samples();
  if (req.filter == Filter::Foh && req.edge_ring) add_edge_ring(rs, volume, f);

  RenderOutcome out;
  out.memory_listing = req.explain_memory ? isa::describe_pe_memory(f.prog, model.pe.memory_bytes) : "";
  Session session(model, f.prog, req.run);
  Loader ld(session);
  load_inputs(ld, session, f.L, volume, req.pps == RenderRequest::PpsSource::Machine, view, steps, opt, shading);
  if (req.pps == RenderRequest::PpsSource::Golden) {
    ShadedVolume sv;
    if (req.warp_data) {
      sv.alpha = volume;  // the data warp: opacity is the sample, intensity 0 (render.mpl's pps)
      sv.intensity = Volume(volume.dims, volume.type);
    } else {
      sv = pps(volume, opt.transfer, shading, opt.arithmetic);
    }
    load_shaded(ld, session, f.L, sv, opt.arithmetic);
  }
  session.run();

  out.layout = f.L;
  out.frame_seconds = ld.get_f64("t_frame");
  out.warp_seconds = ld.get_f64("t_warp");
  out.pps_seconds = ld.get_f64("t_pps");
  out.sent = ld.get_i32("sent");
  out.dropped = ld.get_i32("dropped");
  out.ring = f.ring;
  read_results(ld, session, f.L, spec, req.arithmetic, out.warped_alpha, out.warped_intensity, out.image);
  if (!req.dump_warped.empty()) dump_warped(req.dump_warped, out.warped_alpha, out.warped_intensity);
  if (!req.image_path.empty()) write_render_image(req, out.image);
  if (req.check_golden) check_golden(req, volume, spec, view, perm, opt, out);

  out.stats = session.stats().to_json(model, renderer_source_path(), to_string(req.run.fidelity));
  out.model_toml = model.to_toml();
  if (req.run.profile) {
    const uint64_t cycles = session.stats().total_cycles;
    out.profile = profile_to_json(session.program(), session.profile(), renderer_source_path(), model.name, cycles, model.cycle_seconds());
    out.profile_summary = format_profile_summary(session.program(), session.profile(), cycles);
  }
  out.stats["render"] = render_section(req, out, volume, spec);
  return out;
}

}  // namespace mpsim::volren
