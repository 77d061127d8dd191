// The host golden model: what the simulated MPL renderer must compute, bit for bit, written as
// plain C++ in the exact arithmetic of programs/volren/ARITHMETIC.md (compiled with
// -ffp-contract=off, no fast-math). Stages: PPS (gradient, classification, shading), VWS (the
// permutation warp with trilinear resampling, the backward zero order hold, the multipass shear
// warp), CS (front-to-back "over" in z-segments combined by a balanced tree, or maximum).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "programs/volren/frontend/shear.h"
#include "programs/volren/frontend/view.h"
#include "programs/volren/frontend/volume.h"

namespace mpsim::volren {

// ----- PPS -----

// Piecewise linear function through (x, y) points in increasing x, constant beyond the ends.
struct Ramp {
  std::vector<std::pair<float, float>> points;
  float evaluate(float x) const;  // ARITHMETIC.md "Ramps"
};

// Opacity = density_ramp(v) * gradient_ramp(|grad v|), in the data's own units (0..255 for
// 8-bit data). Defaults follow VolPack's brainsmall example (a later VolPack comparison).
struct TransferFunction {
  Ramp density{{{0.f, 0.f}, {24.f, 1.f}, {255.f, 1.f}}};
  Ramp gradient{{{0.f, 0.f}, {5.f, 0.f}, {20.f, 1.f}, {221.f, 1.f}}};
  bool use_gradient = true;
  // For data of another range (16-bit phantoms): the ramps' x values are multiplied by this.
  static TransferFunction scaled_for(SampleType t);
};

// One light, Phong: I = ambient + diffuse max(0, N.L) + specular max(0, N.H)^exponent, clamped
// to 1. N is the unit outward normal -grad v / |grad v| (zero where the gradient vanishes).
// Directions are unit vectors in object space pointing toward the light and toward the eye.
struct Shading {
  float ambient = 0.1f;
  float diffuse = 0.7f;
  float specular = 0.2f;
  int specular_exponent = 10;
  Vec3 light{0, 0, -1};
  Vec3 eye{0, 0, -1};
  // A headlight for a view: light and eye both toward the viewer, who looks along +z' (screen
  // space), i.e. object-space direction R^T (0, 0, -1).
  static Shading headlight(const ViewTransform& view);
};

// Per-voxel opacity and shaded intensity. Float32: values in [0, 1]. Fixed8: integers 0..255
// (floor(v * 255 + 1/2) of the float32 result; PPS itself is always float32).
struct ShadedVolume {
  Volume alpha;
  Volume intensity;
};
ShadedVolume pps(const Volume& density, const TransferFunction& tf, const Shading& shading,
                 Arithmetic arithmetic);

// ----- VWS -----

struct WarpStats {
  int64_t sent = 0;     // object voxels whose destination is inside the screen box
  int64_t dropped = 0;  // destinations outside the screen box
  // Largest trilinear footprint offsets seen, relative to the sending voxel (the overlap a PE
  // needs; compare with trilinear_overlap()).
  Overlap footprint;
};

// Trilinear sample of `v` at a reconstruction point (outside samples read 0).
float trilinear_f32(const Volume& v, const Float3& p);
int32_t trilinear_fixed(const Volume& v, const std::array<int32_t, 3>& p_q16);
// The fixed variant's interpolation weights have this many fraction bits.
constexpr int kWeightBits = 8;
// a + ((b - a) f + 1/2) >> 8 with f the 8-bit weight: the fixed variant's interpolation.
inline int32_t lerp_fixed(int32_t a, int32_t b, int32_t f8) {
  return a + (((b - a) * f8 + (1 << (kWeightBits - 1))) >> kWeightBits);
}

// The edge ring. The trilinear reconstruction of data that reaches the volume's faces is non-zero
// up to one voxel outside them, at screen samples that M maps from lattice points outside the
// volume. The permutation warp then also sends the points of a ring around the volume, width[a]
// deep on both sides of axis a (0: none); a ring point sends only if the footprint of its
// reconstruction point touches the volume (floor(T^-1 p') in [-1, n - 1] on every axis), where
// its sample can be non-zero.
struct EdgeRing {
  Int3 width{0, 0, 0};
  bool any() const { return width[0] > 0 || width[1] > 0 || width[2] > 0; }
};
// The ring a rotation needs: on axis a, 1 + floor(C_a) deep (C_a: neighbourhood_bound's reach,
// so that every screen sample whose footprint touches the volume has its preimage inside the
// ring), where `visible` holds for some voxel of `data` that near a face of that axis; 0 elsewhere
// (the ring's samples there are all 0). `visible` says whether a voxel's value can give a
// non-zero opacity.
EdgeRing edge_ring_for(const Volume& data, const Decomposition& d, const std::function<bool(float)>& visible);
// Whether a density can give a voxel non-zero opacity under `tf` (opacity is the density ramp's
// value times the gradient ramp's).
bool may_be_opaque(const TransferFunction& tf, float density);

// FOH, the permutation warp: every object voxel q computes p' = M(q); if p' is in the screen box
// it resamples at T^-1(p') and writes screen[p']. Screen samples no voxel maps to stay 0. The
// points of `ring` are sent too (see EdgeRing); `stats` counts them as sent, never as dropped.
Volume warp_foh(const Volume& src, const ViewTransform& view, const LatticePermutation& m,
                Arithmetic arithmetic, WarpStats* stats = nullptr, const EdgeRing& ring = {});
// Backward trilinear: every screen sample resamples at T^-1(p') (no permutation; a reference).
Volume warp_trilinear_backward(const Volume& src, const ViewTransform& view, Arithmetic arithmetic);
// ZOH, backward: every screen sample takes the voxel nearest T^-1(p'), floor(p + 1/2) per axis,
// or 0 outside the volume.
Volume warp_zoh(const Volume& src, const ViewTransform& view, Arithmetic arithmetic);

// Multipass: the rotation as 1-D shears (Paeth's three per axis rotation, x then y then z, with
// the 180-degree flips of ShearSequence::NineShear), each pass resampled along its axis with
// linear interpolation. Intermediate grids grow to hold everything unless clip_to_volume_box.
struct MultipassOptions {
  // Quarter turns first, exact on the lattice, so that no pass shears by more than 45 degrees:
  // near 90 the shears' tan(a/2) approaches 1 and each pass, taken about an even volume's
  // half-voxel centre, moves by half a voxel and averages (the image blurs and loses light).
  ShearSequence sequence = ShearSequence::NineShearQuarterTurns;
  bool clip_to_volume_box = false;
  // Paeth's pair per axis: shear u by v, v by u, u by v (false) or its mirror v, u, v (true).
  bool mirrored_pairs = false;
  // Float32 only: store each intermediate pass's samples as the source's integers (a 16-bit
  // intermediate volume), truncated or rounded; None keeps them as float.
  enum class Intermediate { None, Truncate, Round };
  Intermediate intermediate = Intermediate::None;
};
Volume warp_multipass(const Volume& src, const ViewTransform& view, Arithmetic arithmetic,
                      const MultipassOptions& options = MultipassOptions{});

// The steps warp_multipass applies, and the smallest box that holds every one of its
// intermediate grids (cropped to their nonzero samples): a parallel implementation that keeps
// one fixed box, reading 0 outside it, computes the same values (outside a grid every value is 0).
struct Box3 { Int3 lo{0, 0, 0}, size{0, 0, 0}; };
std::vector<QuantisedStep> multipass_steps(const ViewTransform& view, Arithmetic arithmetic,
                                           const MultipassOptions& options = MultipassOptions{});
// Runs the warp (its result is warp_multipass's) and reports the box of its grids.
Volume warp_multipass_with_box(const Volume& src, const ViewTransform& view, Arithmetic arithmetic,
                               const MultipassOptions& options, Box3* box);

// ----- CS -----

enum class Compositing { Over, Maximum };
const char* to_string(Compositing c);
bool parse_compositing(const std::string& text, Compositing* out);

// A rendered image: one value per ray (x', y'), rays along +z', the front at z' = 0.
// Float32: value = accumulated intensity in [0, 1], transparency in [0, 1].
// Fixed8: value and transparency are Q15 integers (32768 = 1) held exactly in float.
struct Image {
  int width = 0, height = 0;
  Arithmetic arithmetic = Arithmetic::Float32;
  std::vector<float> value;
  std::vector<float> transparency;
  float at(int x, int y) const { return value[size_t(y) * width + x]; }
  // 8-bit pixel: float: floor(clamp(v, 0, 1) * 255 + 1/2); fixed: min(255, (v*255 + 2^14) >> 15).
  std::vector<uint8_t> to_u8() const;
};

// Association order (ARITHMETIC.md "Compositing"): each ray's samples are composited front to
// back within z-segments [kL, (k+1)L) (one PE's subcube depth L), then the segment results are
// combined by a balanced binary tree in front-to-back order (level by level, neighbours 2i and
// 2i+1; an odd last one moves up unchanged). L >= depth gives plain sequential compositing.
Image composite(const Volume& alpha, const Volume& intensity, Compositing mode,
                Arithmetic arithmetic, int segment_length);

// ----- Whole frames -----

enum class Filter { Foh, Zoh, Multipass };
const char* to_string(Filter f);
bool parse_filter(const std::string& text, Filter* out);

struct RenderOptions {
  Filter filter = Filter::Foh;
  Compositing compositing = Compositing::Over;
  Arithmetic arithmetic = Arithmetic::Float32;
  ShearSequence permutation = ShearSequence::ULUConditioned;
  int segment_length = 0;  // 0: the whole depth
  TransferFunction transfer;
  bool headlight = true;  // derive Shading's light and eye from the view
  Shading shading;
  MultipassOptions multipass;
  // The permutation warp sends the edge ring the data needs (edge_ring_for); false: only the
  // volume's own voxels, as the paper's program did.
  bool edge_ring = true;
};

struct Frame {
  Image image;
  ShadedVolume shaded;
  Volume warped_alpha, warped_intensity;
  WarpStats stats;
  Decomposition decomposition;
  EdgeRing ring;  // the permutation warp's
};
Frame render(const Volume& density, const ViewSpec& view, const RenderOptions& options);

}  // namespace mpsim::volren
