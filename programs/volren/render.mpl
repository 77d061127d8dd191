// CONFIGURATION: the front end replaces this first line with the constants listed below.
// The permutation-warping volume renderer of Wittenbrink and Somani, on the simulated MasPar.
//
// The front end (`mpsim render`, programs/volren/frontend) prepends the configuration constants
// below, loads the volume and the frame's parameters into the extern variables, runs this
// program and reads the results back. The arithmetic is programs/volren/ARITHMETIC.md's, step by
// step, so that the image equals the host golden model's bit for bit.
//
// Virtualisation (the paper's slice and dice): the volume is cut into PX x PY x PZ subcubes of
// J x I x K voxels, one per PE; PE (s, r, t) owns object voxels [sJ, sJ+J) x [rI, rI+I) x
// [tK, tK+K) and, after the warp, the screen samples of the same box in screen space. Each PE
// keeps its subcube plus an overlap (OVL below, OVH above on every axis) so that resampling
// reads local memory only. Where PE (s, r, t) sits on the grid is the front end's choice (the
// cluster mapping): iproc = map_s[s] + map_r[r] + map_t[t].
//
// Configuration constants (prepended):
//   NX NY NZ          the volume            SX SY SZ   the screen box
//   PX PY PZ          processor divisions   J I K      the subcube
//   OVL OVH           overlap below, above  MAXSTEPS   room for the permutation's steps
//   RX RY RZ          the permutation warp's edge ring on each axis (0: none; golden.h EdgeRing)
//   FIXED8            0: float32, 1: 8-bit data with fixed point
//   FILTER            0: FOH (permutation warp, trilinear), 1: ZOH (backward, nearest),
//                     2: multipass (Paeth's shears, each pass resampled linearly along its axis)
//   BX0 BY0 BZ0       multipass: the box B that holds every intermediate grid: its low corner,
//   BXN BYN BZN       its size, and the part of it each PE holds (the same processor grid)
//   BJ BI BK
//   COMPOSITE         0: over, 1: maximum intensity
//   PPS_IN_FRAME      1: the frame's timer includes PPS
//   PPS_ON_HOST       1: the front end has loaded obj_a/obj_i from the golden model's PPS
//                     (bit-exact with pps() below), so the machine skips pps()
//   RAYS              J x I rounded up to a power of two (compositing halves it exactly)
//   DENS16            1: the density is 16-bit data, 0: 8-bit
//   WARP_DATA         1: warp the data itself (no shading: opacity = the sample's value,
//                     intensity 0), for the filter-error study of the paper's section 4
//   LOCAL_FOH         1: in the permutation warp, a sample whose PE is its own is stored locally
//                     and a router operation no PE needs is skipped (the identity view then
//                     communicates nothing); LOCAL_ZOH the same for the backward fetches

const int EX = J + OVL + OVH;       // the extended (overlapped) object box
const int EY = I + OVL + OVH;
const int EZ = K + OVL + OVH;
const int EXY = EX * EY;
const int EXT = EXY * EZ;
const int DX = EX + 2;              // density: one more voxel each side for the gradient
const int DY = EY + 2;
const int DZ = EZ + 2;
const int DXY = DX * DY;
const int DEN = DXY * DZ;
const int SUB = J * I * K;          // screen samples per PE
// Each variant keeps only its own arrays (the other's are one element): PE memory is what
// decides the largest volume a machine renders.
const int EXTF = EXT - FIXED8 * (EXT - 1);       // float32 opacity and intensity
const int EXT8 = 1 + FIXED8 * (EXT - 1);         // fixed8 ones
const int SUBF = SUB - FIXED8 * (SUB - 1);
const int SUB8 = 1 + FIXED8 * (SUB - 1);
const int DEN16 = 1 + DENS16 * (DEN - 1);        // the density, in the data's own width
const int DEN8 = DEN - DENS16 * (DEN - 1);
const int COLS = J * I;             // rays per PE (screen columns of its subcube)
// The rays a PE composites, padded with identity rays (E = 0, T = 1: combining with one
// changes nothing, exactly) to a power of two, so that every halving splits evenly.

const int BSUB = (1 + (FILTER == 2) * (BJ * BI * BK - 1));   // multipass: B's samples per PE

// ---- loaded by the front end
extern plural int my_s, my_r, my_t;                          // this PE's subcube
extern plural int map_s[PX], map_r[PY], map_t[PZ];           // subcube -> iproc, summed
extern plural unsigned short dens16[DEN16];                  // density (16-bit data), 0 outside the volume
extern plural unsigned char dens8[DEN8];                     // density (8-bit data)

extern int nsteps;                                           // the permutation M, first to last
extern int st_perm[MAXSTEPS], st_axis[MAXSTEPS], st_u[MAXSTEPS], st_v[MAXSTEPS];
extern float st_cu[MAXSTEPS], st_cv[MAXSTEPS], st_off[MAXSTEPS];      // float32 shears
extern int st_qu[MAXSTEPS], st_qv[MAXSTEPS], st_qoff[MAXSTEPS];       // fixed8 shears (Q16)
extern int st_src[MAXSTEPS * 3], st_sign[MAXSTEPS * 3], st_tr[MAXSTEPS * 3];  // permutations
extern float minv[9], cen[3], rc[3];                         // T^-1(p') = minv (p' - cen) + rc
extern int m15[9], c2[3], r16[3];                            // the same in fixed point
extern float ramp_x[8], ramp_y[8];                           // ramps: density at 0, gradient at 4
extern int ramp_n[2], use_gradient;
extern float ambient, diffuse, specular, light[3], half[3];
extern int spec_exp;

// ---- results the front end reads back
plural float obj_a[EXTF], obj_i[EXTF];     // PPS: opacity and intensity of the extended box
plural unsigned char obj_a8[EXT8], obj_i8[EXT8];
plural float scr_a[SUBF], scr_i[SUBF];     // the warped screen subcube
plural unsigned char scr_a8[SUB8], scr_i8[SUB8];
plural float segE[RAYS], segT[RAYS];       // compositing: this PE's partial rays
plural float inE[RAYS], inT[RAYS];         //   and its partner's, received
plural int qE[RAYS], qT[RAYS], qinE[RAYS], qinT[RAYS];   // the same in Q1.15
plural int out_base, out_count;            // the rays this PE holds at the end
plural float cur_a[BSUB], cur_i[BSUB], nxt_a[BSUB], nxt_i[BSUB];   // multipass: the grid, before and after a pass
plural int my_sent, my_dropped;           // warp: samples sent, and dropped outside the screen
int sent, dropped;
double t_pps, t_warp, t_frame;

// Scratch results of the resampling functions (a function returns one value; these are two).
plural float res_a, res_i;

// ------------------------------------------------------------------------------------- PPS

// A piecewise linear ramp through (ramp_x, ramp_y)[base .. base+n), constant beyond its ends;
// the first segment with x_i <= x < x_(i+1) (ARITHMETIC.md, "Ramps").
plural float ramp(plural float x, int base, int n) {
  plural float y = ramp_y[base + n - 1];
  if (x <= ramp_x[base]) {
    y = ramp_y[base];
  } else if (x < ramp_x[base + n - 1]) {
    plural int found = 0;
    int i;
    for (i = 0; i < n - 1; i++) {
      float x0 = ramp_x[base + i], x1 = ramp_x[base + i + 1];
      float y0 = ramp_y[base + i], y1 = ramp_y[base + i + 1];
      if (!found && x >= x0 && x < x1) {
        plural float t = (x - x0) / (x1 - x0);
        y = y0 + t * (y1 - y0);
        found = 1;
      }
    }
  }
  return y;
}

// Gradient, classification and shading of every voxel of the extended box (the overlap is
// computed on every PE that holds it, rather than exchanged: PPS is outside the paper's timed
// frame). Voxels outside the volume are 0, as the golden model reads them.
// The density at index d of the density box, as float (integer data converts exactly).
plural float density(int d) {
  plural float v;
  if (DENS16) v = (float)dens16[d]; else v = (float)dens8[d];
  return v;
}

void pps() {
  int x, y, z;
  for (z = 0; z < EZ; z++) {
    for (y = 0; y < EY; y++) {
      for (x = 0; x < EX; x++) {
        int d = ((z + 1) * DY + (y + 1)) * DX + (x + 1);
        int e = (z * EY + y) * EX + x;
        plural int gx0 = my_s * J + x - OVL, gy0 = my_r * I + y - OVL, gz0 = my_t * K + z - OVL;
        plural float alpha = 0.0f, intensity = 0.0f;
        if (WARP_DATA) {
          if (gx0 >= 0 && gx0 < NX && gy0 >= 0 && gy0 < NY && gz0 >= 0 && gz0 < NZ) alpha = density(d);
        } else if (gx0 >= 0 && gx0 < NX && gy0 >= 0 && gy0 < NY && gz0 >= 0 && gz0 < NZ) {
          plural float gx = (density(d + 1) - density(d - 1)) * 0.5f;
          plural float gy = (density(d + DX) - density(d - DX)) * 0.5f;
          plural float gz = (density(d + DXY) - density(d - DXY)) * 0.5f;
          plural float mag = sqrt((gx * gx + gy * gy) + gz * gz);
          alpha = ramp(density(d), 0, ramp_n[0]);
          if (use_gradient) alpha = alpha * ramp(mag, 4, ramp_n[1]);
          plural float nx = 0.0f, ny = 0.0f, nz = 0.0f;
          if (mag > 0.0f) {
            plural float inv = 1.0f / mag;
            nx = -gx * inv;
            ny = -gy * inv;
            nz = -gz * inv;
          }
          plural float dl = (nx * light[0] + ny * light[1]) + nz * light[2];
          plural float dh = (nx * half[0] + ny * half[1]) + nz * half[2];
          plural float ndl = 0.0f, ndh = 0.0f;
          if (dl > 0.0f) ndl = dl;            // max(0, dl) as std::max(0.0f, dl)
          if (dh > 0.0f) ndh = dh;
          plural float power = 1.0f;
          if (spec_exp > 0) power = ndh;
          int k;
          for (k = 2; k <= spec_exp; k++) power = power * ndh;
          intensity = ambient + diffuse * ndl;
          intensity = intensity + specular * power;
          if (intensity > 1.0f) intensity = 1.0f;   // min(intensity, 1) as std::min
        }
        if (FIXED8) {
          obj_a8[e] = floor(alpha * 255.0f + 0.5f);
          obj_i8[e] = floor(intensity * 255.0f + 0.5f);
        } else {
          obj_a[e] = alpha;
          obj_i[e] = intensity;
        }
      }
    }
  }
}

// ------------------------------------------------------------------------------------- warps

// Trilinear resampling of opacity and intensity at the footprint whose low corner is `idx` in
// the extended box, weights (fx, fy, fz): ARITHMETIC.md "Trilinear", Float32.
void trilinear(plural int idx, plural float fx, plural float fy, plural float fz) {
  plural float v000 = obj_a[idx], v100 = obj_a[idx + 1];
  plural float v010 = obj_a[idx + EX], v110 = obj_a[idx + EX + 1];
  plural float v001 = obj_a[idx + EXY], v101 = obj_a[idx + EXY + 1];
  plural float v011 = obj_a[idx + EXY + EX], v111 = obj_a[idx + EXY + EX + 1];
  plural float c00 = v000 + fx * (v100 - v000);
  plural float c10 = v010 + fx * (v110 - v010);
  plural float c01 = v001 + fx * (v101 - v001);
  plural float c11 = v011 + fx * (v111 - v011);
  plural float c0 = c00 + fy * (c10 - c00);
  plural float c1 = c01 + fy * (c11 - c01);
  res_a = c0 + fz * (c1 - c0);
  v000 = obj_i[idx]; v100 = obj_i[idx + 1];
  v010 = obj_i[idx + EX]; v110 = obj_i[idx + EX + 1];
  v001 = obj_i[idx + EXY]; v101 = obj_i[idx + EXY + 1];
  v011 = obj_i[idx + EXY + EX]; v111 = obj_i[idx + EXY + EX + 1];
  c00 = v000 + fx * (v100 - v000);
  c10 = v010 + fx * (v110 - v010);
  c01 = v001 + fx * (v101 - v001);
  c11 = v011 + fx * (v111 - v011);
  c0 = c00 + fy * (c10 - c00);
  c1 = c01 + fy * (c11 - c01);
  res_i = c0 + fz * (c1 - c0);
}

// The fixed-point variant: a + (((b - a) f + 128) >> 8) with 8-bit weights.
plural int lerpq(plural int a, plural int b, plural int f) { return a + (((b - a) * f + 128) >> 8); }

void trilinear_q(plural int idx, plural int fx, plural int fy, plural int fz) {
  plural int c00 = lerpq(obj_a8[idx], obj_a8[idx + 1], fx);
  plural int c10 = lerpq(obj_a8[idx + EX], obj_a8[idx + EX + 1], fx);
  plural int c01 = lerpq(obj_a8[idx + EXY], obj_a8[idx + EXY + 1], fx);
  plural int c11 = lerpq(obj_a8[idx + EXY + EX], obj_a8[idx + EXY + EX + 1], fx);
  plural int c0 = lerpq(c00, c10, fy);
  plural int c1 = lerpq(c01, c11, fy);
  res_a = lerpq(c0, c1, fz);
  c00 = lerpq(obj_i8[idx], obj_i8[idx + 1], fx);
  c10 = lerpq(obj_i8[idx + EX], obj_i8[idx + EX + 1], fx);
  c01 = lerpq(obj_i8[idx + EXY], obj_i8[idx + EXY + 1], fx);
  c11 = lerpq(obj_i8[idx + EXY + EX], obj_i8[idx + EXY + EX + 1], fx);
  c0 = lerpq(c00, c10, fy);
  c1 = lerpq(c01, c11, fy);
  res_i = lerpq(c0, c1, fz);
}

// The PE that owns screen (or object) sample (x, y, z), and where in its subcube it lives.
// (Unsigned: the coordinates are never negative here, and a division by a power of two is then
// a shift for the optimising compiler; the general -O0 build divides.)
plural int owner(plural unsigned int x, plural unsigned int y, plural unsigned int z) {
  return map_s[x / J] + map_r[y / I] + map_t[z / K];
}
plural int sub_slot(plural unsigned int x, plural unsigned int y, plural unsigned int z) {
  return ((z % K) * I + (y % I)) * J + (x % J);
}

// A ring point's reconstruction footprint touches the volume (elsewhere its sample is 0, and
// the footprint may lie outside this PE's extended box).
plural int touches(plural int x0, plural int y0, plural int z0) {
  return x0 >= -1 && x0 < NX && y0 >= -1 && y0 < NY && z0 >= -1 && z0 < NZ;
}

// The permutation warp of one ring point q (outside the volume; the front end's EdgeRing), held by
// this PE: warp_foh's step for a voxel, sent only where its footprint touches the volume, and
// never counted as dropped. (The
// voxels' own loop keeps the step inline: as a call it costs the optimised frame some 14%.)
void warp_ring_point(plural int q0, plural int q1, plural int q2) {
  int n;
  plural int ox = my_s * J, oy = my_r * I, oz = my_t * K;
  // p' = M(q): the steps in order, each a signed permutation or a rounded shear.
  plural int p0 = q0, p1 = q1, p2 = q2;
  for (n = 0; n < nsteps; n++) {
    if (st_perm[n]) {
      plural int a0 = p0, a1 = p1, a2 = p2;
      plural int s0 = a0, s1 = a0, s2 = a0;
      if (st_src[3 * n] == 1) s0 = a1; if (st_src[3 * n] == 2) s0 = a2;
      if (st_src[3 * n + 1] == 1) s1 = a1; if (st_src[3 * n + 1] == 2) s1 = a2;
      if (st_src[3 * n + 2] == 1) s2 = a1; if (st_src[3 * n + 2] == 2) s2 = a2;
      p0 = st_sign[3 * n] * s0 + st_tr[3 * n];
      p1 = st_sign[3 * n + 1] * s1 + st_tr[3 * n + 1];
      p2 = st_sign[3 * n + 2] * s2 + st_tr[3 * n + 2];
    } else {
      plural int pu = p0, pv = p0;
      if (st_u[n] == 1) pu = p1; if (st_u[n] == 2) pu = p2;
      if (st_v[n] == 1) pv = p1; if (st_v[n] == 2) pv = p2;
      plural int shift;
      if (FIXED8) {
        plural int sq = st_qu[n] * pu + st_qv[n] * pv + st_qoff[n];
        shift = (sq + 32768) >> 16;
      } else {
        plural float cu = st_cu[n] * (float)pu;
        plural float cv = st_cv[n] * (float)pv;
        plural float s = cu + cv;
        s = s + st_off[n];
        shift = (int)floor(s + 0.5f);
      }
      if (st_axis[n] == 0) p0 = p0 + shift;
      if (st_axis[n] == 1) p1 = p1 + shift;
      if (st_axis[n] == 2) p2 = p2 + shift;
    }
  }
  if (p0 >= 0 && p0 < SX && p1 >= 0 && p1 < SY && p2 >= 0 && p2 < SZ) {
    // T^-1(p'), then the trilinear footprint in the local extended box.
    plural int x0, y0, z0, idx, reach;
    if (FIXED8) {
      plural int h0 = 2 * p0 - c2[0], h1 = 2 * p1 - c2[1], h2 = 2 * p2 - c2[2];
      plural int r0 = m15[0] * h0 + m15[1] * h1 + m15[2] * h2 + r16[0];
      plural int r1 = m15[3] * h0 + m15[4] * h1 + m15[5] * h2 + r16[1];
      plural int r2 = m15[6] * h0 + m15[7] * h1 + m15[8] * h2 + r16[2];
      x0 = r0 >> 16; y0 = r1 >> 16; z0 = r2 >> 16;
      plural int fx = (r0 >> 8) & 255, fy = (r1 >> 8) & 255, fz = (r2 >> 8) & 255;
      reach = touches(x0, y0, z0);
      if (reach) {
        idx = ((z0 - oz + OVL) * EY + (y0 - oy + OVL)) * EX + (x0 - ox + OVL);
        trilinear_q(idx, fx, fy, fz);
      }
    } else {
      plural float d0 = (float)p0 - cen[0], d1 = (float)p1 - cen[1], d2 = (float)p2 - cen[2];
      plural float acc;
      acc = minv[0] * d0; acc = acc + minv[1] * d1; acc = acc + minv[2] * d2;
      plural float r0 = acc + rc[0];
      acc = minv[3] * d0; acc = acc + minv[4] * d1; acc = acc + minv[5] * d2;
      plural float r1 = acc + rc[1];
      acc = minv[6] * d0; acc = acc + minv[7] * d1; acc = acc + minv[8] * d2;
      plural float r2 = acc + rc[2];
      plural float bx = floor(r0), by = floor(r1), bz = floor(r2);
      x0 = (int)bx; y0 = (int)by; z0 = (int)bz;
      plural float fx = r0 - bx, fy = r1 - by, fz = r2 - bz;
      reach = touches(x0, y0, z0);
      if (reach) {
        idx = ((z0 - oz + OVL) * EY + (y0 - oy + OVL)) * EX + (x0 - ox + OVL);
        trilinear(idx, fx, fy, fz);
      }
    }
    if (reach) {
      plural int dest = owner(p0, p1, p2), slot = sub_slot(p0, p1, p2);
      if (LOCAL_FOH && dest == iproc) {
        if (FIXED8) { scr_a8[slot] = (unsigned char)res_a; scr_i8[slot] = (unsigned char)res_i; }
        else { scr_a[slot] = res_a; scr_i[slot] = res_i; }
      } else {
        if (!LOCAL_FOH || globalor(1)) {
          if (FIXED8) {
            router[dest].scr_a8[slot] = (unsigned char)res_a;
            router[dest].scr_i8[slot] = (unsigned char)res_i;
          } else {
            router[dest].scr_a[slot] = res_a;
            router[dest].scr_i[slot] = res_i;
          }
        }
      }
      my_sent++;
    }
  }
}

// The edge ring (RX, RY, RZ deep on each side; 0: none): every lattice point outside the volume
// and inside the ring, sent by the PE whose subcube is nearest it (its coordinates clamped to the
// PEs' box). In three parts, so that no point comes twice: outside the volume in x; inside in x
// and outside in y; inside in x and y and outside in z. A part's two sides run at once, on
// different PEs, unless the PEs at the low face may also hold the high side.
const int XSIDES = 1 + (PX == 1 || NX < J);
const int YSIDES = 1 + (PY == 1 || NY < I);
const int ZSIDES = 1 + (PZ == 1 || NZ < K);

// Coordinate rr of a ring side: below the volume (-1 - rr) or above it (n + rr). With one pass
// for both sides, the PEs at the low face take the low side.
plural int ring_coord(int rr, int side, int sides, int n, plural int at_low) {
  plural int q = n + rr;
  if (sides == 2) {
    if (side == 0) q = -1 - rr;
  } else if (at_low) {
    q = -1 - rr;
  }
  return q;
}
// Whether this PE holds coordinate q of an axis of `size`-voxel subcubes on `procs` PEs, `mine`
// being its own subcube there.
plural int holds(plural int q, int size, int procs, plural int mine) {
  plural int c = q;
  if (c < 0) c = 0;
  if (c >= size * procs) c = size * procs - 1;
  return c / size == mine;
}

void warp_ring() {
  int rr, side, a, b;
  plural int ox = my_s * J, oy = my_r * I, oz = my_t * K;
  for (side = 0; side < XSIDES; side++)
    for (rr = 0; rr < RX; rr++)
      for (b = -RZ; b < K + RZ; b++)
        for (a = -RY; a < I + RY; a++) {
          plural int q0 = ring_coord(rr, side, XSIDES, NX, my_s == 0), q1 = oy + a, q2 = oz + b;
          if (holds(q0, J, PX, my_s) && holds(q1, I, PY, my_r) && holds(q2, K, PZ, my_t) &&
              q1 >= -RY && q1 < NY + RY && q2 >= -RZ && q2 < NZ + RZ)
            warp_ring_point(q0, q1, q2);
        }
  for (side = 0; side < YSIDES; side++)
    for (rr = 0; rr < RY; rr++)
      for (b = -RZ; b < K + RZ; b++)
        for (a = 0; a < J; a++) {
          plural int q0 = ox + a, q1 = ring_coord(rr, side, YSIDES, NY, my_r == 0), q2 = oz + b;
          if (q0 < NX && holds(q1, I, PY, my_r) && holds(q2, K, PZ, my_t) && q2 >= -RZ && q2 < NZ + RZ)
            warp_ring_point(q0, q1, q2);
        }
  for (side = 0; side < ZSIDES; side++)
    for (rr = 0; rr < RZ; rr++)
      for (b = 0; b < I; b++)
        for (a = 0; a < J; a++) {
          plural int q0 = ox + a, q1 = oy + b, q2 = ring_coord(rr, side, ZSIDES, NZ, my_t == 0);
          if (q0 < NX && q1 < NY && holds(q2, K, PZ, my_t)) warp_ring_point(q0, q1, q2);
        }
}

void warp_foh() {
  int j, i, k, n;
  plural int ox = my_s * J, oy = my_r * I, oz = my_t * K;
  my_sent = 0;
  my_dropped = 0;
  for (k = 0; k < K; k++) {
    for (i = 0; i < I; i++) {
      for (j = 0; j < J; j++) {
        plural int q0 = ox + j, q1 = oy + i, q2 = oz + k;
        if (q0 < NX && q1 < NY && q2 < NZ) {
          // p' = M(q): the steps in order, each a signed permutation or a rounded shear.
          plural int p0 = q0, p1 = q1, p2 = q2;
          for (n = 0; n < nsteps; n++) {
            if (st_perm[n]) {
              plural int a0 = p0, a1 = p1, a2 = p2;
              plural int s0 = a0, s1 = a0, s2 = a0;
              if (st_src[3 * n] == 1) s0 = a1; if (st_src[3 * n] == 2) s0 = a2;
              if (st_src[3 * n + 1] == 1) s1 = a1; if (st_src[3 * n + 1] == 2) s1 = a2;
              if (st_src[3 * n + 2] == 1) s2 = a1; if (st_src[3 * n + 2] == 2) s2 = a2;
              p0 = st_sign[3 * n] * s0 + st_tr[3 * n];
              p1 = st_sign[3 * n + 1] * s1 + st_tr[3 * n + 1];
              p2 = st_sign[3 * n + 2] * s2 + st_tr[3 * n + 2];
            } else {
              plural int pu = p0, pv = p0;
              if (st_u[n] == 1) pu = p1; if (st_u[n] == 2) pu = p2;
              if (st_v[n] == 1) pv = p1; if (st_v[n] == 2) pv = p2;
              plural int shift;
              if (FIXED8) {
                plural int sq = st_qu[n] * pu + st_qv[n] * pv + st_qoff[n];
                shift = (sq + 32768) >> 16;
              } else {
                plural float cu = st_cu[n] * (float)pu;
                plural float cv = st_cv[n] * (float)pv;
                plural float s = cu + cv;
                s = s + st_off[n];
                shift = (int)floor(s + 0.5f);
              }
              if (st_axis[n] == 0) p0 = p0 + shift;
              if (st_axis[n] == 1) p1 = p1 + shift;
              if (st_axis[n] == 2) p2 = p2 + shift;
            }
          }
          if (p0 >= 0 && p0 < SX && p1 >= 0 && p1 < SY && p2 >= 0 && p2 < SZ) {
            // T^-1(p'), then the trilinear footprint in the local extended box.
            plural int x0, y0, z0, idx;
            if (FIXED8) {
              plural int h0 = 2 * p0 - c2[0], h1 = 2 * p1 - c2[1], h2 = 2 * p2 - c2[2];
              plural int r0 = m15[0] * h0 + m15[1] * h1 + m15[2] * h2 + r16[0];
              plural int r1 = m15[3] * h0 + m15[4] * h1 + m15[5] * h2 + r16[1];
              plural int r2 = m15[6] * h0 + m15[7] * h1 + m15[8] * h2 + r16[2];
              x0 = r0 >> 16; y0 = r1 >> 16; z0 = r2 >> 16;
              plural int fx = (r0 >> 8) & 255, fy = (r1 >> 8) & 255, fz = (r2 >> 8) & 255;
              idx = ((z0 - oz + OVL) * EY + (y0 - oy + OVL)) * EX + (x0 - ox + OVL);
              trilinear_q(idx, fx, fy, fz);
            } else {
              plural float d0 = (float)p0 - cen[0], d1 = (float)p1 - cen[1], d2 = (float)p2 - cen[2];
              plural float acc;
              acc = minv[0] * d0; acc = acc + minv[1] * d1; acc = acc + minv[2] * d2;
              plural float r0 = acc + rc[0];
              acc = minv[3] * d0; acc = acc + minv[4] * d1; acc = acc + minv[5] * d2;
              plural float r1 = acc + rc[1];
              acc = minv[6] * d0; acc = acc + minv[7] * d1; acc = acc + minv[8] * d2;
              plural float r2 = acc + rc[2];
              plural float bx = floor(r0), by = floor(r1), bz = floor(r2);
              x0 = (int)bx; y0 = (int)by; z0 = (int)bz;
              plural float fx = r0 - bx, fy = r1 - by, fz = r2 - bz;
              idx = ((z0 - oz + OVL) * EY + (y0 - oy + OVL)) * EX + (x0 - ox + OVL);
              trilinear(idx, fx, fy, fz);
            }
            plural int dest = owner(p0, p1, p2), slot = sub_slot(p0, p1, p2);
            if (LOCAL_FOH && dest == iproc) {
              if (FIXED8) { scr_a8[slot] = (unsigned char)res_a; scr_i8[slot] = (unsigned char)res_i; }
              else { scr_a[slot] = res_a; scr_i[slot] = res_i; }
            } else {
              if (!LOCAL_FOH || globalor(1)) {
                if (FIXED8) {
                  router[dest].scr_a8[slot] = (unsigned char)res_a;
                  router[dest].scr_i8[slot] = (unsigned char)res_i;
                } else {
                  router[dest].scr_a[slot] = res_a;
                  router[dest].scr_i[slot] = res_i;
                }
              }
            }
            my_sent++;
          } else {
            my_dropped++;
          }
        }
      }
    }
  }
  if (RX + RY + RZ > 0) warp_ring();
}

// The backward zero order hold: every screen sample fetches the object voxel nearest T^-1(p')
// through the router, from whichever PE owns it (general communication: conflicts happen).
void warp_zoh() {
  int j, i, k;
  plural int ox = my_s * J, oy = my_r * I, oz = my_t * K;
  for (k = 0; k < K; k++) {
    for (i = 0; i < I; i++) {
      for (j = 0; j < J; j++) {
        int slot = (k * I + i) * J + j;
        plural int p0 = ox + j, p1 = oy + i, p2 = oz + k;
        plural int n0, n1, n2;
        if (FIXED8) {
          plural int h0 = 2 * p0 - c2[0], h1 = 2 * p1 - c2[1], h2 = 2 * p2 - c2[2];
          n0 = (m15[0] * h0 + m15[1] * h1 + m15[2] * h2 + r16[0] + 32768) >> 16;
          n1 = (m15[3] * h0 + m15[4] * h1 + m15[5] * h2 + r16[1] + 32768) >> 16;
          n2 = (m15[6] * h0 + m15[7] * h1 + m15[8] * h2 + r16[2] + 32768) >> 16;
        } else {
          plural float d0 = (float)p0 - cen[0], d1 = (float)p1 - cen[1], d2 = (float)p2 - cen[2];
          plural float acc;
          acc = minv[0] * d0; acc = acc + minv[1] * d1; acc = acc + minv[2] * d2;
          n0 = (int)floor((acc + rc[0]) + 0.5f);
          acc = minv[3] * d0; acc = acc + minv[4] * d1; acc = acc + minv[5] * d2;
          n1 = (int)floor((acc + rc[1]) + 0.5f);
          acc = minv[6] * d0; acc = acc + minv[7] * d1; acc = acc + minv[8] * d2;
          n2 = (int)floor((acc + rc[2]) + 0.5f);
        }
        plural float a = 0.0f, v = 0.0f;
        plural int a8 = 0, v8 = 0;
        if (p0 < SX && p1 < SY && p2 < SZ && n0 >= 0 && n0 < NX && n1 >= 0 && n1 < NY && n2 >= 0 && n2 < NZ) {
          // The owner holds the voxel at its own subcube's place in its extended box.
          plural int src = owner(n0, n1, n2);
          plural int e = (((unsigned int)n2 % K + OVL) * EY + ((unsigned int)n1 % I + OVL)) * EX + ((unsigned int)n0 % J + OVL);
          if (LOCAL_ZOH && src == iproc) {
            if (FIXED8) { a8 = obj_a8[e]; v8 = obj_i8[e]; } else { a = obj_a[e]; v = obj_i[e]; }
          } else {
            if (!LOCAL_ZOH || globalor(1)) {
              if (FIXED8) {
                a8 = router[src].obj_a8[e];
                v8 = router[src].obj_i8[e];
              } else {
                a = router[src].obj_a[e];
                v = router[src].obj_i[e];
              }
            }
          }
        }
        if (FIXED8) {
          scr_a8[slot] = a8;
          scr_i8[slot] = v8;
        } else {
          scr_a[slot] = a;
          scr_i[slot] = v;
        }
      }
    }
  }
}

// The multipass warp (the paper's comparison filter): the rotation as single-axis shears,
// each applied to the whole volume and resampled linearly along its axis, as golden.cpp's
// warp_multipass does. The intermediate grids live in one box B (the front end makes it hold
// every one of them; what lies outside a grid is 0 there as in the golden model), spread over the
// PEs like the volume. Every sample a pass reads comes through the router from its owner.

// The PE holding sample (x, y, z) of B, and its place there; outside B: -1.
plural int b_owner(plural int x, plural int y, plural int z) {
  plural int o = -1;
  if (x >= BX0 && x < BX0 + BXN && y >= BY0 && y < BY0 + BYN && z >= BZ0 && z < BZ0 + BZN)
    o = map_s[(x - BX0) / BJ] + map_r[(y - BY0) / BI] + map_t[(z - BZ0) / BK];
  return o;
}
plural int b_slot(plural int x, plural int y, plural int z) {
  return (((z - BZ0) % BK) * BI + ((y - BY0) % BI)) * BJ + ((x - BX0) % BJ);
}

// res_a, res_i = the current grid at (x, y, z), 0 outside B.
void b_fetch(plural int x, plural int y, plural int z) {
  res_a = 0.0f;
  res_i = 0.0f;
  plural int o = b_owner(x, y, z);
  if (o >= 0) {
    plural int e = b_slot(x, y, z);
    res_a = router[o].cur_a[e];
    res_i = router[o].cur_i[e];
  }
}

void warp_multipass() {
  int j, i, k, n;
  plural int bx = BX0 + my_s * BJ, by = BY0 + my_r * BI, bz = BZ0 + my_t * BK;
  // The volume into B: every sample of B fetches its object voxel from the PE that shaded it.
  for (k = 0; k < BK; k++) for (i = 0; i < BI; i++) for (j = 0; j < BJ; j++) {
    int slot = (k * BI + i) * BJ + j;
    plural int x = bx + j, y = by + i, z = bz + k;
    plural float a = 0.0f, v = 0.0f;
    if (x >= 0 && x < NX && y >= 0 && y < NY && z >= 0 && z < NZ) {
      plural int src = owner(x, y, z);
      plural int e = (((unsigned int)z % K + OVL) * EY + ((unsigned int)y % I + OVL)) * EX + ((unsigned int)x % J + OVL);
      a = router[src].obj_a[e];
      v = router[src].obj_i[e];
    }
    cur_a[slot] = a;
    cur_i[slot] = v;
  }
  // The passes.
  for (n = 0; n < nsteps; n++) {
    for (k = 0; k < BK; k++) for (i = 0; i < BI; i++) for (j = 0; j < BJ; j++) {
      int slot = (k * BI + i) * BJ + j;
      plural int p0 = bx + j, p1 = by + i, p2 = bz + k;
      if (st_perm[n]) {
        // out(p) = in(P^-1 (p - t)): the source coordinate a is sign[b] * (p_b - t_b) where
        // source[b] == a.
        plural int s0 = p0 - st_tr[3 * n], s1 = p1 - st_tr[3 * n + 1], s2 = p2 - st_tr[3 * n + 2];
        plural int q0 = 0, q1 = 0, q2 = 0;
        int b;
        for (b = 0; b < 3; b++) {
          plural int sb = s0;
          if (b == 1) sb = s1;
          if (b == 2) sb = s2;
          plural int val = st_sign[3 * n + b] * sb;
          if (st_src[3 * n + b] == 0) q0 = val;
          if (st_src[3 * n + b] == 1) q1 = val;
          if (st_src[3 * n + b] == 2) q2 = val;
        }
        b_fetch(q0, q1, q2);
        nxt_a[slot] = res_a;
        nxt_i[slot] = res_i;
      } else {
        plural int pu = p0, pv = p0, pa = p0;
        if (st_u[n] == 1) pu = p1; if (st_u[n] == 2) pu = p2;
        if (st_v[n] == 1) pv = p1; if (st_v[n] == 2) pv = p2;
        if (st_axis[n] == 1) pa = p1; if (st_axis[n] == 2) pa = p2;
        plural float cu = st_cu[n] * (float)pu;
        plural float cv = st_cv[n] * (float)pv;
        plural float sh = cu + cv;
        sh = sh + st_off[n];
        plural float src = (float)pa - sh;
        plural float base = floor(src);
        plural float f = src - base;
        plural int lo = (int)base;
        plural int l0 = p0, l1 = p1, l2 = p2;
        if (st_axis[n] == 0) l0 = lo; if (st_axis[n] == 1) l1 = lo; if (st_axis[n] == 2) l2 = lo;
        b_fetch(l0, l1, l2);
        plural float a0 = res_a, i0 = res_i;
        if (st_axis[n] == 0) l0 = lo + 1; if (st_axis[n] == 1) l1 = lo + 1; if (st_axis[n] == 2) l2 = lo + 1;
        b_fetch(l0, l1, l2);
        nxt_a[slot] = a0 + f * (res_a - a0);
        nxt_i[slot] = i0 + f * (res_i - i0);
      }
    }
    for (k = 0; k < BSUB; k++) { cur_a[k] = nxt_a[k]; cur_i[k] = nxt_i[k]; }
  }
  // The screen box out of B.
  plural int ox = my_s * J, oy = my_r * I, oz = my_t * K;
  for (k = 0; k < K; k++) for (i = 0; i < I; i++) for (j = 0; j < J; j++) {
    int slot = (k * I + i) * J + j;
    b_fetch(ox + j, oy + i, oz + k);
    scr_a[slot] = res_a;
    scr_i[slot] = res_i;
  }
}

// ------------------------------------------------------------------------------------- compositing

// q15(b) = (b 32768 + 127) / 255 and the Q1.15 product, as ARITHMETIC.md "Over, Fixed8".
plural int q15(plural int b) { return (b * 32768 + 127) / 255; }
plural int mulq(plural int a, plural int b) { return (a * b + 16384) >> 15; }

// Combines own partial ray `mine` with the partner's received one `got`; `back`: this PE's
// segments lie behind the partner's. over(front, back) = (Ef + Tf Eb, Tf Tb); maximum is order-free.
void combine_with_received(plural int mine, plural int got, plural int back) {
  if (FIXED8) {
    plural int fe = qE[mine], ft = qT[mine], be = qinE[got], bt = qinT[got];
    if (back) { fe = qinE[got]; ft = qinT[got]; be = qE[mine]; bt = qT[mine]; }
    if (COMPOSITE) {
      plural int m = fe;
      if (be > fe) m = be;
      qE[mine] = m;
    } else {
      qE[mine] = fe + mulq(ft, be);
      qT[mine] = mulq(ft, bt);
    }
  } else {
    plural float fe = segE[mine], ft = segT[mine], be = inE[got], bt = inT[got];
    if (back) { fe = inE[got]; ft = inT[got]; be = segE[mine]; bt = segT[mine]; }
    if (COMPOSITE) {
      plural float m = fe;
      if (be > fe) m = be;
      segE[mine] = m;
    } else {
      segE[mine] = fe + ft * be;
      segT[mine] = ft * bt;
    }
  }
}

// Each PE composites its subcube's columns front to back (one z-segment of every ray), then
// the PZ segments of a ray are combined by a balanced binary tree in front-to-back order: at
// level l, PE t combines with PE t ^ 2^l. To keep every PE busy, each pair splits its columns
// (the paper's halving subframes): the front PE keeps the first half, the back one the second,
// and each sends the other half to its partner. When a PE is down to one column the pair's
// back PE hands it over and drops out.
void composite() {
  int c, k, l;
  for (c = 0; c < COLS; c++) {
    plural float E = 0.0f, T = 1.0f;
    plural int EQ = 0, TQ = 32768;
    for (k = 0; k < K; k++) {
      int slot = k * COLS + c;
      if (FIXED8) {
        plural int A = q15(scr_a8[slot]);
        plural int e = mulq(A, q15(scr_i8[slot]));
        if (COMPOSITE) { if (e > EQ) EQ = e; }
        else { EQ = EQ + mulq(TQ, e); TQ = mulq(TQ, 32768 - A); }
      } else {
        plural float a = scr_a[slot];
        plural float e = a * scr_i[slot];
        if (COMPOSITE) { if (e > E) E = e; }
        else { E = E + T * e; T = T * (1.0f - a); }
      }
    }
    if (FIXED8) { qE[c] = EQ; qT[c] = TQ; } else { segE[c] = E; segT[c] = T; }
  }
  for (c = COLS; c < RAYS; c++) {
    if (FIXED8) { qE[c] = 0; qT[c] = 32768; } else { segE[c] = 0.0f; segT[c] = 1.0f; }
  }

  // Every PE that still holds rays holds `count` of them (the same number everywhere), from its
  // own `base` on.
  plural int base = 0, holds = 1;
  int count = RAYS;
  for (l = 0; (1 << l) < PZ; l++) {
    plural int back = (my_t >> l) & 1;
    plural int partner = map_s[my_s] + map_r[my_r] + map_t[my_t ^ (1 << l)];
    if (count > 1) {
      // Split: the front keeps [base, base + half), the back [base + half, base + count).
      int half = count / 2;
      plural int give = base + half, keep = base;
      if (back) { give = base; keep = base + half; }
      for (c = 0; c < half; c++) {
        if (FIXED8) {
          router[partner].qinE[c] = qE[give + c];
          router[partner].qinT[c] = qT[give + c];
        } else {
          router[partner].inE[c] = segE[give + c];
          router[partner].inT[c] = segT[give + c];
        }
      }
      for (c = 0; c < half; c++) combine_with_received(keep + c, c, back);
      base = keep;
      count = half;
    } else {
      // One ray left: the back PE of each holding pair sends it to the front and drops out.
      if (holds && back) {
        if (FIXED8) {
          router[partner].qinE[0] = qE[base];
          router[partner].qinT[0] = qT[base];
        } else {
          router[partner].inE[0] = segE[base];
          router[partner].inT[0] = segT[base];
        }
        holds = 0;
      }
      if (holds) combine_with_received(base, 0, 0);
    }
  }
  out_base = base;
  out_count = count;
  if (!holds) out_count = 0;
}

// ------------------------------------------------------------------------------------- the frame

void main() {
  phase("PPS");
  dpuTimerStart();
  if (!PPS_ON_HOST) pps();
  t_pps = dpuTimerElapsed();
  if (!PPS_IN_FRAME) dpuTimerStart();
  phase("VWS");
  if (FILTER == 0) warp_foh();
  if (FILTER == 1) warp_zoh();
  if (FILTER == 2) warp_multipass();
  t_warp = dpuTimerElapsed();
  phase("CS");
  composite();
  t_frame = dpuTimerElapsed();
  phase("stats");
  sent = reduceAdd(my_sent);
  dropped = reduceAdd(my_dropped);
}
