// volpack-compare: the golden model's image of a volume against VolPack's (Lacroute's
// shear-warp renderer, the paper's reference [17], Debian's libvolpack1-dev), as PSNR and mean
// absolute difference of the 8-bit images.
//
//   volpack-compare image --volume SPEC [--rotate X,Y,Z] [--filter foh|zoh] [--sequence S]
//                         [--out PREFIX] [--min-psnr DB] [--max-mean-diff LEVELS]
//                         [--volpack-extra-rotate X,Y,Z]
//   volpack-compare conventions
//
// What is matched, and how (FRONTEND.md "VolPack comparison"):
// - Classification and shading: VolPack is given the golden model's PPS output itself, opacity
//   and shaded intensity per voxel quantised to 8 bits, as two voxel fields; opacity through an
//   identity classifier table, intensity through a one-material lookup shader whose table maps
//   the 8-bit field back to [0, 1]. The comparison therefore measures resampling and
//   compositing, not two different gradient and normal encodings.
// - View: VolPack's overall matrix is viewport * projection * view * model * prematrix
//   (vp_view.c); the model matrix is set to viewport^-1 * T * prematrix^-1 so that the overall
//   matrix is exactly the golden model's T (object voxel -> screen sample, one voxel per pixel).
// - What differs, by design of the two algorithms: VolPack samples each object slice once
//   (bilinear in the slice, then a 2-D bilinear warp of the intermediate image) and corrects
//   opacity for the slice spacing along the ray, 1 - (1 - a)^sqrt(1 + si^2 + sj^2); the golden
//   model samples the screen lattice at unit spacing (trilinear or nearest). Both estimate the
//   same ray integral, so the images agree closely but not bit for bit.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <volpack.h>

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

// The voxel VolPack reads: shade fields come first, and a lookup shader's index field must be
// 2 bytes wide (VolPack's rules, vp_check.c); its range is still 0..255.
struct VpVoxel {
  uint16_t intensity;  // field 0: shade (lookup shader index)
  uint8_t opacity;     // field 1: classification
  uint8_t unused;
};
constexpr int kIntensityField = 0;
constexpr int kOpacityField = 1;
constexpr int kFieldMax = 255;

// Pixel conventions of VolPack's 2-D warp, measured by `volpack-compare conventions` (a single
// opaque voxel at a known position, identity view) and checked by the CTest of the same name:
// an overall matrix that puts a voxel at image coordinate (u, v) lights pixel (u, v) itself.
// The golden model's sample p' is pixel p', so no offset is needed; the constant is kept so that
// the test names what it checks.
constexpr double kPixelOffset = 0.0;

void check(vpContext* vpc, vpResult r, const char* what) {
  if (r != VP_OK) throw std::runtime_error(std::string("VolPack: ") + what + ": " + vpGetErrorString(vpGetError(vpc)));
}

struct Context {
  vpContext* vpc = vpCreateContext();
  ~Context() { vpDestroyContext(vpc); }
};

using Mat4 = std::array<std::array<double, 4>, 4>;

Mat4 mul(const Mat4& a, const Mat4& b) {
  Mat4 r{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) r[i][j] += a[i][k] * b[k][j];
  return r;
}

Mat4 identity4() {
  Mat4 m{};
  for (int i = 0; i < 4; ++i) m[i][i] = 1;
  return m;
}

// VolPack's matrices (vp_view.c VPComputeViewTransform), inverted by hand (both are diagonal
// plus translation).
Mat4 prematrix_inverse(const Int3& dims) {
  const int maxdim = std::max({dims[0], dims[1], dims[2]});
  Mat4 m = identity4();
  for (int a = 0; a < 3; ++a) {
    m[a][a] = maxdim;
    m[a][3] = 0.5 * dims[a];  // prematrix: u = (x - len/2) / maxdim
  }
  return m;
}
Mat4 viewport_inverse(int width, int height) {
  Mat4 m = identity4();  // viewport: x = W/2 (u + 1), y = H/2 (v + 1), z = 1/2 - w/2
  m[0][0] = 2.0 / width;
  m[0][3] = -1.0;
  m[1][1] = 2.0 / height;
  m[1][3] = -1.0;
  m[2][2] = -2.0;
  m[2][3] = 1.0;
  return m;
}

// The overall map VolPack must apply: screen = T(object), with depth 1 - z'/depth, because VolPack
// composites from larger image z towards smaller (the golden model's front is z' = 0; the
// conventions test's two-voxel case checks which one hides the other).
Mat4 target_matrix(const Affine& forward, const Int3& screen) {
  Mat4 t = identity4();
  for (int i = 0; i < 3; ++i) {
    const double scale = i == 2 ? -1.0 / screen[2] : 1.0;
    for (int j = 0; j < 3; ++j) t[i][j] = forward.linear[i][j] * scale;
    t[i][3] = (forward.translation[i] + (i < 2 ? kPixelOffset : 0.0)) * scale + (i == 2 ? 1.0 : 0.0);
  }
  return t;
}

// Renders opacity/intensity volumes (values in [0, 1], x fastest) with VolPack under `forward`.
std::vector<uint8_t> volpack_render(const Volume& alpha, const Volume& intensity, const Affine& forward,
                                    const Int3& screen) {
  const Int3 n = alpha.dims;
  Context ctx;
  vpContext* vpc = ctx.vpc;
  check(vpc, vpSetVolumeSize(vpc, n[0], n[1], n[2]), "vpSetVolumeSize");
  check(vpc, vpSetVoxelSize(vpc, sizeof(VpVoxel), 2, 1, 1), "vpSetVoxelSize");
  check(vpc, vpSetVoxelField(vpc, kIntensityField, 2, offsetof(VpVoxel, intensity), kFieldMax), "vpSetVoxelField");
  check(vpc, vpSetVoxelField(vpc, kOpacityField, 1, offsetof(VpVoxel, opacity), kFieldMax), "vpSetVoxelField");
  std::vector<VpVoxel> voxels(alpha.size());
  auto to_byte = [](float v) {
    return static_cast<uint8_t>(std::floor(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f));
  };
  for (size_t i = 0; i < voxels.size(); ++i) voxels[i] = VpVoxel{to_byte(intensity.values[i]), to_byte(alpha.values[i]), 0};
  const int xs = sizeof(VpVoxel), ys = xs * n[0], zs = ys * n[1];
  check(vpc, vpSetRawVoxels(vpc, voxels.data(), static_cast<int>(voxels.size() * sizeof(VpVoxel)), xs, ys, zs),
        "vpSetRawVoxels");

  std::array<float, kFieldMax + 1> identity_table;
  for (int i = 0; i <= kFieldMax; ++i) identity_table[i] = static_cast<float>(i) / kFieldMax;
  std::array<float, kFieldMax + 1> opacity_table = identity_table;
  check(vpc, vpSetClassifierTable(vpc, 0, kOpacityField, opacity_table.data(), sizeof(opacity_table)),
        "vpSetClassifierTable");
  // Skip only voxels of opacity 0 (half of the first 8-bit level), and never end a ray early.
  check(vpc, vpSetd(vpc, VP_MIN_VOXEL_OPACITY, 0.5 / kFieldMax), "vpSetd(VP_MIN_VOXEL_OPACITY)");
  check(vpc, vpSetd(vpc, VP_MAX_RAY_OPACITY, 1.0), "vpSetd(VP_MAX_RAY_OPACITY)");
  // Shade colours are in pixel units (an opaque voxel of colour 255 gives pixel 255).
  std::array<float, kFieldMax + 1> shade_table;
  for (int i = 0; i <= kFieldMax; ++i) shade_table[i] = static_cast<float>(i);
  check(vpc, vpSetLookupShader(vpc, 1, 1, kIntensityField, shade_table.data(), sizeof(shade_table), 0, nullptr, 0),
        "vpSetLookupShader");
  check(vpc, vpClassifyVolume(vpc), "vpClassifyVolume");

  const Mat4 target = target_matrix(forward, screen);
  const Mat4 model = mul(viewport_inverse(screen[0], screen[1]), mul(target, prematrix_inverse(n)));
  vpMatrix4 m;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) m[i][j] = model[i][j];
  // VolPack's default projection is a window of +-0.5 (a scale of 2), not the identity: clear the
  // view and projection so that the model matrix alone carries the map.
  for (int which : {VP_VIEW, VP_PROJECT}) {
    check(vpc, vpCurrentMatrix(vpc, which), "vpCurrentMatrix");
    check(vpc, vpIdentityMatrix(vpc), "vpIdentityMatrix");
  }
  check(vpc, vpCurrentMatrix(vpc, VP_MODEL), "vpCurrentMatrix");
  check(vpc, vpSetMatrix(vpc, m), "vpSetMatrix");

  std::vector<uint8_t> image(size_t(screen[0]) * screen[1], 0);
  check(vpc, vpSetImage(vpc, image.data(), screen[0], screen[1], screen[0], VP_LUMINANCE), "vpSetImage");
  check(vpc, vpRenderClassifiedVolume(vpc), "vpRenderClassifiedVolume");
  return image;
}

struct Difference {
  double psnr_db = 0;      // 20 log10(255 / rms)
  double mean_abs = 0;     // mean |a - b| in 8-bit levels over all pixels
  int max_abs = 0;
  double mean_abs_lit = 0;  // over pixels where either image is nonzero
  size_t lit = 0;
};

Difference compare(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b) {
  Difference d;
  double se = 0, sum = 0, sum_lit = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    const int e = std::abs(int(a[i]) - int(b[i]));
    se += double(e) * e;
    sum += e;
    d.max_abs = std::max(d.max_abs, e);
    if (a[i] || b[i]) {
      ++d.lit;
      sum_lit += e;
    }
  }
  const double mse = se / a.size();
  d.psnr_db = mse > 0 ? 20.0 * std::log10(255.0 / std::sqrt(mse)) : INFINITY;
  d.mean_abs = sum / a.size();
  d.mean_abs_lit = d.lit ? sum_lit / d.lit : 0;
  return d;
}

EulerDegrees parse_rotation(const std::string& flag, const std::string& text) {
  double v[3];
  std::stringstream ss(text);
  std::string item;
  int n = 0;
  while (std::getline(ss, item, ',')) {
    if (n >= 3) throw UsageError("--" + flag + ": expected X,Y,Z degrees, got '" + text + "'");
    try {
      size_t used = 0;
      v[n] = std::stod(item, &used);
      if (used != item.size()) throw 0;
    } catch (...) {
      throw UsageError("--" + flag + ": not a number: '" + item + "'");
    }
    ++n;
  }
  if (n != 3) throw UsageError("--" + flag + ": expected X,Y,Z degrees, got '" + text + "'");
  EulerDegrees e;
  e.x = v[0];
  e.y = v[1];
  e.z = v[2];
  return e;
}

double parse_number(const std::string& flag, const std::string& text) {
  try {
    size_t used = 0;
    double r = std::stod(text, &used);
    if (used != text.size()) throw 0;
    return r;
  } catch (...) {
    throw UsageError("--" + flag + ": not a number: '" + text + "'");
  }
}

std::vector<uint8_t> to_image_u8(const Image& img) { return img.to_u8(); }

void write_gray(const std::string& path, const std::vector<uint8_t>& pixels, int w, int h) {
  Image img;
  img.width = w;
  img.height = h;
  img.arithmetic = Arithmetic::Float32;
  img.value.resize(pixels.size());
  img.transparency.assign(pixels.size(), 1.0f);
  for (size_t i = 0; i < pixels.size(); ++i) img.value[i] = pixels[i] / 255.0f;
  write_image(path, img, PixelFormat::U8);
}

int cmd_image(std::map<std::string, std::string>& args) {
  auto take = [&](const std::string& k, const std::string& def) {
    auto it = args.find(k);
    std::string v = it == args.end() ? def : it->second;
    if (it != args.end()) args.erase(it);
    return v;
  };
  const std::string spec = take("volume", "");
  if (spec.empty()) throw UsageError("image needs --volume");
  const EulerDegrees e = parse_rotation("rotate", take("rotate", "0,0,0"));
  RenderOptions o;
  if (!parse_filter(take("filter", "foh"), &o.filter) || o.filter == Filter::Multipass)
    throw UsageError("--filter: foh or zoh");
  if (!parse_shear_sequence(take("sequence", "ulu"), &o.permutation))
    throw UsageError("--sequence: ulu, nine-shear, nine-shear-quarter or ulu-paper");
  const std::string out = take("out", "");
  const double min_psnr = parse_number("min-psnr", take("min-psnr", "0"));
  const double max_mean = parse_number("max-mean-diff", take("max-mean-diff", "255"));
  // A deliberate error for the test that the comparison can fail: VolPack alone renders the
  // volume turned further by this rotation.
  const EulerDegrees extra = parse_rotation("volpack-extra-rotate", take("volpack-extra-rotate", "0,0,0"));
  if (!args.empty()) throw UsageError("unknown option --" + args.begin()->first);

  Volume v = load_volume_spec(spec);
  o.transfer = TransferFunction::scaled_for(v.type);
  o.compositing = Compositing::Over;
  o.arithmetic = Arithmetic::Float32;
  const ViewSpec vs = default_view(v.dims, e);
  const Frame golden = render(v, vs, o);
  const std::vector<uint8_t> ours = to_image_u8(golden.image);

  ViewSpec vp_spec = vs;
  if (extra.x != 0 || extra.y != 0 || extra.z != 0) {
    vp_spec.use_matrix = true;
    vp_spec.matrix = multiply(rotation_matrix(extra), ViewTransform(vs).rotation());
  }
  const ViewTransform vp_view(vp_spec);
  const std::vector<uint8_t> theirs =
      volpack_render(golden.shaded.alpha, golden.shaded.intensity, vp_view.forward(), vs.screen_dims);
  const Difference d = compare(ours, theirs);

  std::printf("volume %s %dx%dx%d, rotate %g,%g,%g, filter %s, image %dx%d\n", spec.c_str(), v.dims[0], v.dims[1],
              v.dims[2], e.x, e.y, e.z, to_string(o.filter), vs.screen_dims[0], vs.screen_dims[1]);
  std::printf("golden vs VolPack: PSNR %.2f dB, mean |diff| %.3f levels (%.3f over %zu lit pixels), max %d\n",
              d.psnr_db, d.mean_abs, d.mean_abs_lit, d.lit, d.max_abs);
  if (!out.empty()) {
    write_gray(out + "_golden.png", ours, vs.screen_dims[0], vs.screen_dims[1]);
    write_gray(out + "_volpack.png", theirs, vs.screen_dims[0], vs.screen_dims[1]);
    std::vector<uint8_t> diff(ours.size());
    for (size_t i = 0; i < ours.size(); ++i) diff[i] = uint8_t(std::min(255, 4 * std::abs(int(ours[i]) - int(theirs[i]))));
    write_gray(out + "_diff4x.png", diff, vs.screen_dims[0], vs.screen_dims[1]);
    std::printf("wrote %s_golden.png, %s_volpack.png, %s_diff4x.png (|diff| x 4)\n", out.c_str(), out.c_str(),
                out.c_str());
  }
  bool ok = true;
  if (d.psnr_db < min_psnr) {
    std::fprintf(stderr, "volpack-compare: error: PSNR %.2f dB below the required %.2f dB\n", d.psnr_db, min_psnr);
    ok = false;
  }
  if (d.mean_abs > max_mean) {
    std::fprintf(stderr, "volpack-compare: error: mean |diff| %.3f above the allowed %.3f\n", d.mean_abs, max_mean);
    ok = false;
  }
  return ok ? 0 : 1;
}

// A single opaque voxel of intensity 1, off centre, under the identity view: where VolPack puts
// it says whether its pixel (u, v) is image coordinate (u, v) (kPixelOffset) and whether rows
// run in +y, and that an opaque white voxel composites to 255 (the shade table's scale).
int cmd_conventions() {
  const Int3 n{16, 16, 16};
  const Int3 at{5, 9, 7};
  Volume alpha(n, SampleType::F32), intensity(n, SampleType::F32);
  alpha.ref(at[0], at[1], at[2]) = 1.0f;
  intensity.ref(at[0], at[1], at[2]) = 1.0f;
  const ViewTransform view(default_view(n, EulerDegrees{}));
  const std::vector<uint8_t> img = volpack_render(alpha, intensity, view.forward(), n);
  int lit = 0, px = -1, py = -1, value = 0;
  for (int y = 0; y < n[1]; ++y)
    for (int x = 0; x < n[0]; ++x)
      if (int p = img[size_t(y) * n[0] + x]) {
        ++lit;
        px = x;
        py = y;
        value = p;
      }
  std::printf("voxel (%d, %d, %d) under the identity view: %d lit pixel(s)", at[0], at[1], at[2], lit);
  if (lit == 1) std::printf(", at (%d, %d), value %d", px, py, value);
  std::printf("\n");
  bool ok = lit == 1 && px == at[0] && py == at[1] && value == 255;
  if (!ok)
    std::fprintf(stderr,
                 "volpack-compare: error: expected exactly pixel (%d, %d) lit at 255: VolPack's pixel or shade "
                 "conventions differ from kPixelOffset = %g\n",
                 at[0], at[1], kPixelOffset);

  // Depth order: behind the white voxel (larger z', farther from the viewer) an opaque grey one;
  // the pixel must stay white. Then the grey one in front: the pixel must turn grey.
  for (int grey_z : {at[2] + 3, at[2] - 3}) {
    Volume a2 = alpha, i2 = intensity;
    a2.ref(at[0], at[1], grey_z) = 1.0f;
    i2.ref(at[0], at[1], grey_z) = 100.0f / 255.0f;
    const std::vector<uint8_t> img2 = volpack_render(a2, i2, view.forward(), n);
    const int got = img2[size_t(at[1]) * n[0] + at[0]];
    const int want = grey_z > at[2] ? 255 : 100;
    std::printf("opaque grey voxel %s the white one: pixel %d (expected %d)\n", grey_z > at[2] ? "behind" : "in front of",
                got, want);
    if (got != want) {
      std::fprintf(stderr, "volpack-compare: error: VolPack composites in the other depth order\n");
      ok = false;
    }
  }
  return ok ? 0 : 1;
}

void usage(std::FILE* to) {
  std::fprintf(to,
               "usage: volpack-compare image --volume SPEC [--rotate X,Y,Z] [--filter foh|zoh] [--sequence S]\n"
               "                             [--out PREFIX] [--min-psnr DB] [--max-mean-diff LEVELS]\n"
               "                             [--volpack-extra-rotate X,Y,Z]\n"
               "       volpack-compare conventions\n"
               "       volpack-compare --version\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    usage(argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  if (!std::strcmp(argv[1], "--version")) {
    std::fputs(mpsim::version_line("volpack-compare").c_str(), stdout);
    return 0;
  }
  const std::string cmd = argv[1];
  try {
    std::map<std::string, std::string> args;
    for (int i = 2; i < argc; ++i) {
      std::string a = argv[i];
      if (a.rfind("--", 0) != 0) throw UsageError("unexpected argument '" + a + "'");
      a = a.substr(2);
      const size_t eq = a.find('=');
      if (eq != std::string::npos) {
        args[a.substr(0, eq)] = a.substr(eq + 1);
      } else {
        if (i + 1 >= argc) throw UsageError("--" + a + " needs a value");
        args[a] = argv[++i];
      }
    }
    if (cmd == "image") return cmd_image(args);
    if (cmd == "conventions") {
      if (!args.empty()) throw UsageError("conventions takes no options");
      return cmd_conventions();
    }
    throw UsageError("unknown command '" + cmd + "'");
  } catch (const UsageError& e) {
    std::fprintf(stderr, "volpack-compare: error: %s\n", e.what());
    usage(stderr);
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "volpack-compare: error: %s\n", e.what());
    return 1;
  }
}
