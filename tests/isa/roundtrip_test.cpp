// Assembling a disassembled program gives back the same image: for the shipped examples and
// for a program with random instances of every instruction.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "isa/assembler.h"
#include "isa/disassembler.h"
#include "tests/isa/random_instr.h"

using namespace mpsim;
using namespace mpsim::isa;

namespace {

void expect_round_trip(const Program& p, const std::string& what) {
  std::string text = disassemble(p);
  Diagnostics d;
  Program back = assemble(SourceFile(what + ".dis.s", text), {}, d);
  ASSERT_FALSE(d.has_errors()) << d.format() << "\n--- disassembly ---\n" << text;
  EXPECT_EQ(back.image_bytes(), p.image_bytes()) << what;
  ASSERT_EQ(back.code.size(), p.code.size());
  for (size_t i = 0; i < p.code.size(); ++i) EXPECT_EQ(back.code[i], p.code[i]) << what << " instruction " << i << ": " << disassemble_instr(p.code[i], &p);
  // And once more: the disassembly of the reassembled program is the same text.
  EXPECT_EQ(disassemble(back), text);
}

}  // namespace

TEST(RoundTrip, ShippedExamples) {
  namespace fs = std::filesystem;
  int n = 0;
  for (const auto& e : fs::directory_iterator(std::string(MPSIM_SOURCE_DIR) + "/programs/examples")) {
    if (e.path().extension() != ".s") continue;
    Program p = assemble_or_throw(SourceFile::read(e.path().string()));
    expect_round_trip(p, e.path().filename().string());
    ++n;
  }
  EXPECT_GE(n, 6);
}

TEST(RoundTrip, EveryInstructionWithRandomOperands) {
  std::mt19937_64 rng(7);
  Program p;
  p.files.push_back("generated");
  // printv's format must print its register's kind (the assembler checks it): 3 and 4 are its.
  p.strings = {"hello %d\n", "phase-a", "line \"two\"\\\t\x01", "%%: %+05d items\n", "%.3e\n"};
  for (int rep = 0; rep < 20; ++rep)
    for (int i = 0; i < kNumOpcodes; ++i) {
      Instr in = random_valid_instr(Opcode(i), rng);
      const FormatInfo& f = format_of(in.op);
      for (int k = 0; k < f.noperands; ++k)
        if (f.operands[k].kind == Operand::Str) in.imm = in.op == Opcode::PRINTV ? (is_float(in.t) ? 4 : 3) : int64_t(rng() % 3);
      p.code.push_back(in);
      p.pos.push_back({});
    }
  p.acu_data = {1, 2, 3, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 9};
  p.pe_data = {0, 0, 255};
  p.symbols["table"] = {Section::Data, 3};
  p.symbols["buf"] = {Section::PData, 1};
  p.symbols["start"] = {Section::Text, 5};
  p.entry = 5;
  expect_round_trip(p, "generated");
}

TEST(RoundTrip, SerializedImagesReadBack) {
  Program p = assemble_or_throw(SourceFile("t.s", ".data\nx: .word 5\n.text\nmain: sld.i32 s1, [x]\nprint \"hi\"\nhalt\n"));
  Program q = Program::deserialize(p.serialize(), "mem");
  EXPECT_EQ(q.image_bytes(), p.image_bytes());
  EXPECT_EQ(q.symbols.at("x").value, 0u);
  EXPECT_EQ(q.where(0), "t.s:4:7");
  std::vector<uint8_t> junk = {'M', 'P', 'S', 'I', 'M', 'G', '0', '1', 1};
  EXPECT_THROW(Program::deserialize(junk, "junk"), UserError);
}

// Format 02 carries the arrays (the bounds check's debug information); 01 images, made before
// them, still load, as programs without arrays; a newer format is refused by its version.
TEST(RoundTrip, ImagesKeepTheirArraysAndOldImagesStillLoad) {
  Program p = assemble_or_throw(SourceFile("t.s", ".pdata\nbuf: .space 16\n.text\nmain: pid p0, iproc\n"
                                                  ".array \"buf\", [buf], 4, 4\npstx.i32 p0, [p0 + buf]\n"
                                                  ".array \"loc\", [s3 + 8], 2, 5\npldx.i16 p1, [p0 + s3 + 8]\nhalt\n"));
  std::vector<uint8_t> bytes = p.serialize();
  ASSERT_EQ(std::string(bytes.begin(), bytes.begin() + 8), "MPSIMG02");
  Program q = Program::deserialize(bytes, "mem");
  ASSERT_EQ(q.arrays.size(), 2u);
  EXPECT_EQ(q.arrays[1].name, "loc");
  EXPECT_EQ(q.arrays[1].base_reg, 3);
  EXPECT_EQ(q.arrays[1].count, 5u);
  EXPECT_EQ(q.serialize(), bytes);

  // The same program as format 01 wrote it: no arrays table after the symbols.
  Program without = p;
  without.arrays.clear();
  std::vector<uint8_t> old = without.serialize();
  old.resize(old.size() - 4);  // the empty table's count
  old[7] = '1';
  Program o = Program::deserialize(old, "old.img");
  EXPECT_TRUE(o.arrays.empty());
  EXPECT_EQ(o.image_bytes(), p.image_bytes());
  EXPECT_EQ(o.where(1), p.where(1));

  // The fuzz corpus's images are format 01, written before the arrays.
  Program corpus = read_program_file(std::string(MPSIM_SOURCE_DIR) + "/tests/fuzz/corpus/program/reduce.img");
  EXPECT_FALSE(corpus.code.empty());
  EXPECT_TRUE(corpus.arrays.empty());

  std::vector<uint8_t> newer = bytes;
  newer[7] = '7';
  try {
    Program::deserialize(newer, "new.img");
    ADD_FAILURE() << "a format 07 image loaded";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("new.img: error: program image format 07 is not one this mpsim reads (01 to 02)"), std::string::npos) << e.what();
  }
}

TEST(RoundTrip, DamagedArrayRecordsAreRefused) {
  Program p = assemble_or_throw(SourceFile("t.s", ".pdata\nbuf: .space 16\n.text\nmain: pid p0, iproc\n"
                                                  ".array \"buf\", [buf], 4, 4\npstx.i32 p0, [p0 + buf]\nhalt\n"));
  auto refused = [&](const Program& bad) -> std::string {
    try {
      Program::deserialize(bad.serialize(), "bad.img");
    } catch (const UserError& e) {
      return e.what();
    }
    return "";
  };
  Program bad = p;
  bad.arrays[0].pc = 9;
  EXPECT_NE(refused(bad).find("array record 0 ('buf') is damaged: instruction 9 is outside the code"), std::string::npos);
  bad = p;
  bad.arrays[0].pc = 0;  // pid reaches no memory
  EXPECT_NE(refused(bad).find("instruction 0 does not reach PE memory"), std::string::npos);
  bad = p;
  bad.arrays[0].elem_bytes = 0;
  EXPECT_NE(refused(bad).find("size out of range"), std::string::npos);
  bad = p;
  bad.arrays.push_back(p.arrays[0]);
  EXPECT_NE(refused(bad).find("instructions out of order"), std::string::npos);
}

TEST(PeMemory, TheListingGivesEachLabelItsBytesLargestFirst) {
  Program p = assemble_or_throw(SourceFile("t.s", ".pdata\nsmall: .space 4\nbig: .space 40\nmid: .space 12\nmid.end:\n.text\nmain: halt\n"));
  std::string text = describe_pe_memory(p, 100);
  EXPECT_NE(text.find("PE memory of the program: 56 bytes per PE of 100"), std::string::npos) << text;
  size_t big = text.find("big "), mid = text.find("mid "), small = text.find("small ");
  ASSERT_NE(big, std::string::npos);
  ASSERT_NE(mid, std::string::npos);
  ASSERT_NE(small, std::string::npos);
  EXPECT_LT(big, mid);
  EXPECT_LT(mid, small);
  EXPECT_NE(text.find("40 bytes   40.0%"), std::string::npos) << text;
  EXPECT_EQ(text.find("mid.end"), std::string::npos);
}
