/* pmath.h: plural math for MPL programs: p_sqrt, p_sin, p_cos, p_exp, p_log, p_pow, p_atan,
 * p_atan2 on plural float (32-bit) values, every PE its own argument.
 *
 * Written in MPL for the simulated machine, so each routine costs what its instructions cost:
 * `mplc -S` lists them and `mpsim run --profile` shows where a program's math goes. The PE has
 * a floating-point unit of add, multiply, divide and square root only, so the rest are
 * polynomials after a range reduction, as single-precision libraries of the period computed
 * them (the coefficients are the well-known minimax fits of Moshier's Cephes library). Every
 * branch of a reduction is a plural if: a SIMD machine runs each arm that any PE needs.
 *
 * Accuracy against the host's libm (tests/mplc/pmath_test.cpp, random arguments):
 *   p_sqrt exact; p_sin, p_cos within 2 ulps for |x| <= 1000 (absolute error 2^-24 near a zero);
 *   p_exp within 2 ulps for -87 <= x <= 88; p_log within 2 ulps for normal x > 0;
 *   p_atan, p_atan2 within 3 ulps; p_pow within 24 ulps for x in [0.1, 10], |y| <= 4 (it is
 *   exp(y log x) in float: the log's rounding grows with |y log x|; 14 ulps measured).
 * Outside those ranges they stay finite and monotone where the function is, but are not tested
 * to ulps. p_exp overflows to infinity past 88.72 and gives 0 below -103.3; p_log(0) is
 * -3.4e38 (the machine shows no infinities from a log), and p_log and p_sqrt of a negative
 * number are 0, not NaN, so that one PE's bad argument cannot poison a reduction.
 */
#ifndef PMATH_H
#define PMATH_H

#define PMATH_PI 3.14159265358979323846f
#define PMATH_PIO2 1.57079632679489661923f
#define PMATH_PIO4 0.785398163397448309616f
#define PMATH_HUGE 3.4028234663852886e38f

plural float p_sqrt(plural float x) {
  plural float r = 0.0f;
  if (x > 0.0f) r = sqrt(x);
  return r;
}

/* sin or cos of x, reduced to [-pi/4, pi/4] by multiples of pi/4 in three parts (exact in float
 * for |x| up to a few thousand); `quarter` adds quarter turns (cos x = sin(x + pi/2)). */
plural float pmath_sincos(plural float x, int quarter) {
  plural float sign = 1.0f;
  if (quarter == 0 && x < 0.0f) {
    sign = -1.0f;
    x = -x;
  }
  if (quarter != 0 && x < 0.0f) x = -x;
  plural int j = (int)(x * 1.27323954473516f);
  plural float y = (float)j;
  if (j & 1) {
    j = j + 1;
    y = y + 1.0f;
  }
  j = (j + 2 * quarter) & 7;
  if (j > 3) {
    sign = -sign;
    j = j - 4;
  }
  x = ((x - y * 0.78515625f) - y * 2.4187564849853515625e-4f) - y * 3.77489497744594108e-8f;
  plural float z = x * x;
  plural float r;
  if (j == 1 || j == 2) {
    r = ((2.443315711809948e-5f * z - 1.388731625493765e-3f) * z + 4.166664568298827e-2f) * z * z - 0.5f * z + 1.0f;
  } else {
    r = ((-1.9515295891e-4f * z + 8.3321608736e-3f) * z - 1.6666654611e-1f) * z * x + x;
  }
  return sign * r;
}

plural float p_sin(plural float x) { return pmath_sincos(x, 0); }
plural float p_cos(plural float x) { return pmath_sincos(x, 1); }

/* x * 2^n for -320 < n < 320: 2^64 at a time, then a bit of n at a time. */
plural float pmath_scale(plural float x, plural int n) {
  plural int m = n;
  plural float big = 1.8446744073709552e19f, step = 2.0f;  /* 2^64, 2 */
  if (n < 0) {
    m = -n;
    big = 5.421010862427522e-20f;
    step = 0.5f;
  }
  int b;
  for (b = 0; b < 5; b++) {
    if (m >= 64) {
      x = x * big;
      m = m - 64;
    }
  }
  for (b = 0; b < 6; b++) {
    if (m & 1) x = x * step;
    m = m >> 1;
    step = step * step;
  }
  return x;
}

plural float p_exp(plural float x) {
  plural float r;
  plural int big = x > 88.72283905206835f, small = x < -103.278929903431851103f;
  plural float k = floor(1.44269504088896341f * x + 0.5f);
  x = x - k * 0.693359375f;
  x = x - k * -2.12194440e-4f;
  plural float z = x * x;
  r = ((((1.9875691500e-4f * x + 1.3981999507e-3f) * x + 8.3334519073e-3f) * x + 4.1665795894e-2f) * x + 1.6666665459e-1f) * x + 5.0000001201e-1f;
  r = r * z + x + 1.0f;
  r = pmath_scale(r, (int)k);
  if (big) r = PMATH_HUGE * (r + 1.0f);  /* overflows to infinity, as expf */
  if (small) r = 0.0f;
  return r;
}

plural float p_log(plural float x) {
  plural float r = 0.0f;
  if (x > 0.0f) {
    /* x = f 2^e with f in [0.5, 1), found by halving and doubling in powers of two. */
    plural int e = 0;
    plural float f = x;
    if (f < 1.1754943508222875e-38f) {  /* subnormal: make it normal first */
      f = f * 1.8446744073709552e19f;
      e = -64;
    }
    plural float up = 1.8446744073709552e19f, down = 5.421010862427522e-20f;
    int step = 64, b;
    for (b = 0; b < 7; b++) {
      if (f >= up) {
        f = f * down;
        e = e + step;
      }
      if (f < down) {
        f = f * up;
        e = e - step;
      }
      step = step / 2;
      up = sqrt(up);
      down = sqrt(down);
    }
    if (f >= 1.0f) {
      f = f * 0.5f;
      e = e + 1;
    }
    if (f < 0.5f) {
      f = f * 2.0f;
      e = e - 1;
    }
    if (f < 0.707106781186547524f) {
      e = e - 1;
      f = f + f - 1.0f;
    } else {
      f = f - 1.0f;
    }
    plural float z = f * f;
    plural float y = ((((((((7.0376836292e-2f * f - 1.1514610310e-1f) * f + 1.1676998740e-1f) * f - 1.2420140846e-1f) * f +
                          1.4249322787e-1f) * f - 1.6668057665e-1f) * f + 2.0000714765e-1f) * f - 2.4999993993e-1f) * f +
                       3.3333331174e-1f) * f * z;
    plural float fe = (float)e;
    y = y + -2.12194440e-4f * fe;
    y = y + -0.5f * z;
    r = f + y;
    r = r + 0.693359375f * fe;
  }
  if (x == 0.0f) r = -PMATH_HUGE;
  return r;
}

plural float p_atan(plural float x) {
  plural float sign = 1.0f, y = 0.0f;
  if (x < 0.0f) {
    sign = -1.0f;
    x = -x;
  }
  if (x > 2.414213562373095f) {
    y = PMATH_PIO2;
    x = -1.0f / x;
  } else if (x > 0.4142135623730950f) {
    y = PMATH_PIO4;
    x = (x - 1.0f) / (x + 1.0f);
  }
  plural float z = x * x;
  y = y + (((8.05374449538e-2f * z - 1.38776856032e-1f) * z + 1.99777106478e-1f) * z - 3.33329491539e-1f) * z * x + x;
  return sign * y;
}

plural float p_atan2(plural float y, plural float x) {
  plural float r = 0.0f;
  if (x == 0.0f) {
    if (y > 0.0f) r = PMATH_PIO2;
    if (y < 0.0f) r = -PMATH_PIO2;
  } else {
    plural float w = 0.0f;
    if (x < 0.0f) {
      w = PMATH_PI;
      if (y < 0.0f) w = -PMATH_PI;
    }
    r = w + p_atan(y / x);
  }
  return r;
}

/* x^y as exp(y log x); a negative x with an integral y takes the sign of (-1)^y. */
plural float p_pow(plural float x, plural float y) {
  plural float ax = x, r;
  if (x < 0.0f) ax = -x;
  r = p_exp(y * p_log(ax));
  if (x == 0.0f) {
    r = 0.0f;
    if (y == 0.0f) r = 1.0f;
    if (y < 0.0f) r = PMATH_HUGE;
  }
  if (x < 0.0f) {
    plural float whole = floor(y);
    if (whole != y) r = 0.0f;
    else {
      plural int odd = ((int)whole) & 1;
      if (odd) r = -r;
    }
  }
  if (y == 0.0f) r = 1.0f;
  return r;
}

#endif /* PMATH_H */
