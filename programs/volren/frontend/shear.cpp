#include "programs/volren/frontend/shear.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <tuple>

namespace mpsim::volren {

namespace {

constexpr double kPi = 3.14159265358979323846;
// A coefficient this close to an integer is that integer: tan(45 deg) and sin(90 deg) come out of
// libm one ulp away from 1, and an exact quarter turn must stay exact on the lattice.
constexpr double kIntegerSnap = 1e-12;
// An offset this small is no offset (what the translation bookkeeping leaves behind).
constexpr double kNegligibleOffset = 1e-12;
// Offsets within kOffsetDust of a multiple of 1 / kOffsetGrid are snapped to it.
constexpr double kOffsetGrid = 4096;
constexpr double kOffsetDust = 1e-10;

std::string describe(const SignedPermutation& p) {
  std::string out = "(x,y,z)->(";
  for (int a = 0; a < 3; ++a) {
    if (a) out += ",";
    if (p.sign[a] < 0) out += "-";
    out += "xyz"[p.source[a]];
  }
  return out + ")";
}

bool near_integer(double v) { return std::abs(v - std::round(v)) <= kIntegerSnap; }
double snap(double v) { return near_integer(v) ? std::round(v) : v; }

Mat3 shear_matrix(int axis, const Vec3& coef) {
  Mat3 m = identity3();
  for (int j = 0; j < 3; ++j)
    if (j != axis) m[axis][j] = coef[j];
  return m;
}

Mat3 inverse_of_step(const LatticeStep& s) {
  if (s.kind == LatticeStep::Kind::Permute) return transpose(s.perm.matrix());
  Vec3 neg{-s.coef[0], -s.coef[1], -s.coef[2]};
  return shear_matrix(s.axis, neg);
}

LatticeStep make_shear(int axis, const Vec3& coef) {
  LatticeStep s;
  s.kind = LatticeStep::Kind::Shear;
  s.axis = axis;
  for (int j = 0; j < 3; ++j) s.coef[j] = (j == axis) ? 0.0 : snap(coef[j]);
  return s;
}

LatticeStep make_permute(const SignedPermutation& p) {
  LatticeStep s;
  s.kind = LatticeStep::Kind::Permute;
  s.perm = p;
  return s;
}

bool coefficients_are_integers(const LatticeStep& s) {
  for (int j = 0; j < 3; ++j)
    if (!near_integer(s.coef[j])) return false;
  return true;
}

bool is_identity_step(const LatticeStep& s) {
  if (s.kind == LatticeStep::Kind::Permute) return s.perm.is_identity();
  return s.coef[0] == 0 && s.coef[1] == 0 && s.coef[2] == 0;
}

double round_half_up(double v) { return std::floor(v + 0.5); }

// Gives the linear steps offsets so that, without rounding, they compose to
// T(p) = linear (p - centre_in) + centre_out exactly. First every step is taken about centre_in
// (it fixes that point); the remaining translation centre_out - centre_in is then pushed from the
// last step towards the first: a rounding shear absorbs its own coordinate's share completely;
// an exact step (integer coefficients) or a permutation takes only the integer part, so that it
// stays exact, and passes the fraction on. Whatever reaches the front on an axis that no rounding
// shear touches becomes a constant translation step (a rounded shift with no coefficients).
std::vector<LatticeStep> assign_offsets(std::vector<LatticeStep> steps, const Vec3& centre_in,
                                        const Vec3& centre_out) {
  steps.erase(std::remove_if(steps.begin(), steps.end(), is_identity_step), steps.end());
  for (auto& s : steps) {
    if (s.kind == LatticeStep::Kind::Shear) {
      s.exact = coefficients_are_integers(s);
      s.offset = 0;
      for (int j = 0; j < 3; ++j) s.offset -= s.coef[j] * centre_in[j];
    } else {
      s.exact = true;
    }
  }
  // Real-valued translations of the permutation steps about centre_in, kept apart until rounded.
  std::vector<Vec3> perm_translation(steps.size(), Vec3{0, 0, 0});
  for (size_t i = 0; i < steps.size(); ++i) {
    if (steps[i].kind != LatticeStep::Kind::Permute) continue;
    Vec3 moved = multiply(steps[i].perm.matrix(), centre_in);
    for (int a = 0; a < 3; ++a) perm_translation[i][a] = centre_in[a] - moved[a];
  }
  Vec3 pending{centre_out[0] - centre_in[0], centre_out[1] - centre_in[1],
               centre_out[2] - centre_in[2]};
  for (size_t k = steps.size(); k-- > 0;) {
    LatticeStep& s = steps[k];
    if (s.kind == LatticeStep::Kind::Shear) {
      double dot = 0;
      for (int j = 0; j < 3; ++j) dot += s.coef[j] * pending[j];
      double wanted = s.offset + pending[s.axis] - dot;
      if (s.exact && !near_integer(wanted)) {
        s.offset = round_half_up(wanted);
        pending[s.axis] = wanted - s.offset;
      } else {
        s.offset = s.exact ? std::round(wanted) : wanted;
        pending[s.axis] = 0;
      }
    } else {
      Vec3 total;
      for (int a = 0; a < 3; ++a) total[a] = perm_translation[k][a] + pending[a];
      Vec3 rest;
      for (int a = 0; a < 3; ++a) {
        s.translation[a] = static_cast<int32_t>(round_half_up(total[a] + kIntegerSnap));
        rest[a] = total[a] - s.translation[a];
      }
      pending = multiply(transpose(s.perm.matrix()), rest);
    }
  }
  std::vector<LatticeStep> front;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(pending[a]) <= kNegligibleOffset) continue;
    LatticeStep t = make_shear(a, Vec3{0, 0, 0});
    t.offset = pending[a];
    t.exact = near_integer(t.offset);
    if (t.exact) t.offset = std::round(t.offset);
    front.push_back(t);
  }
  steps.insert(steps.begin(), front.begin(), front.end());
  // Offsets a rounding error away from a simple fraction are that fraction, so that a tie
  // (a shift of exactly k + 1/2) is decided by the rule, not by floating-point dust, and the
  // float32 and Q15.16 copies of the offset agree with the double one.
  for (auto& s : steps) {
    if (s.kind != LatticeStep::Kind::Shear) continue;
    const double scaled = s.offset * kOffsetGrid;
    if (std::abs(scaled - std::round(scaled)) < kOffsetDust * kOffsetGrid) s.offset = std::round(scaled) / kOffsetGrid;
  }
  return steps;
}

// Paeth's three shears for a rotation by `radians` in the plane of coordinates (u, v), where the
// rotation maps u to v (u' = cos u - sin v, v' = sin u + cos v): shear u by v, v by u, u by v.
void append_paeth(std::vector<LatticeStep>* steps, int u, int v, double radians, bool mirrored) {
  double half_tan = std::tan(radians / 2);
  double s = std::sin(radians);
  Vec3 outer{0, 0, 0}, middle{0, 0, 0};
  int outer_axis = u, middle_axis = v;
  if (!mirrored) {
    outer[v] = -half_tan;  // u += -tan(theta/2) v
    middle[u] = s;         // v += sin(theta) u
  } else {
    outer_axis = v;
    middle_axis = u;
    outer[u] = half_tan;  // v += tan(theta/2) u
    middle[v] = -s;       // u += -sin(theta) v
  }
  steps->push_back(make_shear(outer_axis, outer));
  steps->push_back(make_shear(middle_axis, middle));
  steps->push_back(make_shear(outer_axis, outer));
}

// An exact rotation by quarter_turns * 90 degrees about `axis` as a signed permutation.
SignedPermutation quarter_turn(int axis, int quarter_turns) {
  Mat3 m;
  double radians = quarter_turns * kPi / 2;
  if (axis == 0) m = rotation_x(radians);
  else if (axis == 1) m = rotation_y(radians);
  else m = rotation_z(radians);
  return SignedPermutation::from_matrix(m);
}

double normalise_degrees(double d) {
  double r = std::fmod(d, 360.0);
  if (r > 180) r -= 360;
  if (r <= -180) r += 360;
  return r;
}

// Rotation planes (u, v) with u -> v for rotations about x, y, z (right-handed).
constexpr int kPlaneU[3] = {1, 2, 0};
constexpr int kPlaneV[3] = {2, 0, 1};

std::vector<LatticeStep> nine_shear_steps(const EulerDegrees& angles, bool quarter_turns,
                                         bool mirrored) {
  std::vector<LatticeStep> steps;
  const double per_axis[3] = {angles.x, angles.y, angles.z};
  for (int k = 0; k < 3; ++k) {
    const int axis = angles.order == AxisOrder::XFirst ? k : 2 - k;
    double deg = normalise_degrees(per_axis[axis]);
    int turns = 0;
    if (quarter_turns) {
      // The nearest quarter turn; a tie (45, 135 degrees) turns toward 0, fewer passes and the
      // same shear size.
      turns = static_cast<int>(std::lround(deg / 90.0));
      if (std::abs(deg - 90.0 * turns) == 45.0) turns += deg > 0 ? -1 : 1;
    } else if (std::abs(deg) > 90) {
      turns = deg > 0 ? 2 : -2;
    }
    double rest = deg - 90.0 * turns;
    if (turns != 0) steps.push_back(make_permute(quarter_turn(axis, turns)));
    if (rest != 0)
      append_paeth(&steps, kPlaneU[axis], kPlaneV[axis], degrees_to_radians(rest), mirrored);
  }
  return steps;
}

// The six single-coordinate shears of U(b) L(c) U(d) in application order, in the coordinates
// of the factorised matrix.
std::vector<LatticeStep> ulu_steps(const ULU& f) {
  std::vector<LatticeStep> s;
  s.push_back(make_shear(0, Vec3{0, f.d12, f.d13}));
  s.push_back(make_shear(1, Vec3{0, 0, f.d23}));
  s.push_back(make_shear(2, Vec3{f.c31, f.c32, 0}));
  s.push_back(make_shear(1, Vec3{f.c21, 0, 0}));
  s.push_back(make_shear(0, Vec3{0, f.b12, f.b13}));
  s.push_back(make_shear(1, Vec3{0, 0, f.b23}));
  return s;
}

// Axis relabellings: sigma maps a coordinate of the factorised matrix to an original one.
const std::array<std::array<int, 3>, 6> kRelabellings = {{
    {0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};

Mat3 relabel_matrix(const std::array<int, 3>& sigma) {
  // (Q v)_i = v_sigma(i)
  Mat3 q{};
  for (int i = 0; i < 3; ++i) q[i][sigma[i]] = 1;
  return q;
}

LatticeStep relabel_step(const LatticeStep& s, const std::array<int, 3>& sigma) {
  Vec3 coef{0, 0, 0};
  for (int j = 0; j < 3; ++j) coef[sigma[j]] = s.coef[j];
  return make_shear(sigma[s.axis], coef);
}

// The factorisation divides by a31 and by a21 a32 - a22 a31; near zero it loses digits even where
// the coefficients stay small (the last column of A is implied by det A = 1, not solved for).
// Candidates with either pivot below this are not considered; the search always finds others.
constexpr double kConditionedPivot = 1e-2;
// ... and a candidate must give A back this closely.
constexpr double kConditionedResidual = 1e-13;

// The paper's choice ("we assign it to be equal to one").
constexpr double kPaperC21 = 1;

// c21 candidates: integers, so the L pass that reads them is an exact shift.
constexpr int kC21Candidates[] = {1, -1, 2, -2, 3, -3};

struct Score {
  double max_axis = std::numeric_limits<double>::infinity();
  double euclid = std::numeric_limits<double>::infinity();
  double max_coef = std::numeric_limits<double>::infinity();
  int extra = 0;  // 1 when a permutation step is needed: prefer none on ties
  // Small differences in the bound (below one hundredth of a voxel) are ties.
  static constexpr double kTie = 1e-2;
  bool operator<(const Score& o) const {
    if (std::abs(max_axis - o.max_axis) > kTie) return max_axis < o.max_axis;
    if (std::abs(euclid - o.euclid) > kTie) return euclid < o.euclid;
    if (extra != o.extra) return extra < o.extra;
    return max_coef < o.max_coef;
  }
};

Decomposition finish(ShearSequence seq, const Mat3& rotation, const Vec3& centre_in,
                     const Vec3& centre_out, std::vector<LatticeStep> linear_steps,
                     std::string choice) {
  Decomposition d;
  d.sequence = seq;
  d.target.linear = rotation;
  Vec3 rc = multiply(rotation, centre_in);
  for (int a = 0; a < 3; ++a) d.target.translation[a] = centre_out[a] - rc[a];
  d.steps = assign_offsets(std::move(linear_steps), centre_in, centre_out);
  d.choice = std::move(choice);
  return d;
}

// A rotation that maps the lattice onto itself needs no shears at all.
bool is_signed_permutation(const Mat3& m) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double v = std::abs(m[i][j]);
      if (v > kIntegerSnap && std::abs(v - 1) > kIntegerSnap) return false;
    }
  return true;
}

Decomposition ulu_conditioned(const Mat3& rotation, const Vec3& centre_in, const Vec3& centre_out) {
  if (is_signed_permutation(rotation)) {
    SignedPermutation p = SignedPermutation::from_matrix(rotation);
    return finish(ShearSequence::ULUConditioned, rotation, centre_in, centre_out,
                  {make_permute(p)}, "exact " + describe(p));
  }
  Score best;
  std::vector<LatticeStep> best_steps;
  std::string best_choice;
  const auto& rotations = cube_rotations();
  for (size_t pi = 0; pi < rotations.size(); ++pi) {
    const SignedPermutation& p = rotations[pi];
    Mat3 rest = multiply(rotation, transpose(p.matrix()));  // rotation = rest * P
    for (const auto& sigma : kRelabellings) {
      Mat3 q = relabel_matrix(sigma);
      Mat3 a = multiply(multiply(q, rest), transpose(q));  // rest = Q^T a Q
      for (int c21 : kC21Candidates) {
        ULU f;
        try {
          f = decompose_ulu(a, c21, kConditionedPivot);
        } catch (const SingularDecomposition&) {
          continue;
        }
        if (max_abs_difference(compose_ulu(f), a) > kConditionedResidual) continue;
        std::vector<LatticeStep> steps;
        if (!p.is_identity()) steps.push_back(make_permute(p));
        for (const auto& s : ulu_steps(f)) steps.push_back(relabel_step(s, sigma));
        // Scored with its offsets: an exact pass whose offset has a fraction passes it on, and
        // where no rounding pass on that axis follows, a constant rounding step has to take it.
        Decomposition trial;
        trial.steps = assign_offsets(steps, centre_in, centre_out);
        Score sc;
        Neighbourhood per_axis = neighbourhood_bound(trial, false);
        sc.max_axis = std::max({per_axis.max_abs[0], per_axis.max_abs[1], per_axis.max_abs[2]});
        if (sc.max_axis > best.max_axis + Score::kTie) continue;  // the Euclidean part cannot help
        sc.euclid = neighbourhood_bound(trial).max_euclidean;
        sc.max_coef = f.max_abs_coefficient();
        sc.extra = p.is_identity() ? 0 : 1;
        if (sc < best) {
          best = sc;
          best_steps = steps;
          std::ostringstream os;
          os << "exact " << describe(p) << " first, U L U on axes (" << "xyz"[sigma[0]]
             << "xyz"[sigma[1]] << "xyz"[sigma[2]] << "), c21 = " << c21;
          best_choice = os.str();
        }
      }
    }
  }
  if (best_steps.empty() && !std::isfinite(best.max_axis))
    throw SingularDecomposition("no conditioned U L U factorisation found (is the matrix a rotation?)");
  return finish(ShearSequence::ULUConditioned, rotation, centre_in, centre_out,
                std::move(best_steps), best_choice);
}

}  // namespace

Mat3 identity3() {
  Mat3 m{};
  for (int i = 0; i < 3; ++i) m[i][i] = 1;
  return m;
}

Mat3 multiply(const Mat3& a, const Mat3& b) {
  Mat3 m{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) m[i][j] += a[i][k] * b[k][j];
  return m;
}

Vec3 multiply(const Mat3& a, const Vec3& v) {
  Vec3 r{0, 0, 0};
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) r[i] += a[i][k] * v[k];
  return r;
}

Mat3 transpose(const Mat3& a) {
  Mat3 m{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m[i][j] = a[j][i];
  return m;
}

double determinant(const Mat3& a) {
  return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
         a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
         a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
}

double max_abs_difference(const Mat3& a, const Mat3& b) {
  double m = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m = std::max(m, std::abs(a[i][j] - b[i][j]));
  return m;
}

double degrees_to_radians(double degrees) { return degrees * kPi / 180.0; }

// Exact values at multiples of 90 degrees, so that quarter turns are signed permutations.
static void exact_sin_cos(double radians, double* s, double* c) {
  // Angles given in degrees arrive as radians with a rounding error of a few ulp.
  constexpr double kQuarterTurnSnap = 1e-14;
  double quarters = radians / (kPi / 2);
  double nearest = std::round(quarters);
  if (std::abs(quarters - nearest) < kQuarterTurnSnap) {
    int q = static_cast<int>(((static_cast<long long>(nearest) % 4) + 4) % 4);
    const double sv[4] = {0, 1, 0, -1}, cv[4] = {1, 0, -1, 0};
    *s = sv[q];
    *c = cv[q];
    return;
  }
  *s = std::sin(radians);
  *c = std::cos(radians);
}

Mat3 rotation_x(double r) {
  double s, c;
  exact_sin_cos(r, &s, &c);
  return Mat3{{{1, 0, 0}, {0, c, -s}, {0, s, c}}};
}
Mat3 rotation_y(double r) {
  double s, c;
  exact_sin_cos(r, &s, &c);
  return Mat3{{{c, 0, s}, {0, 1, 0}, {-s, 0, c}}};
}
Mat3 rotation_z(double r) {
  double s, c;
  exact_sin_cos(r, &s, &c);
  return Mat3{{{c, -s, 0}, {s, c, 0}, {0, 0, 1}}};
}

Mat3 rotation_matrix(const EulerDegrees& a) {
  const Mat3 rx = rotation_x(degrees_to_radians(a.x)), ry = rotation_y(degrees_to_radians(a.y)),
             rz = rotation_z(degrees_to_radians(a.z));
  return a.order == AxisOrder::XFirst ? multiply(rz, multiply(ry, rx)) : multiply(rx, multiply(ry, rz));
}

EulerDegrees euler_from_matrix(const Mat3& r) {
  // r = Rz(psi) Ry(phi) Rx(theta): r31 = -sin phi, r32 = cos phi sin theta, r33 = cos phi cos
  // theta, r21 = cos phi sin psi, r11 = cos phi cos psi.
  constexpr double kGimbal = 1e-12;
  EulerDegrees e;
  double sp = std::clamp(-r[2][0], -1.0, 1.0);
  double phi = std::asin(sp);
  double theta, psi;
  if (std::abs(std::cos(phi)) > kGimbal) {
    theta = std::atan2(r[2][1], r[2][2]);
    psi = std::atan2(r[1][0], r[0][0]);
  } else {
    theta = 0;
    psi = std::atan2(-r[0][1], r[1][1]);
  }
  e.x = theta * 180 / kPi;
  e.y = phi * 180 / kPi;
  e.z = psi * 180 / kPi;
  return e;
}

Shear2D decompose_2d(double a11, double a12, double a21, double a22) {
  if (a21 == 0) throw SingularDecomposition("2-D shear decomposition needs a21 != 0");
  Shear2D s;
  s.b1 = (a11 - 1) / a21;
  s.b2 = a21;
  s.b3 = (a22 - 1) / a21;
  (void)a12;  // determined by the other three through det = 1
  return s;
}

double ULU::max_abs_coefficient() const {
  return std::max({std::abs(b12), std::abs(b13), std::abs(b23), std::abs(c21), std::abs(c31),
                   std::abs(c32), std::abs(d12), std::abs(d13), std::abs(d23)});
}

ULU decompose_ulu(const Mat3& m, double c21, double tol) {
  const double a11 = m[0][0], a12 = m[0][1], a21 = m[1][0], a22 = m[1][1], a23 = m[1][2];
  const double a31 = m[2][0], a32 = m[2][1], a33 = m[2][2];
  const double minor = a21 * a32 - a22 * a31;  // = c21 c32 - a31 whatever c21 is
  if (std::abs(a31) < tol)
    throw SingularDecomposition("U L U factorisation needs a31 != 0");
  if (std::abs(minor) < tol)
    throw SingularDecomposition("U L U factorisation needs a21 a32 - a22 a31 != 0");
  if (c21 == 0) throw SingularDecomposition("U L U factorisation needs c21 != 0");
  ULU f;
  f.c21 = c21;
  // Row 3 of A is row 3 of L U(d); row 2 of A is row 2 of L U(d) plus b23 times row 3.
  f.c31 = a31;
  f.b23 = (a21 - c21) / a31;
  f.d12 = (a22 - f.b23 * a32 - 1) / c21;
  f.c32 = a32 - a31 * f.d12;
  const double m23 = a23 - f.b23 * m[2][2];
  // [c21 1; a31 c32] [d13; d23] = [m23; a33 - 1]
  f.d13 = (f.c32 * m23 - (a33 - 1)) / minor;
  f.d23 = (c21 * (a33 - 1) - a31 * m23) / minor;
  // Row 1 of A = row 1 of L U(d) + b12 row 2 + b13 row 3, first two columns; the third follows
  // from det A = 1.
  const double r1 = a11 - 1, r2 = a12 - f.d12;
  f.b12 = (r1 * a32 - a31 * r2) / minor;
  f.b13 = (c21 * r2 - (c21 * f.d12 + 1) * r1) / minor;
  return f;
}

Mat3 compose_ulu(const ULU& f) {
  Mat3 u_b{{{1, f.b12, f.b13}, {0, 1, f.b23}, {0, 0, 1}}};
  Mat3 l_c{{{1, 0, 0}, {f.c21, 1, 0}, {f.c31, f.c32, 1}}};
  Mat3 u_d{{{1, f.d12, f.d13}, {0, 1, f.d23}, {0, 0, 1}}};
  return multiply(u_b, multiply(l_c, u_d));
}

ULU decompose_ulu_as_printed_eq6(const Mat3& m, double c21) {
  const double a11 = m[0][0], a12 = m[0][1], a21 = m[1][0], a22 = m[1][1], a23 = m[1][2];
  const double a31 = m[2][0], a32 = m[2][1], a33 = m[2][2];
  const double k = a22 * a31 - a21 * a32;
  ULU f;
  f.c21 = c21;
  f.c31 = a31;
  f.c32 = (a31 - a22 * a31 + a21 * a32) / c21;
  f.d12 = (a22 - 1) / c21 + a32 / a31 - a21 * a32 / (c21 * a31);
  f.d23 = (c21 + a23 * a31 - a21 * a33) / k;
  f.d13 = a23 / c21 - (a23 * a31 + a21 * a33 - c21) / (c21 * k) + a33 / a31 - a21 * a33 / (c21 * a31);
  f.b23 = (a21 - c21) / a31;
  f.b13 = a11 / a31 - (c21 * a11 * a32 + c21 * a31 * a12 - a31) / (a31 * k);
  f.b12 = -1 / c21 + (a31 + c21 * (a12 * a31 - a11 * a32)) / (c21 * k);
  return f;
}

Mat3 SignedPermutation::matrix() const {
  Mat3 m{};
  for (int a = 0; a < 3; ++a) m[a][source[a]] = sign[a];
  return m;
}

SignedPermutation SignedPermutation::inverse() const { return from_matrix(transpose(matrix())); }

bool SignedPermutation::is_identity() const {
  for (int a = 0; a < 3; ++a)
    if (source[a] != a || sign[a] != 1) return false;
  return true;
}

SignedPermutation SignedPermutation::from_matrix(const Mat3& m) {
  SignedPermutation p;
  for (int a = 0; a < 3; ++a) {
    int found = -1;
    for (int j = 0; j < 3; ++j) {
      if (std::abs(m[a][j]) > 0.5) {
        if (found >= 0) throw std::invalid_argument("not a signed permutation matrix");
        found = j;
      }
    }
    if (found < 0) throw std::invalid_argument("not a signed permutation matrix");
    p.source[a] = found;
    p.sign[a] = m[a][found] > 0 ? 1 : -1;
  }
  return p;
}

const std::vector<SignedPermutation>& cube_rotations() {
  static const std::vector<SignedPermutation> all = [] {
    std::vector<SignedPermutation> out;
    std::array<int, 3> perm{0, 1, 2};
    do {
      for (int signs = 0; signs < 8; ++signs) {
        SignedPermutation p;
        p.source = perm;
        for (int a = 0; a < 3; ++a) p.sign[a] = (signs >> a) & 1 ? -1 : 1;
        if (determinant(p.matrix()) > 0) out.push_back(p);
      }
    } while (std::next_permutation(perm.begin(), perm.end()));
    return out;
  }();
  return all;
}

Mat3 LatticeStep::linear() const {
  if (kind == Kind::Permute) return perm.matrix();
  return shear_matrix(axis, coef);
}

const char* to_string(ShearSequence s) {
  switch (s) {
    case ShearSequence::NineShear: return "nine-shear";
    case ShearSequence::NineShearQuarterTurns: return "nine-shear-quarter";
    case ShearSequence::ULUConditioned: return "ulu";
    case ShearSequence::ULUPaper: return "ulu-paper";
  }
  return "?";
}

bool parse_shear_sequence(const std::string& t, ShearSequence* out) {
  for (ShearSequence s : {ShearSequence::NineShear, ShearSequence::NineShearQuarterTurns,
                          ShearSequence::ULUConditioned, ShearSequence::ULUPaper}) {
    if (t == to_string(s)) {
      *out = s;
      return true;
    }
  }
  return false;
}

Vec3 Affine::apply(const Vec3& p) const {
  Vec3 r = multiply(linear, p);
  for (int a = 0; a < 3; ++a) r[a] += translation[a];
  return r;
}

Affine Affine::inverse() const {
  Affine inv;
  inv.linear = transpose(linear);
  Vec3 t = multiply(inv.linear, translation);
  for (int a = 0; a < 3; ++a) inv.translation[a] = -t[a];
  return inv;
}

int Decomposition::rounded_steps() const {
  int n = 0;
  for (const auto& s : steps)
    if (s.kind == LatticeStep::Kind::Shear && !s.exact) ++n;
  return n;
}

double Decomposition::max_abs_coefficient() const {
  double m = 0;
  for (const auto& s : steps)
    if (s.kind == LatticeStep::Kind::Shear)
      for (double c : s.coef) m = std::max(m, std::abs(c));
  return m;
}

Affine Decomposition::compose() const {
  Affine total;
  for (const auto& s : steps) {
    Affine step;
    step.linear = s.linear();
    if (s.kind == LatticeStep::Kind::Shear) {
      step.translation[s.axis] = s.offset;
    } else {
      for (int a = 0; a < 3; ++a) step.translation[a] = s.translation[a];
    }
    Affine next;
    next.linear = multiply(step.linear, total.linear);
    next.translation = step.apply(total.translation);
    total = next;
  }
  return total;
}

Decomposition decompose_nine_shear(const EulerDegrees& angles, const Vec3& centre_in,
                                   const Vec3& centre_out, bool quarter_turns, bool mirrored) {
  std::string choice = "Paeth per axis";
  if (quarter_turns) choice += ", quarter turns first";
  if (mirrored) choice += ", mirrored pairs";
  return finish(quarter_turns ? ShearSequence::NineShearQuarterTurns : ShearSequence::NineShear,
                rotation_matrix(angles), centre_in, centre_out,
                nine_shear_steps(angles, quarter_turns, mirrored), choice);
}

Decomposition decompose_rotation(const EulerDegrees& angles, const Vec3& centre_in,
                                 const Vec3& centre_out, ShearSequence sequence) {
  Mat3 r = rotation_matrix(angles);
  switch (sequence) {
    case ShearSequence::NineShear:
    case ShearSequence::NineShearQuarterTurns:
      return decompose_nine_shear(angles, centre_in, centre_out,
                                  sequence == ShearSequence::NineShearQuarterTurns, false);
    case ShearSequence::ULUConditioned:
      return ulu_conditioned(r, centre_in, centre_out);
    case ShearSequence::ULUPaper:
      return finish(sequence, r, centre_in, centre_out, ulu_steps(decompose_ulu(r, kPaperC21)),
                    "c21 = 1 (EQ 5)");
  }
  throw std::invalid_argument("unknown shear sequence");
}

bool is_rotation(const Mat3& r, double tolerance) {
  return max_abs_difference(multiply(transpose(r), r), identity3()) <= tolerance &&
         std::abs(determinant(r) - 1) <= tolerance;
}

Decomposition decompose_rotation(const Mat3& rotation, const Vec3& centre_in,
                                 const Vec3& centre_out, ShearSequence sequence) {
  if (!is_rotation(rotation, kRotationTolerance))
    throw std::invalid_argument("not a rotation matrix (R^T R != I or det R != 1)");
  if (sequence == ShearSequence::ULUConditioned) return ulu_conditioned(rotation, centre_in, centre_out);
  if (sequence == ShearSequence::ULUPaper)
    return finish(sequence, rotation, centre_in, centre_out,
                  ulu_steps(decompose_ulu(rotation, kPaperC21)), "c21 = 1 (EQ 5)");
  Decomposition d = decompose_rotation(euler_from_matrix(rotation), centre_in, centre_out, sequence);
  d.target.linear = rotation;
  Vec3 rc = multiply(rotation, centre_in);
  for (int a = 0; a < 3; ++a) d.target.translation[a] = centre_out[a] - rc[a];
  return d;
}

// floor(s + 1/2) - s lies in (-1/2, 1/2].
constexpr double kMaxRoundingError = 0.5;

Neighbourhood neighbourhood_bound(const Decomposition& d, bool euclidean) {
  Mat3 before_inverse = identity3();  // inverse of the linear part of the steps so far
  std::vector<Vec3> carried;           // each rounding error, carried back to object space
  for (const auto& s : d.steps) {
    if (s.kind == LatticeStep::Kind::Shear && !s.exact) {
      Vec3 g{before_inverse[0][s.axis], before_inverse[1][s.axis], before_inverse[2][s.axis]};
      carried.push_back(g);
    }
    before_inverse = multiply(before_inverse, inverse_of_step(s));
  }
  Neighbourhood nb;
  for (const auto& g : carried)
    for (int a = 0; a < 3; ++a) nb.max_abs[a] += kMaxRoundingError * std::abs(g[a]);
  if (!euclidean) return nb;
  // The Euclidean maximum over the box of rounding errors sits at a vertex.
  const size_t k = carried.size();
  double best = 0;
  for (uint32_t signs = 0; signs < (1u << k); ++signs) {
    Vec3 e{0, 0, 0};
    for (size_t i = 0; i < k; ++i) {
      double sgn = (signs >> i) & 1 ? -kMaxRoundingError : kMaxRoundingError;
      for (int a = 0; a < 3; ++a) e[a] += sgn * carried[i][a];
    }
    best = std::max(best, std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]));
  }
  nb.max_euclidean = best;
  return nb;
}

}  // namespace mpsim::volren
