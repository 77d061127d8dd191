// The golden model against independent facts: trilinear is exact on linear functions, exact
// lattice rotations move voxels without changing them, the permutation warp equals backward
// resampling, maximum compositing is order-free, "over" matches its closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "programs/volren/frontend/golden.h"

namespace mpsim::volren {
namespace {

Volume random_volume(const Int3& d, SampleType t, uint32_t seed, int margin = 0) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> v(0, t == SampleType::U16 ? 65535 : 255);
  Volume out(d, t);
  for (int32_t z = margin; z < d[2] - margin; ++z)
    for (int32_t y = margin; y < d[1] - margin; ++y)
      for (int32_t x = margin; x < d[0] - margin; ++x) out.ref(x, y, z) = float(v(rng));
  return out;
}

// A smooth blob exp(-|p - c|^2 / width) in float.
Volume gaussian_volume(const Int3& d, const Vec3& c, double width) {
  Volume v(d, SampleType::F32);
  for (int32_t z = 0; z < d[2]; ++z)
    for (int32_t y = 0; y < d[1]; ++y)
      for (int32_t x = 0; x < d[0]; ++x) {
        double r2 = (x - c[0]) * (x - c[0]) + (y - c[1]) * (y - c[1]) + (z - c[2]) * (z - c[2]);
        v.ref(x, y, z) = float(std::exp(-r2 / width));
      }
  return v;
}

TEST(Trilinear, ExactOnLinearFunctions) {
  // f = 3 + 2x - y + 0.5z: every voxel and every weight product is exact or nearly so in float.
  Volume v(Int3{16, 16, 16}, SampleType::F32);
  auto f = [](double x, double y, double z) { return 3 + 2 * x - y + 0.5 * z + 20; };
  for (int32_t z = 0; z < 16; ++z)
    for (int32_t y = 0; y < 16; ++y)
      for (int32_t x = 0; x < 16; ++x) v.ref(x, y, z) = float(f(x, y, z));
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(0, 14.999f);
  for (int i = 0; i < 2000; ++i) {
    Float3 p{u(rng), u(rng), u(rng)};
    EXPECT_NEAR(trilinear_f32(v, p), f(p.x, p.y, p.z), 2e-5 * 64);
  }
  // Fixed point: a linear function with integer steps per voxel is reproduced up to the 8-bit
  // weight quantisation (one lerp rounding each).
  Volume b(Int3{8, 8, 8}, SampleType::U8);
  for (int32_t z = 0; z < 8; ++z)
    for (int32_t y = 0; y < 8; ++y)
      for (int32_t x = 0; x < 8; ++x) b.ref(x, y, z) = float(10 + 8 * x + 4 * y + 2 * z);
  for (int i = 0; i < 2000; ++i) {
    std::array<int32_t, 3> p;
    double q[3];
    for (int a = 0; a < 3; ++a) {
      p[a] = int32_t(u(rng) / 15.0f * 6.99f * 65536);  // inside [0, 7): all 8 neighbours exist
      q[a] = std::floor(p[a] / 256.0) / 256.0;  // the weights the fixed variant uses
    }
    EXPECT_NEAR(trilinear_fixed(b, p), 10 + 8 * q[0] + 4 * q[1] + 2 * q[2], 1.5);
  }
}

TEST(Trilinear, OutsideReadsZero) {
  Volume v(Int3{4, 4, 4}, SampleType::F32);
  for (float& f : v.values) f = 8;
  EXPECT_EQ(trilinear_f32(v, Float3{-0.5f, 1, 1}), 4.0f);
  EXPECT_EQ(trilinear_f32(v, Float3{3.5f, 1, 1}), 4.0f);
  EXPECT_EQ(trilinear_f32(v, Float3{-2, 1, 1}), 0.0f);
}

// An exact lattice rotation (0, 90, 180, 270 degrees about one axis) moves every voxel to
// T(voxel) unchanged, in every filter and arithmetic.
TEST(Warp, QuarterTurnsMoveVoxelsExactly) {
  const Int3 d{12, 12, 12};
  Volume v = random_volume(d, SampleType::U8, 2);
  for (int axis = 0; axis < 3; ++axis)
    for (double deg : {0.0, 90.0, 180.0, 270.0}) {
      EulerDegrees e;
      (axis == 0 ? e.x : axis == 1 ? e.y : e.z) = deg;
      ViewTransform view(default_view(d, e));
      Affine t = view.forward();
      for (Arithmetic a : {Arithmetic::Float32, Arithmetic::Fixed8}) {
        Decomposition dec = decompose_view(view, ShearSequence::ULUConditioned);
        LatticePermutation m(dec, shift_arithmetic(a));
        WarpStats st;
        const Volume foh = warp_foh(v, view, m, a, &st);
        const Volume zoh = warp_zoh(v, view, a);
        const Volume multi = warp_multipass(v, view, a);
        EXPECT_EQ(st.dropped, 0);
        for (int32_t z = 0; z < d[2]; ++z)
          for (int32_t y = 0; y < d[1]; ++y)
            for (int32_t x = 0; x < d[0]; ++x) {
              Vec3 q = t.apply(Vec3{double(x), double(y), double(z)});
              const int32_t qx = int32_t(std::lround(q[0])), qy = int32_t(std::lround(q[1])),
                            qz = int32_t(std::lround(q[2]));
              const float want = v.at(x, y, z);
              ASSERT_EQ(foh.at(qx, qy, qz), want) << axis << " " << deg << " " << to_string(a);
              ASSERT_EQ(zoh.at(qx, qy, qz), want) << axis << " " << deg << " " << to_string(a);
              ASSERT_EQ(multi.at(qx, qy, qz), want) << axis << " " << deg << " " << to_string(a);
            }
      }
    }
}

// With a margin of zeros wider than C, every screen sample inside the object's reach has a
// sender, so the permutation warp equals plain backward resampling bit for bit.
TEST(Warp, PermutationWarpEqualsBackwardResampling) {
  const Int3 d{32, 32, 32};
  Volume v8 = random_volume(d, SampleType::U8, 3, 8);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> angle(-180, 180);
  for (int i = 0; i < 12; ++i) {
    ViewTransform view(default_view(d, EulerDegrees{angle(rng), angle(rng), angle(rng)}));
    for (ShearSequence s : {ShearSequence::ULUConditioned, ShearSequence::NineShear})
      for (Arithmetic a : {Arithmetic::Float32, Arithmetic::Fixed8}) {
        Decomposition dec = decompose_view(view, s);
        WarpStats st;
        Volume foh = warp_foh(v8, view, LatticePermutation(dec, shift_arithmetic(a)), a, &st);
        Volume back = warp_trilinear_backward(v8, view, a);
        EXPECT_EQ(foh.values, back.values) << to_string(s) << " " << to_string(a);
        EXPECT_EQ(st.sent + st.dropped, int64_t(d[0]) * d[1] * d[2]);
        Overlap g = trilinear_overlap(dec);
        for (int k = 0; k < 3; ++k) {
          EXPECT_LE(st.footprint.below[k], g.below[k]);
          EXPECT_LE(st.footprint.above[k], g.above[k]);
        }
      }
  }
}

// Data that fills its box: the trilinear reconstruction is non-zero up to a voxel outside the
// volume, where only lattice points outside it map. With its edge ring the permutation warp again
// equals backward resampling bit for bit; without it, samples at the faces are lost.
TEST(Warp, TheEdgeRingKeepsTheSamplesAtTheFaces) {
  const Int3 d{24, 20, 28};
  Volume v8(d, SampleType::U8);
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> value(150, 200);
  for (float& f : v8.values) f = float(value(rng));
  auto nonzero = [](float x) { return x != 0.0f; };
  std::uniform_real_distribution<double> angle(-180, 180);
  std::vector<EulerDegrees> views{{0, 3, 0}, {30, 0, 0}, {0, 0, 45}, {0, 89.999, 0}, {90, 0, 0}};
  for (int i = 0; i < 6; ++i) views.push_back(EulerDegrees{angle(rng), angle(rng), angle(rng)});
  int lost_without = 0;
  for (const EulerDegrees& e : views) {
    ViewTransform view(default_view(d, e));
    for (ShearSequence s : {ShearSequence::ULUConditioned, ShearSequence::NineShear})
      for (Arithmetic a : {Arithmetic::Float32, Arithmetic::Fixed8}) {
        const std::string what = to_string(s) + std::string(" ") + to_string(a) + " at " + std::to_string(e.x) + "," +
                                 std::to_string(e.y) + "," + std::to_string(e.z);
        Decomposition dec = decompose_view(view, s);
        LatticePermutation m(dec, shift_arithmetic(a));
        EdgeRing ring = edge_ring_for(v8, dec, nonzero);
        Volume back = warp_trilinear_backward(v8, view, a);
        EXPECT_EQ(warp_foh(v8, view, m, a, nullptr, ring).values, back.values) << what;
        if (warp_foh(v8, view, m, a).values != back.values) ++lost_without;
      }
  }
  EXPECT_GT(lost_without, 0);  // the defect the ring cures is real here
}

// Where the data keeps away from the faces the ring's samples are all 0, so it is not sent.
TEST(Warp, NoEdgeRingWhereTheDataKeepsAwayFromTheFaces) {
  const Int3 d{32, 32, 32};
  auto nonzero = [](float x) { return x != 0.0f; };
  ViewTransform view(default_view(d, EulerDegrees{20, 30, 40}));
  Decomposition dec = decompose_view(view, ShearSequence::NineShear);
  EXPECT_FALSE(edge_ring_for(random_volume(d, SampleType::U8, 3, 8), dec, nonzero).any());
  EdgeRing full = edge_ring_for(random_volume(d, SampleType::U8, 3, 0), dec, nonzero);
  for (int a = 0; a < 3; ++a) EXPECT_GE(full.width[a], 1) << a;
  // The identity moves no coordinate off the lattice: nothing to cover.
  ViewTransform identity(default_view(d, EulerDegrees{0, 0, 0}));
  EXPECT_FALSE(edge_ring_for(random_volume(d, SampleType::U8, 3, 0), decompose_view(identity, ShearSequence::NineShear), nonzero).any());
}

TEST(Warp, ZohTakesTheNearestVoxel) {
  const Int3 d{16, 16, 16};
  Volume v = random_volume(d, SampleType::U16, 5);
  ViewTransform view(default_view(d, EulerDegrees{20, -35, 50}));
  Volume z = warp_zoh(v, view, Arithmetic::Float32);
  for (int32_t k = 0; k < 16; k += 3)
    for (int32_t j = 0; j < 16; j += 2)
      for (int32_t i = 0; i < 16; ++i) {
        Vec3 p = view.reconstruct(Int3{i, j, k});
        int32_t n[3];
        for (int a = 0; a < 3; ++a) n[a] = int32_t(std::floor(p[a] + 0.5));
        // Away from ties the double and float computations pick the same voxel.
        bool near_tie = false;
        for (int a = 0; a < 3; ++a) near_tie |= std::abs(p[a] - std::floor(p[a]) - 0.5) < 1e-4;
        if (!near_tie) {
          EXPECT_EQ(z.at(i, j, k), v.at_or_zero(n[0], n[1], n[2]));
        }
      }
}

TEST(Warp, MultipassApproximatesTheRotation) {
  // A smooth volume: the multipass warp stays close to direct trilinear resampling.
  const Int3 d{32, 32, 32};
  const Volume v = gaussian_volume(d, Vec3{15.5, 15.5, 15.5}, 40);
  ViewTransform view(default_view(d, EulerDegrees{30, 40, 50}));
  Volume m = warp_multipass(v, view, Arithmetic::Float32);
  Volume t = warp_trilinear_backward(v, view, Arithmetic::Float32);
  double worst = 0;
  for (size_t i = 0; i < m.size(); ++i) worst = std::max(worst, double(std::abs(m.values[i] - t.values[i])));
  EXPECT_LT(worst, 0.08);
  EXPECT_GT(worst, 1e-4);  // but it is a different filter
}

// Through 85..90 degrees about each axis, and just short of 90, the multipass warp stays as close
// to direct trilinear resampling as it is at 30 degrees: Paeth's shears of nearly 90 degrees
// (tan 45 ~ 1) about an even volume's half-voxel centre move every pass by half a voxel and
// average, so the warp must take the quarter turn exactly and shear only the rest.
TEST(Warp, MultipassIsStableUpToAQuarterTurn) {
  const Int3 d{32, 32, 32};
  const Volume v = gaussian_volume(d, Vec3{13.0, 17.5, 15.0}, 30);
  auto error = [&](const EulerDegrees& e) {
    ViewTransform view(default_view(d, e));
    Volume m = warp_multipass(v, view, Arithmetic::Float32);
    Volume t = warp_trilinear_backward(v, view, Arithmetic::Float32);
    double worst = 0;
    for (size_t i = 0; i < m.size(); ++i) worst = std::max(worst, double(std::abs(m.values[i] - t.values[i])));
    return worst;
  };
  const double at30 = error(EulerDegrees{30, 0, 0});
  for (int axis = 0; axis < 3; ++axis)
    for (double a : {85.0, 86.0, 87.0, 88.0, 89.0, 89.9, 89.999, 90.0, 90.001, 91.0, -89.999}) {
      EulerDegrees e{axis == 0 ? a : 0, axis == 1 ? a : 0, axis == 2 ? a : 0};
      EXPECT_LT(error(e), 1.5 * at30) << "axis " << axis << ", " << a << " degrees";
    }
}

TEST(Composite, OverClosedForm) {
  // Two samples of alpha 1/2, intensity 1: E = 1/2 + 1/2 * 1/2, T = 1/4.
  Volume a(Int3{1, 1, 2}, SampleType::F32), i(Int3{1, 1, 2}, SampleType::F32);
  a.values = {0.5f, 0.5f};
  i.values = {1.0f, 1.0f};
  Image img = composite(a, i, Compositing::Over, Arithmetic::Float32, 0);
  EXPECT_EQ(img.value[0], 0.75f);
  EXPECT_EQ(img.transparency[0], 0.25f);
  // Fixed: an opaque first sample hides the rest and shows its own intensity.
  Volume a8(Int3{1, 1, 3}, SampleType::U8), i8(Int3{1, 1, 3}, SampleType::U8);
  a8.values = {255, 255, 255};
  i8.values = {200, 10, 10};
  Image f = composite(a8, i8, Compositing::Over, Arithmetic::Fixed8, 1);
  EXPECT_EQ(f.transparency[0], 0.0f);
  EXPECT_EQ(f.to_u8()[0], 200);
}

TEST(Composite, MaximumIsOrderFree) {
  const Int3 d{6, 5, 37};
  for (Arithmetic ar : {Arithmetic::Float32, Arithmetic::Fixed8}) {
    Volume a = random_volume(d, SampleType::U8, 6), i = random_volume(d, SampleType::U8, 7);
    if (ar == Arithmetic::Float32)
      for (Volume* v : {&a, &i}) {
        v->type = SampleType::F32;
        for (float& x : v->values) x /= 255.0f;
      }
    Image seq = composite(a, i, Compositing::Maximum, ar, 0);
    for (int L : {1, 2, 3, 8, 16, 36}) EXPECT_EQ(composite(a, i, Compositing::Maximum, ar, L).value, seq.value);
  }
}

TEST(Composite, OverTreeCloseToSequential) {
  const Int3 d{8, 8, 64};
  Volume a = random_volume(d, SampleType::U8, 8), i = random_volume(d, SampleType::U8, 9);
  for (Volume* v : {&a, &i}) {
    v->type = SampleType::F32;
    for (float& x : v->values) x = x / 255.0f * 0.2f;
  }
  Image seq = composite(a, i, Compositing::Over, Arithmetic::Float32, 0);
  for (int L : {1, 4, 16, 5}) {
    Image tree = composite(a, i, Compositing::Over, Arithmetic::Float32, L);
    for (size_t k = 0; k < seq.value.size(); ++k) EXPECT_NEAR(tree.value[k], seq.value[k], 1e-5);
  }
  // Double-precision front-to-back reference.
  for (int32_t y = 0; y < 8; ++y)
    for (int32_t x = 0; x < 8; ++x) {
      double e = 0, t = 1;
      for (int32_t z = 0; z < 64; ++z) {
        e += t * a.at(x, y, z) * i.at(x, y, z);
        t *= 1 - a.at(x, y, z);
      }
      EXPECT_NEAR(seq.at(x, y), e, 1e-5);
    }
}

TEST(Pps, ShadingOfSimpleVolumes) {
  // A ramp rising along +x: the outward normal is -x; a light from -x lights it fully.
  Volume v(Int3{8, 8, 8}, SampleType::U8);
  for (int32_t z = 0; z < 8; ++z)
    for (int32_t y = 0; y < 8; ++y)
      for (int32_t x = 0; x < 8; ++x) v.ref(x, y, z) = float(30 * x);
  TransferFunction tf;
  tf.use_gradient = false;
  Shading s;
  s.light = Vec3{-1, 0, 0};
  s.eye = Vec3{-1, 0, 0};
  ShadedVolume sv = pps(v, tf, s, Arithmetic::Float32);
  EXPECT_FLOAT_EQ(sv.intensity.at(4, 4, 4), std::min(1.0f, s.ambient + s.diffuse + s.specular));
  EXPECT_EQ(sv.alpha.at(4, 4, 4), 1.0f);       // density 120 beyond the ramp's 24
  EXPECT_NEAR(sv.alpha.at(0, 4, 4), 0.0f, 0);  // density 0
  s.light = Vec3{1, 0, 0};
  s.eye = Vec3{1, 0, 0};
  EXPECT_FLOAT_EQ(pps(v, tf, s, Arithmetic::Float32).intensity.at(4, 4, 4), s.ambient);
  // The fixed variant is the float result quantised to bytes.
  ShadedVolume q = pps(v, tf, s, Arithmetic::Fixed8);
  ShadedVolume f = pps(v, tf, s, Arithmetic::Float32);
  for (size_t k = 0; k < q.alpha.size(); ++k) {
    EXPECT_EQ(q.alpha.values[k], std::floor(f.alpha.values[k] * 255.0f + 0.5f));
    EXPECT_EQ(q.intensity.values[k], std::floor(f.intensity.values[k] * 255.0f + 0.5f));
  }
}

TEST(Render, FramesInEveryVariant) {
  Volume v = sample_phantom(paper_phantom(PhantomKind::Sphere, 32, SampleType::U8), Int3{32, 32, 32}, SampleType::U8);
  for (Filter f : {Filter::Foh, Filter::Zoh, Filter::Multipass})
    for (Arithmetic a : {Arithmetic::Float32, Arithmetic::Fixed8})
      for (Compositing c : {Compositing::Over, Compositing::Maximum}) {
        RenderOptions o;
        o.filter = f;
        o.arithmetic = a;
        o.compositing = c;
        o.segment_length = 8;
        Frame fr = render(v, default_view(v.dims, EulerDegrees{30, 20, 10}), o);
        EXPECT_EQ(fr.image.width, 32);
        auto px = fr.image.to_u8();
        EXPECT_GT(px[16 * 32 + 16], 0) << to_string(f) << " " << to_string(a) << " " << to_string(c);
        EXPECT_EQ(px[0], 0);
      }
}

}  // namespace
}  // namespace mpsim::volren
