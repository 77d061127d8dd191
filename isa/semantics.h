// Functional semantics of the computing instructions, one functor per Sem value of the
// instruction table. The ACU, the PE array's loops and the tests' host references all call
// these, so a value means the same thing everywhere. Edge cases are defined, never undefined
// behaviour: integer arithmetic wraps, shifts by the width or more give 0 (or the sign),
// float-to-int conversions saturate and map NaN to 0, INT_MIN / -1 wraps to INT_MIN.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <type_traits>

#include "isa/isa.h"
#include "isa/types.h"

namespace mpsim::isa {

// ---- register representation ----
// A register is 32 bits. Values of 8 and 16 bits are held extended to 32 bits by their
// signedness (i8 -1 is 0xffffffff, u8 255 is 0x000000ff); 64-bit values use two registers,
// low word in the even one. Floats are held as their IEEE bit patterns.
template <class T>
inline T from_words(uint32_t lo, uint32_t hi) {
  if constexpr (std::is_same_v<T, float>) { float f; std::memcpy(&f, &lo, 4); return f; }
  else if constexpr (std::is_same_v<T, double>) {
    uint64_t u = uint64_t(hi) << 32 | lo; double f; std::memcpy(&f, &u, 8); return f;
  } else if constexpr (sizeof(T) == 8) { return static_cast<T>(uint64_t(hi) << 32 | lo); }
  else { return static_cast<T>(lo); }
}
template <class T>
inline uint32_t lo_word(T v) {
  if constexpr (std::is_same_v<T, float>) { uint32_t u; std::memcpy(&u, &v, 4); return u; }
  else if constexpr (std::is_same_v<T, double>) { uint64_t u; std::memcpy(&u, &v, 8); return uint32_t(u); }
  else if constexpr (std::is_signed_v<T>) { return static_cast<uint32_t>(static_cast<int64_t>(v)); }
  else { return static_cast<uint32_t>(v); }
}
template <class T>
inline uint32_t hi_word(T v) {
  if constexpr (std::is_same_v<T, double>) { uint64_t u; std::memcpy(&u, &v, 8); return uint32_t(u >> 32); }
  else if constexpr (std::is_floating_point_v<T> || sizeof(T) <= 4) { return 0; }  // one register
  else { return static_cast<uint32_t>(static_cast<uint64_t>(v) >> 32); }
}

// The immediate of an instruction holds the operand's value as the type would: integers sign-
// or zero-extended to 64 bits, f32 as its 32-bit pattern, f64 as its 64-bit pattern.
template <class T>
inline T from_imm(int64_t imm) {
  auto u = static_cast<uint64_t>(imm);
  return from_words<T>(uint32_t(u), uint32_t(u >> 32));
}
template <class T>
inline int64_t to_imm(T v) {
  if constexpr (std::is_floating_point_v<T>) return static_cast<int64_t>(uint64_t(hi_word(v)) << 32 | lo_word(v));
  else return static_cast<int64_t>(v);
}

// ---- arithmetic, wrapping for integers ----
template <class T> using Unsigned = std::make_unsigned_t<T>;

template <class T>
inline T wrap_add(T a, T b) {
  if constexpr (std::is_integral_v<T>) return static_cast<T>(static_cast<Unsigned<T>>(a) + static_cast<Unsigned<T>>(b));
  else return a + b;
}
template <class T>
inline T wrap_sub(T a, T b) {
  if constexpr (std::is_integral_v<T>) return static_cast<T>(static_cast<Unsigned<T>>(a) - static_cast<Unsigned<T>>(b));
  else return a - b;
}
template <class T>
inline T wrap_mul(T a, T b) {
  if constexpr (std::is_integral_v<T>) {
    // Promote narrow unsigned types to avoid signed-int overflow in the multiplication.
    using W = std::conditional_t<(sizeof(T) < 4), uint32_t, Unsigned<T>>;
    return static_cast<T>(static_cast<W>(static_cast<Unsigned<T>>(a)) * static_cast<W>(static_cast<Unsigned<T>>(b)));
  } else {
    return a * b;
  }
}

struct SemAdd { template <class T> static T apply(T a, T b) { return wrap_add(a, b); } };
struct SemSub { template <class T> static T apply(T a, T b) { return wrap_sub(a, b); } };
struct SemMul { template <class T> static T apply(T a, T b) { return wrap_mul(a, b); } };
// Integer division by zero is caught by the executing unit before it calls these.
struct SemDiv {
  template <class T> static T apply(T a, T b) {
    if constexpr (std::is_integral_v<T> && std::is_signed_v<T>) { if (b == T(-1)) return wrap_sub(T(0), a); }
    return a / b;
  }
};
// Integer-only functors compile for every type (the dispatch instantiates them all) but the
// instruction table only lets integer types reach them.
struct SemRem {
  template <class T> static T apply(T a, T b) {
    if constexpr (std::is_integral_v<T>) {
      if constexpr (std::is_signed_v<T>) { if (b == T(-1)) return T(0); }
      return static_cast<T>(a % b);
    } else {
      return a;
    }
  }
};
struct SemMin { template <class T> static T apply(T a, T b) { return b < a ? b : a; } };
struct SemMax { template <class T> static T apply(T a, T b) { return a < b ? b : a; } };
struct SemAnd { template <class T> static T apply(T a, T b) { if constexpr (std::is_integral_v<T>) return a & b; else return a; } };
struct SemOr  { template <class T> static T apply(T a, T b) { if constexpr (std::is_integral_v<T>) return a | b; else return a; } };
struct SemXor { template <class T> static T apply(T a, T b) { if constexpr (std::is_integral_v<T>) return a ^ b; else return a; } };
// The shift amount is the second operand read as unsigned of the same width.
struct SemShl {
  template <class T> static T apply(T a, T b) {
    if constexpr (!std::is_integral_v<T>) return a; else {
    auto n = static_cast<Unsigned<T>>(b);
    if (n >= sizeof(T) * 8) return T(0);
    using W = std::conditional_t<(sizeof(T) < 4), uint32_t, Unsigned<T>>;
    return static_cast<T>(static_cast<W>(static_cast<Unsigned<T>>(a)) << n);
    }
  }
};
struct SemShr {
  template <class T> static T apply(T a, T b) {
    if constexpr (!std::is_integral_v<T>) return a; else {
    auto n = static_cast<Unsigned<T>>(b);
    if (n >= sizeof(T) * 8) return std::is_signed_v<T> && a < 0 ? T(-1) : T(0);
    return static_cast<T>(a >> n);  // arithmetic for signed types (C++20 semantics, gcc's in C++17)
    }
  }
};
// Floats negate the sign bit (-(+0) is -0); 0 - x would give +0.
struct SemNeg { template <class T> static T apply(T, T b) { if constexpr (std::is_floating_point_v<T>) return -b; else return wrap_sub(T(0), b); } };
struct SemAbs {
  template <class T> static T apply(T, T b) {
    if constexpr (std::is_floating_point_v<T>) return std::fabs(b);
    else if constexpr (std::is_signed_v<T>) return b < 0 ? wrap_sub(T(0), b) : b;
    else return b;
  }
};
struct SemNot { template <class T> static T apply(T, T b) { if constexpr (std::is_integral_v<T>) return static_cast<T>(~b); else return b; } };
struct SemMov { template <class T> static T apply(T, T b) { return b; } };
struct SemSqrt { template <class T> static T apply(T, T b) { if constexpr (std::is_floating_point_v<T>) return std::sqrt(b); else return b; } };
struct SemSin { template <class T> static T apply(T, T b) { if constexpr (std::is_floating_point_v<T>) return std::sin(b); else return b; } };
struct SemCos { template <class T> static T apply(T, T b) { if constexpr (std::is_floating_point_v<T>) return std::cos(b); else return b; } };

template <class T>
inline bool compare(Cond cc, T a, T b) {
  switch (cc) {
    case Cond::Eq: return a == b;
    case Cond::Ne: return a != b;
    case Cond::Lt: return a < b;
    case Cond::Le: return a <= b;
    case Cond::Gt: return a > b;
    case Cond::Ge: return a >= b;
    default: return false;
  }
}

// ---- conversions: (destination D) from (source S) ----
enum class CvtMode { Trunc, Round, Floor };

template <class D, class S>
inline D convert(S v, CvtMode mode) {
  if constexpr (std::is_floating_point_v<S>) {
    S r = mode == CvtMode::Round ? std::round(v) : mode == CvtMode::Floor ? std::floor(v) : v;
    if constexpr (std::is_floating_point_v<D>) {
      return static_cast<D>(r);
    } else {
      if (std::isnan(r)) return D(0);
      r = std::trunc(r);
      // Saturate, comparing in a type that holds D's bounds exactly: double for up to 32 bits
      // (which the host vectorises), long double for 64.
      using Wide = std::conditional_t<(sizeof(D) <= 4), double, long double>;
      Wide x = r;
      if (x <= static_cast<Wide>(std::numeric_limits<D>::min())) return std::numeric_limits<D>::min();
      if (x >= static_cast<Wide>(std::numeric_limits<D>::max())) return std::numeric_limits<D>::max();
      return static_cast<D>(r);
    }
  } else {
    return static_cast<D>(v);  // integers wrap; int to float rounds to nearest
  }
}

inline CvtMode cvt_mode(Sem s) { return s == Sem::Rnd ? CvtMode::Round : s == Sem::Flr ? CvtMode::Floor : CvtMode::Trunc; }

// ---- reductions: identities of the empty set ----
template <class T>
inline T reduce_identity(ReduceOp op) {
  switch (op) {
    case ReduceOp::Add: return T(0);
    case ReduceOp::Max:
      if constexpr (std::is_floating_point_v<T>) return -std::numeric_limits<T>::infinity();
      else return std::numeric_limits<T>::min();
    case ReduceOp::Min:
      if constexpr (std::is_floating_point_v<T>) return std::numeric_limits<T>::infinity();
      else return std::numeric_limits<T>::max();
    case ReduceOp::And:
      if constexpr (std::is_integral_v<T>) return static_cast<T>(~T(0)); else return T(0);
    case ReduceOp::Or: case ReduceOp::Xor: return T(0);
    case ReduceOp::Mul: return T(1);
    default: return T(0);
  }
}
template <class T>
inline T reduce_step(ReduceOp op, T acc, T v) {
  switch (op) {
    case ReduceOp::Add: return wrap_add(acc, v);
    case ReduceOp::Max: return SemMax::apply(acc, v);
    case ReduceOp::Min: return SemMin::apply(acc, v);
    case ReduceOp::And: if constexpr (std::is_integral_v<T>) return acc & v; else return acc;
    case ReduceOp::Or: if constexpr (std::is_integral_v<T>) return acc | v; else return acc;
    case ReduceOp::Xor: if constexpr (std::is_integral_v<T>) return acc ^ v; else return acc;
    case ReduceOp::Mul: return wrap_mul(acc, v);
    default: return acc;
  }
}

// Calls f with the functor of a computing Sem value.
template <class Fn>
inline void with_sem(Sem s, Fn&& f) {
  switch (s) {
    case Sem::Add: f(SemAdd{}); break;
    case Sem::Sub: f(SemSub{}); break;
    case Sem::Mul: f(SemMul{}); break;
    case Sem::Div: f(SemDiv{}); break;
    case Sem::Rem: f(SemRem{}); break;
    case Sem::Min: f(SemMin{}); break;
    case Sem::Max: f(SemMax{}); break;
    case Sem::And: f(SemAnd{}); break;
    case Sem::Or: f(SemOr{}); break;
    case Sem::Xor: f(SemXor{}); break;
    case Sem::Shl: f(SemShl{}); break;
    case Sem::Shr: f(SemShr{}); break;
    case Sem::Neg: f(SemNeg{}); break;
    case Sem::Abs: f(SemAbs{}); break;
    case Sem::Not: f(SemNot{}); break;
    case Sem::Mov: f(SemMov{}); break;
    case Sem::Sqrt: f(SemSqrt{}); break;
    case Sem::Sin: f(SemSin{}); break;
    case Sem::Cos: f(SemCos{}); break;
    default: throw std::logic_error("instruction has no computing semantics");
  }
}


// Calls f.template operator()<T>() with the C++ type of a DataType.
template <class Fn>
inline decltype(auto) with_type(DataType t, Fn&& f) {
  switch (t) {
    case DataType::I8: return f(int8_t{});
    case DataType::U8: return f(uint8_t{});
    case DataType::I16: return f(int16_t{});
    case DataType::U16: return f(uint16_t{});
    case DataType::I32: return f(int32_t{});
    case DataType::U32: return f(uint32_t{});
    case DataType::I64: return f(int64_t{});
    case DataType::U64: return f(uint64_t{});
    case DataType::F32: return f(float{});
    default: return f(double{});
  }
}

}  // namespace mpsim::isa
