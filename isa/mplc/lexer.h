// The lexer of the MPL-like language: C tokens with their source positions.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "isa/diagnostics.h"

namespace mpsim::mplc {

struct Loc {
  uint32_t line = 0, col = 0;
};

enum class T : uint8_t {
  End, Ident, IntLit, FloatLit, CharLit, StrLit,
  // keywords
  KwChar, KwShort, KwInt, KwLong, KwUnsigned, KwSigned, KwFloat, KwDouble, KwVoid, KwStruct,
  KwConst, KwVolatile, KwRegister, KwExtern, KwStatic, KwPlural, KwIf, KwElse, KwWhile, KwDo,
  KwFor, KwBreak, KwContinue, KwReturn, KwAll, KwSizeof,
  KwSwitch, KwCase, KwDefault, KwGoto, KwTypedef, KwEnum, KwUnion, KwVisible, KwSingular,
  // punctuation
  LParen, RParen, LBracket, RBracket, LBrace, RBrace, Semi, Comma, Dot, Question, Colon,
  Plus, Minus, Star, Slash, Percent, Amp, Pipe, Caret, Tilde, Bang, Lt, Gt, Assign,
  PlusEq, MinusEq, StarEq, SlashEq, PercentEq, AmpEq, PipeEq, CaretEq, ShlEq, ShrEq,
  Shl, Shr, EqEq, NotEq, Le, Ge, AndAnd, OrOr, PlusPlus, MinusMinus, Arrow,
};

struct Token {
  T kind = T::End;
  Loc loc;
  Loc end;              // just past the token (a missing ';' is reported there)
  std::string text;     // identifier spelling, decoded string or character literal
  uint64_t ival = 0;    // integer and character literals
  double fval = 0;      // floating literals
  bool is_unsigned = false, is_long = false, is_longlong = false, is_float = false;
  bool decimal = true;   // C types hexadecimal and octal literals differently (they may be unsigned)
  bool overflow = false; // too large for 64 bits
};

std::string token_name(T kind);  // "'+'", "identifier", "'while'"

// Splits the whole file into tokens, the last one End. Lexical errors are reported and the
// offending characters skipped, so that the parser still sees the rest.
std::vector<Token> lex(const SourceFile& src, Diagnostics& diags);

}  // namespace mpsim::mplc
