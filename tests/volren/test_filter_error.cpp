// Filter error as the paper measured it. Fast: 64^3 phantoms against figures that follow from
// geometry alone. Long: the 128^3 tables against the paper's 18 numbers.
#include <gtest/gtest.h>

#include <cmath>

#include "programs/volren/frontend/filter_error.h"

namespace mpsim::volren {
namespace {

constexpr double kPeak = 65535;

// The analytic cube of the reading is |x - c| < w/2 (c = n/2, width w = n/2); its voxels are the
// w - 1 lattice points inside, which the zero order hold reconstructs as the box |x - c| <
// (w - 1)/2. Every sample in the shell between the two is wrong by the peak, every other one is
// right, so the mean over all n^2 rays is the shell's volume, w^3 - (w - 1)^3, times the peak
// over n^2, for any rotation generic enough that the samples fill the shell evenly.
double zoh_cube_mean_from_geometry(int n) {
  const double w = n / 2.0;
  return (w * w * w - (w - 1) * (w - 1) * (w - 1)) * kPeak / (double(n) * n);
}

TEST(FilterError, ZohCubeMatchesShellVolume) {
  const ErrorReading r = paper_reading();
  for (double a : {12.0, 27.0, 41.0}) {
    RayError e = filter_error(ErrorFilter::Zoh, PhantomKind::Cube, 64, EulerDegrees{a, a, a}, r);
    EXPECT_NEAR(e.mean, zoh_cube_mean_from_geometry(64), 0.015 * zoh_cube_mean_from_geometry(64)) << a;
    EXPECT_EQ(e.rays, 64 * 64);
  }
}

TEST(FilterError, FiltersRankAsThePaperFound) {
  const ErrorReading r = paper_reading();
  const EulerDegrees e{30, 30, 30};
  const int n = 64;
  RayError zc = filter_error(ErrorFilter::Zoh, PhantomKind::Cube, n, e, r);
  RayError mc = filter_error(ErrorFilter::Multipass, PhantomKind::Cube, n, e, r);
  RayError tc = filter_error(ErrorFilter::Trilinear, PhantomKind::Cube, n, e, r);
  RayError zs = filter_error(ErrorFilter::Zoh, PhantomKind::Sphere, n, e, r);
  RayError ms = filter_error(ErrorFilter::Multipass, PhantomKind::Sphere, n, e, r);
  RayError ts = filter_error(ErrorFilter::Trilinear, PhantomKind::Sphere, n, e, r);
  // Cube: zoh and trilinear the same, multipass about a third worse (Table II: 0% and 32%).
  EXPECT_NEAR(tc.mean / zc.mean, 1.0, 0.02);
  EXPECT_GT(mc.mean / tc.mean, 1.2);
  EXPECT_LT(mc.mean / tc.mean, 1.45);
  // Sphere: trilinear best, multipass about 3x, zoh about 15x at 128^3 (198% and 1468% worse);
  // the zoh's error follows the slope, 1/n of the range per voxel, the trilinear's the
  // curvature, so at 64^3 the zoh is only about 8x worse.
  EXPECT_GT(ms.mean / ts.mean, 2.0);
  EXPECT_LT(ms.mean / ts.mean, 4.0);
  EXPECT_GT(zs.mean / ts.mean, 6.0);
}

TEST(FilterError, ExactRotationsHaveOnlyTheReconstructionError) {
  // At 0 degrees every sample sits on a voxel: zoh and trilinear read the voxel itself, so the
  // only error is the phantom's own truncation (below one unit per sample).
  const ErrorReading r = paper_reading();
  for (ErrorFilter f : {ErrorFilter::Zoh, ErrorFilter::Trilinear, ErrorFilter::Multipass}) {
    EXPECT_EQ(filter_error(f, PhantomKind::Cube, 32, EulerDegrees{}, r).max, 0.0) << to_string(f);
    EXPECT_LT(filter_error(f, PhantomKind::Sphere, 32, EulerDegrees{}, r).max, 32.0) << to_string(f);
  }
}

TEST(FilterError, PermutationWarpMatchesDirectResampling) {
  // The trilinear error comes from the permutation warp (what the MPL renderer computes); with
  // the phantoms' margin it equals direct backward resampling, here in double.
  ErrorReading r = paper_reading();
  RayError foh = filter_error(ErrorFilter::Trilinear, PhantomKind::Sphere, 32, EulerDegrees{20, 30, 40}, r);
  r.double_precision = true;
  RayError dbl = filter_error(ErrorFilter::Trilinear, PhantomKind::Sphere, 32, EulerDegrees{20, 30, 40}, r);
  EXPECT_NEAR(foh.mean, dbl.mean, 1e-3 * dbl.mean);
}

// The 128^3 tables against the paper: all nine means within 2%, the maxima within 5%, the 18
// numbers 1% on average.
TEST(FilterErrorLong, PaperTablesAt128) {
  PaperTables t = paper_tables(128, paper_reading(), diagonal_rotations(kTable2First, kTable2Last, kTable2Step));
  std::vector<double> d = t.percent_differences();
  for (int f = 0; f < 3; ++f)
    for (int k = 0; k < 2; ++k) {
      const int base = 6 * f + 3 * k;
      EXPECT_LT(std::abs(d[base + 0]), 2.0) << "Table II mean, filter " << f << " object " << k;
      EXPECT_LT(std::abs(d[base + 1]), 2.0) << "Table III mean, filter " << f << " object " << k;
      EXPECT_LT(std::abs(d[base + 2]), 5.0) << "Table III max, filter " << f << " object " << k;
    }
  EXPECT_LT(t.mean_abs_percent(), 1.0);
}

}  // namespace
}  // namespace mpsim::volren
