#include "isa/mplc/ast.h"

namespace mpsim::mplc {

using isa::DataType;

uint32_t Type::size() const {
  switch (kind) {
    case TK::Char: case TK::UChar: return 1;
    case TK::Short: case TK::UShort: return 2;
    case TK::Int: case TK::UInt: case TK::Float: return 4;
    case TK::LLong: case TK::ULLong: case TK::Double: return 8;
    case TK::Array: {
      uint64_t n = uint64_t(elem->size()) * count;
      return n > UINT32_MAX ? UINT32_MAX : uint32_t(n);
    }
    case TK::Struct: return sdef && sdef->laid_out ? sdef->size : 0;
    default: return 0;
  }
}

uint32_t Type::align() const {
  switch (kind) {
    case TK::Array: return elem->align();
    case TK::Struct: return sdef && sdef->laid_out ? sdef->align : 1;
    case TK::Void: case TK::Error: return 1;
    default: return size();
  }
}

std::string Type::name() const {
  switch (kind) {
    case TK::Void: return "void";
    case TK::Char: return "char";
    case TK::UChar: return "unsigned char";
    case TK::Short: return "short";
    case TK::UShort: return "unsigned short";
    case TK::Int: return "int";
    case TK::UInt: return "unsigned int";
    case TK::LLong: return "long long";
    case TK::ULLong: return "unsigned long long";
    case TK::Float: return "float";
    case TK::Double: return "double";
    case TK::Array: return elem->name() + "[" + std::to_string(count) + "]";
    case TK::Struct: return (sdef && sdef->is_union ? "union " : "struct ") + (sdef ? sdef->name : std::string("?"));
    case TK::Named: return tdef ? tdef->name : "?";
    default: return "<error>";
  }
}

DataType Type::storage() const {
  switch (kind) {
    case TK::Char: return DataType::I8;
    case TK::UChar: return DataType::U8;
    case TK::Short: return DataType::I16;
    case TK::UShort: return DataType::U16;
    case TK::Int: return DataType::I32;
    case TK::UInt: return DataType::U32;
    case TK::LLong: return DataType::I64;
    case TK::ULLong: return DataType::U64;
    case TK::Float: return DataType::F32;
    case TK::Double: return DataType::F64;
    default: return DataType::None;
  }
}

const Type* TypeTable::scalar(TK k) {
  static const Type kScalars[] = {
      {TK::Void}, {TK::Char}, {TK::UChar}, {TK::Short}, {TK::UShort}, {TK::Int}, {TK::UInt},
      {TK::LLong}, {TK::ULLong}, {TK::Float}, {TK::Double}, {TK::Array}, {TK::Struct}, {TK::Named}, {TK::Error},
  };
  return &kScalars[static_cast<int>(k)];
}

const Type* TypeTable::array(const Type* elem, uint32_t count) {
  auto& slot = arrays_[{elem, count}];
  if (!slot) {
    slot = std::make_unique<Type>();
    slot->kind = TK::Array;
    slot->elem = elem;
    slot->count = count;
  }
  return slot.get();
}

const Type* TypeTable::structure(StructDef* def) {
  auto& slot = structs_[def];
  if (!slot) {
    slot = std::make_unique<Type>();
    slot->kind = TK::Struct;
    slot->sdef = def;
  }
  return slot.get();
}

const Type* TypeTable::named(TypedefDef* def) {
  auto& slot = named_[def];
  if (!slot) {
    slot = std::make_unique<Type>();
    slot->kind = TK::Named;
    slot->tdef = def;
  }
  return slot.get();
}

StructDef* TypeTable::new_struct(std::string name, Loc loc) {
  defs_.push_back(std::make_unique<StructDef>());
  defs_.back()->name = std::move(name);
  defs_.back()->loc = loc;
  return defs_.back().get();
}

const Type* promote(const Type* t) {
  switch (t->kind) {
    case TK::Char: case TK::UChar: case TK::Short: case TK::UShort: return TypeTable::scalar(TK::Int);
    default: return t;
  }
}

const Type* common_type(const Type* a, const Type* b) {
  if (a->is_error() || b->is_error()) return TypeTable::error();
  if (a->kind == TK::Double || b->kind == TK::Double) return TypeTable::scalar(TK::Double);
  if (a->kind == TK::Float || b->kind == TK::Float) return TypeTable::scalar(TK::Float);
  a = promote(a);
  b = promote(b);
  if (a->kind == TK::ULLong || b->kind == TK::ULLong) return TypeTable::scalar(TK::ULLong);
  if (a->kind == TK::LLong || b->kind == TK::LLong) return TypeTable::scalar(TK::LLong);
  if (a->kind == TK::UInt || b->kind == TK::UInt) return TypeTable::scalar(TK::UInt);
  return TypeTable::scalar(TK::Int);
}

}  // namespace mpsim::mplc
