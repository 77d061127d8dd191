// Shear maths of the permutation warp (Wittenbrink & Somani, section 2.1): rotations, their
// decompositions into single-coordinate shears, and the lattice permutation M those shears
// define once each shift is rounded. The decompositions are defined in shear.cpp, M and what
// measuring it gives in lattice_permutation.cpp.
//
// Conventions (see programs/volren/MATHS.md for the derivations):
//   - Coordinates are (x, y, z) = indices 0, 1, 2; a point is a column vector.
//   - R = Rz(psi) Ry(phi) Rx(theta) (the paper's EQ 7/11); the angles are given in degrees as
//     EulerDegrees{x = theta, y = phi, z = psi}, the order `--rotate X,Y,Z` spells them.
//   - A decomposition is an ordered list of steps, applied first to last. A shear step changes
//     one coordinate: p[axis] += round(coef . p + offset) with coef[axis] == 0; a permutation
//     step is an exact signed axis permutation plus an integer translation.
#pragma once

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace mpsim::volren {

using Vec3 = std::array<double, 3>;
using Mat3 = std::array<std::array<double, 3>, 3>;
using Int3 = std::array<int32_t, 3>;

Mat3 identity3();
Mat3 multiply(const Mat3& a, const Mat3& b);
Vec3 multiply(const Mat3& a, const Vec3& v);
Mat3 transpose(const Mat3& a);
double determinant(const Mat3& a);
double max_abs_difference(const Mat3& a, const Mat3& b);

// Which axis rotation is applied first. The paper's EQ 7 applies x first: R = Rz Ry Rx. The
// other order (R = Rx Ry Rz) exists for measuring a reading of the paper's multipass code.
enum class AxisOrder { XFirst, ZFirst };

struct EulerDegrees {
  double x = 0, y = 0, z = 0;  // theta (about x), phi (about y), psi (about z)
  AxisOrder order = AxisOrder::XFirst;
};

Mat3 rotation_x(double radians);
Mat3 rotation_y(double radians);
Mat3 rotation_z(double radians);
// Rz(psi) Ry(phi) Rx(theta): x is applied first (AxisOrder::ZFirst: Rx Ry Rz).
Mat3 rotation_matrix(const EulerDegrees& angles);
double degrees_to_radians(double degrees);

// EQ 2: [a11 a12; a21 a22] = [1 b1; 0 1][1 0; b2 1][1 b3; 0 1] for a unit-determinant matrix.
struct Shear2D {
  double b1 = 0, b2 = 0, b3 = 0;
};
class SingularDecomposition : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
// Throws SingularDecomposition when a21 == 0 (the factorisation does not exist there).
Shear2D decompose_2d(double a11, double a12, double a21, double a22);

// EQ 5: A = U(b) L(c) U(d) with unit triangular factors (b, d upper, c lower). c21 is free; every
// other coefficient follows from A. Exists iff a31 != 0 and a21 a32 - a22 a31 != 0 (for a
// rotation that minor is a13): then it is unique for each c21.
struct ULU {
  double b12 = 0, b13 = 0, b23 = 0;
  double c21 = 0, c31 = 0, c32 = 0;
  double d12 = 0, d13 = 0, d23 = 0;
  double max_abs_coefficient() const;
};
// Throws SingularDecomposition if |a31| or |a21 a32 - a22 a31| is below `singular_tolerance`.
ULU decompose_ulu(const Mat3& a, double c21, double singular_tolerance = 1e-12);
Mat3 compose_ulu(const ULU& f);
// The paper's EQ 6 exactly as printed (with its sign errors in d13 and b13), kept so that a test
// can show where it fails. Do not use it for rendering.
ULU decompose_ulu_as_printed_eq6(const Mat3& a, double c21);

// A signed permutation of the axes: out[a] = sign[a] * in[source[a]]. With det +1 these are the
// 24 rotations of the cube, exact on the integer lattice.
struct SignedPermutation {
  std::array<int, 3> source{0, 1, 2};
  std::array<int, 3> sign{1, 1, 1};
  Mat3 matrix() const;
  SignedPermutation inverse() const;
  bool is_identity() const;
  static SignedPermutation from_matrix(const Mat3& m);  // m must be a signed permutation matrix
};
// The 24 proper rotations of the cube (det +1), identity first.
const std::vector<SignedPermutation>& cube_rotations();

struct LatticeStep {
  enum class Kind { Shear, Permute };
  Kind kind = Kind::Shear;
  // Shear: p[axis] += round(coef . p + offset); coef[axis] == 0.
  int axis = 0;
  Vec3 coef{0, 0, 0};
  double offset = 0;
  // True when every coefficient and the offset are integers: no rounding happens, the step is an
  // exact integer shift of the lattice (for example the c21 = 1 "shift" pass of the 5/6-pass form).
  bool exact = false;
  // Permute: p = perm(p) + translation.
  SignedPermutation perm;
  Int3 translation{0, 0, 0};

  Mat3 linear() const;  // the step's linear part (shear or permutation matrix)
};

enum class ShearSequence {
  // Paeth's three shears per axis rotation, x then y then z (EQ 8), a 180-degree flip first
  // for an axis angle beyond 90 degrees (tan(theta/2) is unbounded at 180): the paper's
  // "nine shears", the sequence its permutation code used.
  NineShear,
  // The same with an exact quarter-turn first for each axis, so each remaining angle is within
  // 45 degrees: smaller shears, smaller C.
  NineShearQuarterTurns,
  // A = U L U (EQ 5), with an exact cube rotation first, an axis relabelling and an integer c21
  // chosen to minimise the neighbourhood bound (see MATHS.md): five rounded passes plus one
  // exact shift, defined for every rotation.
  ULUConditioned,
  // A = U L U with c21 = 1 and nothing else, as the paper wrote it: throws SingularDecomposition
  // on the singular set and is badly conditioned near it. For measurement only.
  ULUPaper,
};
const char* to_string(ShearSequence s);
bool parse_shear_sequence(const std::string& text, ShearSequence* out);

// The affine map T(p) = linear p + translation that a decomposition realises.
struct Affine {
  Mat3 linear = identity3();
  Vec3 translation{0, 0, 0};
  Vec3 apply(const Vec3& p) const;
  Affine inverse() const;  // for a rotation: R^T (p - t)
};

struct Decomposition {
  ShearSequence sequence = ShearSequence::ULUConditioned;
  Affine target;                  // what the steps compose to without rounding
  std::vector<LatticeStep> steps;  // first to last
  // For reports: which exact rotation, relabelling and c21 the conditioned ULU chose.
  std::string choice;

  int rounded_steps() const;  // shear steps that round (not exact)
  double max_abs_coefficient() const;
  // Composition of the steps without rounding, as an affine map (must equal target).
  Affine compose() const;
};

// Decomposes T(p) = R(angles) (p - centre_in) + centre_out into lattice steps. The shears are
// taken about centre_in (each step fixes it, the screen box's centre offset is carried by the
// offsets), and the fractional parts that an exact step cannot carry move on to a rounding one.
Decomposition decompose_rotation(const EulerDegrees& angles, const Vec3& centre_in,
                                 const Vec3& centre_out, ShearSequence sequence);
// Same for any rotation matrix (the nine-shear forms need Euler angles, so they take the
// matrix's angles; ULU forms use the matrix directly).
Decomposition decompose_rotation(const Mat3& rotation, const Vec3& centre_in,
                                 const Vec3& centre_out, ShearSequence sequence);
EulerDegrees euler_from_matrix(const Mat3& r);
// Orthonormal with determinant +1 to within `tolerance` (entrywise).
inline constexpr double kRotationTolerance = 1e-12;
bool is_rotation(const Mat3& r, double tolerance = kRotationTolerance);
// The nine-shear forms with their two options: an exact quarter turn first per axis, and
// Paeth's pair mirrored (per rotation plane (u, v): shear v by u with tan(theta/2), u by v with
// -sin(theta), v by u again, instead of u, v, u with -tan(theta/2), sin(theta), -tan(theta/2)).
Decomposition decompose_nine_shear(const EulerDegrees& angles, const Vec3& centre_in,
                                   const Vec3& centre_out, bool quarter_turns, bool mirrored_pairs);

// How M's shifts are evaluated. The tie rule is the same in all: round(s) = floor(s + 1/2),
// independent of the coordinate being sheared, which is what keeps each step one-to-one.
enum class ShiftArithmetic {
  Double,   // analysis: IEEE double, coefficients unrounded
  Float32,  // the renderer's float variant: coefficients, offsets and sums in IEEE single
  Fixed16,  // the fixed variant: coefficients and offset in Q15.16 (int32), integer sums
};
const char* to_string(ShiftArithmetic a);

// The step coefficients as the renderer holds them, in one arithmetic.
struct QuantisedStep {
  LatticeStep::Kind kind = LatticeStep::Kind::Shear;
  int axis = 0;
  std::array<int, 2> other_axes{0, 0};  // the coordinates the shift reads, in increasing order
  std::array<float, 2> coef_f32{0, 0};
  float offset_f32 = 0;
  std::array<int32_t, 2> coef_q16{0, 0};
  int32_t offset_q16 = 0;
  std::array<double, 2> coef_f64{0, 0};
  double offset_f64 = 0;
  bool exact = false;
  SignedPermutation perm;
  Int3 translation{0, 0, 0};
};
constexpr int kShiftFractionBits = 16;

class LatticePermutation {
 public:
  // Throws std::invalid_argument if a Fixed16 coefficient or sum could overflow int32 for
  // coordinates within +-max_abs_coordinate.
  LatticePermutation(const Decomposition& d, ShiftArithmetic arithmetic,
                     int32_t max_abs_coordinate = 1024);
  Int3 apply(Int3 p) const;
  // The same for many points at once, coordinates held apart (x[i], y[i], z[i]), step by step
  // over all points as the PE array does it: the same results, without one long dependency
  // chain per point.
  void apply(int32_t* x, int32_t* y, int32_t* z, size_t count) const;
  const std::vector<QuantisedStep>& steps() const { return steps_; }
  ShiftArithmetic arithmetic() const { return arithmetic_; }

 private:
  std::vector<QuantisedStep> steps_;
  ShiftArithmetic arithmetic_;
};
// The shift of one step at p in the given arithmetic, rounded (exposed for tests and the spec).
int32_t rounded_shift(const QuantisedStep& s, const Int3& p, ShiftArithmetic a);

// Neighbourhood constant C: how far T^-1(M p) may lie from p.
struct Neighbourhood {
  Vec3 max_abs{0, 0, 0};  // per axis
  double max_euclidean = 0;
};
// Worst case over all rounding errors in [-1/2, 1/2] (exact arithmetic): each step's rounding
// error is carried back to object space through the inverse of the steps before it. Attained in
// the limit of a large lattice for generic coefficients; the measured value never exceeds it.
// (euclidean = false skips the Euclidean part, 2^k sign vectors, leaving it 0.)
Neighbourhood neighbourhood_bound(const Decomposition& d, bool euclidean = true);
// Measured over every point of the box [0, dims) in the given arithmetic (the reconstruction
// point in double): max |p - T^-1(M p)|.
Neighbourhood measure_neighbourhood(const Decomposition& d, const Int3& dims,
                                    ShiftArithmetic arithmetic);

// Allowance for the difference between the exact-arithmetic analysis and the renderer's own
// arithmetic (float32 or Q15.16 coefficients, float32 or Q16 reconstruction points) on lattices
// up to 1024 a side: coefficient quantisation moves a shift by at most 2^-17 per unit of
// coordinate, so well under 1/16 voxel.
inline constexpr double kOverlapSlack = 1.0 / 16;

// Overlap of neighbour data a PE needs around its own voxels so that the trilinear footprint of
// every reconstruction point it computes is local: voxels below (floor side) and above.
struct Overlap {
  Int3 below{0, 0, 0};
  Int3 above{0, 0, 0};
};
// From a neighbourhood (bound or measured) plus `slack` for arithmetic differences between the
// analysis and the renderer's arithmetic: the trilinear footprint of p + delta, |delta_a| <= C_a,
// reads floor(p_a + delta_a) and one above, so below = ceil(C_a), above = floor(C_a) + 1.
Overlap trilinear_overlap(const Neighbourhood& c, double slack = kOverlapSlack);
// The guaranteed overlap for a rotation: from neighbourhood_bound().
Overlap trilinear_overlap(const Decomposition& d);

}  // namespace mpsim::volren
