// Random well-formed programs (plural and singular variables, nested plural control with
// break and continue, switches, calls, communication, reductions) must give the same output at
// every optimisation level and on a register-starved target: a differential test of the
// register allocator, spilling, folding and the enable-stack code. A second generator writes
// programs of C's control (singular and plural switch, goto) over enum constants, typedef'd
// variables and a union together with their meaning, which the host evaluates PE by PE. Every
// loop is bounded, every divisor positive, so every program halts without a fault.
#include <algorithm>
#include <cstdlib>
#include <functional>
#include <memory>
#include <random>
#include <sstream>

#include "tests/mplc/mplc_harness.h"

using namespace mpsim;
using namespace mpsim::test;

namespace {

class Generator {
 public:
  explicit Generator(uint32_t seed) : rng_(seed) {}

  std::string program() {
    std::ostringstream o;
    o << "plural int table[8];\n"
         "plural int mix(plural int a, int b) { if (a > b) return a - b; return a * 3 + b; }\n"
         "int smix(int a, int b) { return (a ^ b) + (a & 7); }\n"
         "plural int walk(plural int a) {\n"
         "  plural int i = 0;\n"
         "  while (i < (a & 7)) { i++; if (a & i & 2) return i * 10; if (i == 3) continue; a += 1; }\n"
         "  return -1;\n"
         "}\n"
         "void main() {\n"
         "  plural int p0 = iproc, p1 = iproc * 3 - 700, p2 = iproc % 17, p3 = 5;\n"
         "  int s0 = 7, s1 = -3, s2 = 100, s3 = 0;\n"
         "  plural double d0 = iproc * 0.5;\n"
         "  plural unsigned char c0 = iproc;\n"
         "  int k1, k2, k3;\n"        // one loop counter per nesting depth: no loop resets another's
         "  plural int w1, w2, w3;\n"
         "  for (k1 = 0; k1 < 8; k1++) table[k1] = iproc + k1;\n";
    depth_ = 0;
    for (int i = 0; i < 6; ++i) o << stmt(1, false);
    o << "  printf(\"%d %d %d %d | %d %d %d %d | %g %d\\n\", reduceAdd(p0), reduceAdd(p1), reduceAdd(p2), reduceAdd(p3),"
         " s0, s1, s2, s3, reduceAdd(d0), reduceAdd(table[iproc % 8]) + reduceAdd(c0));\n}\n";
    return o.str();
  }

 private:
  int pick(int n) { return int(rng_() % uint32_t(n)); }
  std::string pvar() { return "p" + std::to_string(pick(4)); }
  std::string svar() { return "s" + std::to_string(pick(4)); }
  std::string constant() { return std::to_string(pick(41) - 20); }

  std::string sexpr(int d) {
    if (d <= 0 || pick(3) == 0) return pick(2) ? svar() : constant();
    switch (pick(7)) {
      case 0: return "(" + sexpr(d - 1) + " + " + sexpr(d - 1) + ")";
      case 1: return "(" + sexpr(d - 1) + " * " + sexpr(d - 1) + ")";
      case 2: return "(" + sexpr(d - 1) + " - " + sexpr(d - 1) + ")";
      case 3: return "(" + sexpr(d - 1) + " / ((" + sexpr(d - 1) + " & 7) + 1))";
      case 4: return "(" + sexpr(d - 1) + " < " + sexpr(d - 1) + " ? " + sexpr(d - 1) + " : " + sexpr(d - 1) + ")";
      case 5: return "smix(" + sexpr(d - 1) + ", " + sexpr(d - 1) + ")";
      default: return "reduceMax(" + pexpr(d - 1) + " & 255)";
    }
  }

  std::string pexpr(int d) {
    if (d <= 0 || pick(3) == 0) {
      switch (pick(4)) {
        case 0: return pvar();
        case 1: return constant();
        case 2: return svar();
        default: return "iproc";
      }
    }
    switch (pick(14)) {
      case 12: return "walk(" + pexpr(d - 1) + ")";
      case 13: return "(c0 + " + pexpr(d - 1) + ")";
      case 0: return "(" + pexpr(d - 1) + " + " + pexpr(d - 1) + ")";
      case 1: return "(" + pexpr(d - 1) + " - " + pexpr(d - 1) + ")";
      case 2: return "(" + pexpr(d - 1) + " * " + pexpr(d - 1) + ")";
      case 3: return "(" + pexpr(d - 1) + " ^ " + pexpr(d - 1) + ")";
      case 4: return "(" + pexpr(d - 1) + " % ((" + pexpr(d - 1) + " & 15) + 1))";
      case 5: return "(" + pexpr(d - 1) + " > " + pexpr(d - 1) + ")";
      case 6: return "(" + pexpr(d - 1) + " ? " + pexpr(d - 1) + " : " + pexpr(d - 1) + ")";
      case 7: return "(" + pexpr(d - 1) + " && " + pexpr(d - 1) + ")";
      case 8: return "mix(" + pexpr(d - 1) + ", " + sexpr(d - 1) + ")";
      case 9: return "xnetE[1]." + pvar();
      case 10: return "table[" + pexpr(d - 1) + " & 7]";
      default: return "scanAdd(" + pexpr(d - 1) + " & 3)";
    }
  }

  std::string indent(int level) { return std::string(2 * level + 2, ' '); }

  std::string block(int level, bool in_plural_loop) {
    std::string s = "{\n";
    int n = 1 + pick(3);
    for (int i = 0; i < n; ++i) s += stmt(level + 1, in_plural_loop);
    return s + indent(level) + "}\n";
  }

  // One statement; `in_plural_loop`: break/continue may appear (under plural ifs too).
  std::string stmt(int level, bool in_plural_loop) {
    std::string in = indent(level);
    int choice = depth_ >= 3 ? pick(4) : pick(16);
    switch (choice) {
      case 14: {
        // A plural switch (iproc makes it plural whatever pexpr gives): break leaves it,
        // continue (in a plural loop) the iteration.
        ++depth_;
        std::string s = in + "switch ((" + pexpr(2) + " + iproc) & 3) {\n";
        int def = pick(5);
        for (int c = 0; c < 4; ++c) {
          s += in + (c == def ? "default:\n" : "case " + std::to_string(c) + ":\n");
          s += stmt(level + 1, in_plural_loop);
          if (pick(2)) s += indent(level + 1) + "break;\n";
        }
        --depth_;
        return s + in + "}\n";
      }
      case 15: {
        // A singular switch: a compare chain on the ACU; its breaks stand outside plural control.
        ++depth_;
        std::string s = in + "switch (" + sexpr(2) + " & 3) {\n";
        for (int c = 0; c < 3; ++c) {
          s += in + (c == 2 ? "default:\n" : "case " + std::to_string(c) + ":\n") + stmt(level + 1, false);
          if (pick(2)) s += indent(level + 1) + "break;\n";
        }
        --depth_;
        return s + in + "}\n";
      }
      case 10: return in + "xnet" + std::string(pick(2) ? "W" : "SE") + "[" + std::to_string(pick(3)) + "]." + pvar() + " = " + pexpr(2) + ";\n";
      case 11: return in + pvar() + (pick(2) ? " += " : " ^= ") + pexpr(2) + ";\n";
      case 12: return in + "c0 = " + pexpr(2) + ";\n";
      case 13: {
        std::string v = pvar();
        const char* forms[] = {"++", "--"};
        return in + (pick(2) ? forms[pick(2)] + v : v + forms[pick(2)]) + ";\n";
      }
      case 0: case 1: return in + pvar() + " = " + pexpr(3) + ";\n";
      case 2: return in + svar() + " = " + sexpr(2) + ";\n";
      case 3:
        if (in_plural_loop && pick(2)) return in + (pick(2) ? "break;\n" : "continue;\n");
        return in + "d0 = d0 * 0.5 + " + pvar() + ";\n";
      case 4: case 5: {
        ++depth_;
        std::string s = in + "if (" + pexpr(2) + ") " + block(level, in_plural_loop);
        if (pick(2)) s += in + "else " + block(level, in_plural_loop);
        --depth_;
        return s;
      }
      case 6: {
        // A plural loop bounded by its own counter, which the body never writes.
        ++depth_;
        std::string w = "w" + std::to_string(depth_);
        std::string s = in + w + " = 0;\n" + in + "while (" + w + " < ((" + pvar() + " & 3) + 1)) {\n" + indent(level + 1) + w + "++;\n";
        int n = 1 + pick(3);
        for (int i = 0; i < n; ++i) s += stmt(level + 1, true);
        --depth_;
        return s + in + "}\n";
      }
      case 7: {
        ++depth_;
        std::string k = "k" + std::to_string(depth_);
        std::string s = in + "for (" + k + " = 0; " + k + " < 3; " + k + "++) " + block(level, false);
        --depth_;
        return s;
      }
      case 8: {
        ++depth_;
        std::string s = in + "all " + block(level, false);
        --depth_;
        return s;
      }
      default: return in + "router[(iproc + " + std::to_string(pick(50)) + ") % nproc].table[" + pexpr(1) + " & 7] = " + pexpr(2) + ";\n";
    }
  }

  std::mt19937 rng_;
  int depth_ = 0;
};

// ---------------------------------------------------------------------------- host-evaluated
// Each statement and expression is generated with a function that computes it on the host for
// one PE: the program is run there as sequential C, PE by PE, with that PE's iproc. That is what
// MPL means as long as singular variables change only outside plural control (a singular
// statement under plural control runs once, whoever is active), which the generator keeps to:
// singular assignments and gotos appear only where control is singular.
constexpr int kGotoCounters = 8;

struct Env {
  int32_t iproc = 0;
  int32_t a[4] = {}, s[4] = {};  // plural and singular variables
  int32_t k[6] = {}, w[6] = {};  // singular and plural loop counters, one per nesting depth
  int32_t g[kGotoCounters] = {};  // the counters of backward gotos
  int32_t u = 0;                   // the plural union's bits: union halves { int i; short h[2]; }
};

enum class Sig { Normal, Break, Continue, Goto };
struct Flow {
  Sig sig = Sig::Normal;
  int label = -1;  // Goto
};

using ExprFn = std::function<int32_t(const Env&)>;
struct Ex {
  std::string text;
  ExprFn eval;
  bool plural = false;  // names a plural variable (MPL makes it plural)
};
// One entry of a block: a statement, or a goto label (run is empty).
struct Item {
  std::string text;
  std::function<Flow(Env&)> run;
  int label = -1;
};
using Items = std::vector<Item>;

// A block runs its statements in order; a goto to one of its labels resumes after the label,
// a goto to a label further out leaves the block.
Flow run_items(const Items& items, Env& e) {
  for (size_t i = 0; i < items.size(); ++i) {
    if (!items[i].run) continue;
    Flow f = items[i].run(e);
    if (f.sig == Sig::Goto) {
      size_t j = 0;
      while (j < items.size() && items[j].label != f.label) ++j;
      if (j < items.size()) {
        i = j;
        continue;
      }
    }
    if (f.sig != Sig::Normal) return f;
  }
  return {};
}

int32_t wrap(int64_t v) { return int32_t(uint32_t(uint64_t(v))); }

class ControlGenerator {
 public:
  explicit ControlGenerator(uint32_t seed) : rng_(seed) {}

  std::string program() {
    Ctx top;
    body_ = std::make_shared<Items>(items(top, 6));
    std::string o =
        "typedef plural int pint;\n"
        "typedef int sint;\n"
        "enum { K0 = 3, K1, K2 = -2, K3 };\n"
        "union halves { int i; short h[2]; };\n"
        "plural int out[5];\n"
        "void main() {\n"
        "  pint a0 = iproc, a1 = iproc * 3 - 700, a2 = iproc % 17, a3 = 5;\n"
        "  sint s0 = 7, s1 = -3, s2 = 100, s3 = 0;\n"
        "  int k1, k2, k3, k4, k5, g0, g1, g2, g3, g4, g5, g6, g7;\n"
        "  plural int w1, w2, w3, w4, w5;\n"
        "  plural union halves pu;\n"
        "  pu.i = iproc * 77;\n";
    for (const Item& it : *body_) o += it.text;
    o += "  out[0] = a0; out[1] = a1; out[2] = a2; out[3] = a3; out[4] = pu.i;\n"
         "  printf(\"%d %d %d %d\\n\", s0, s1, s2, s3);\n"
         "}\n";
    return o;
  }

  // The program on PE p: its plural results, and the singular ones.
  Env run(uint32_t p) const {
    Env e;
    e.iproc = int32_t(p);
    e.a[0] = int32_t(p);
    e.a[1] = wrap(int64_t(p) * 3 - 700);
    e.a[2] = int32_t(p % 17);
    e.a[3] = 5;
    e.s[0] = 7;
    e.s[1] = -3;
    e.s[2] = 100;
    e.s[3] = 0;
    e.u = wrap(int64_t(p) * 77);
    run_items(*body_, e);
    return e;
  }

 private:
  // Where a statement stands: how much plural control is around it, and what break and
  // continue would leave (0 nothing, 1 a plural loop or switch, 2 a singular one), and whether
  // plural control lies between (then only a plural target may be left).
  struct Ctx {
    int plural = 0;
    int brk = 0, cont = 0;
    bool brk_crossed = false, cont_crossed = false;
    int depth = 0;
  };
  static Ctx in_plural(Ctx c) {
    ++c.plural;
    c.brk_crossed = c.cont_crossed = true;
    ++c.depth;
    return c;
  }

  int pick(int n) { return int(rng_() % uint32_t(n)); }
  std::string ind(const Ctx& c) { return std::string(2 * c.depth + 2, ' '); }

  // ---- expressions
  Ex leaf(bool plural) {
    int n = pick(plural ? 7 : 3);
    switch (n) {
      case 0: { int k = pick(4); return {"s" + std::to_string(k), [k](const Env& e) { return e.s[k]; }}; }
      case 1: { int v = pick(41) - 20; return {std::to_string(v), [v](const Env&) { return v; }}; }
      case 2: {
        static const int kEnum[] = {3, 4, -2, -1};
        int k = pick(4), v = kEnum[k];
        return {"K" + std::to_string(k), [v](const Env&) { return v; }};
      }
      case 3: case 4: { int k = pick(4); return {"a" + std::to_string(k), [k](const Env& e) { return e.a[k]; }, true}; }
      case 5: return {"iproc", [](const Env& e) { return e.iproc; }, true};
      default: {
        int h = pick(3);
        if (h == 2) return {"pu.i", [](const Env& e) { return e.u; }, true};
        return {"pu.h[" + std::to_string(h) + "]", [h](const Env& e) { return int32_t(int16_t(uint16_t(uint32_t(e.u) >> (16 * h)))); }, true};
      }
    }
  }

  Ex expr(bool plural, int d) {
    if (d <= 0 || pick(3) == 0) return leaf(plural);
    Ex x = expr(plural, d - 1), y = expr(plural, d - 1);
    Ex r = op(x, y, plural, d);
    r.plural = x.plural || y.plural || r.plural;
    return r;
  }

  Ex op(const Ex& x, const Ex& y, bool plural, int d) {
    ExprFn a = x.eval, b = y.eval;
    switch (pick(9)) {
      case 0: return {"(" + x.text + " + " + y.text + ")", [a, b](const Env& e) { return wrap(int64_t(a(e)) + b(e)); }};
      case 1: return {"(" + x.text + " - " + y.text + ")", [a, b](const Env& e) { return wrap(int64_t(a(e)) - b(e)); }};
      case 2: return {"(" + x.text + " * " + y.text + ")", [a, b](const Env& e) { return wrap(int64_t(a(e)) * b(e)); }};
      case 3: return {"(" + x.text + " ^ " + y.text + ")", [a, b](const Env& e) { return a(e) ^ b(e); }};
      case 4: return {"(" + x.text + " % ((" + y.text + " & 15) + 1))", [a, b](const Env& e) { return a(e) % ((b(e) & 15) + 1); }};
      case 5: return {"(" + x.text + " < " + y.text + ")", [a, b](const Env& e) { return int32_t(a(e) < b(e)); }};
      case 6: return {"(" + x.text + " == " + y.text + ")", [a, b](const Env& e) { return int32_t(a(e) == b(e)); }};
      case 7: {
        Ex z = expr(plural, d - 1);
        ExprFn c = z.eval;
        return {"(" + x.text + " ? " + y.text + " : " + z.text + ")", [a, b, c](const Env& e) { return a(e) ? b(e) : c(e); }, z.plural};
      }
      default: return {"(" + x.text + " & " + y.text + ")", [a, b](const Env& e) { return a(e) & b(e); }};
    }
  }

  // ---- statements
  static Item stmt(std::string text, std::function<Flow(Env&)> run) { return Item{std::move(text), std::move(run), -1}; }
  static std::string block_text(const Items& body, const std::string& in) {
    std::string s = "{\n";
    for (const Item& it : body) s += it.text;
    return s + in + "}\n";
  }

  Items items(const Ctx& c, int n) {
    Items out;
    for (int i = 0; i < n; ++i) {
      Items more = statement(c);
      for (Item& it : more) out.push_back(std::move(it));
    }
    return out;
  }
  std::shared_ptr<Items> body(const Ctx& c) { return std::make_shared<Items>(items(c, 1 + pick(2))); }

  Items statement(const Ctx& c) {
    std::string in = ind(c);
    bool deep = c.depth >= 4;
    int choice = deep ? pick(4) : pick(14);
    switch (choice) {
      case 0: case 1: {  // plural assignment
        int k = pick(4);
        Ex v = expr(true, 3);
        ExprFn f = v.eval;
        if (pick(3) == 0)
          return {stmt(in + "a" + std::to_string(k) + " += " + v.text + ";\n", [k, f](Env& e) { e.a[k] = wrap(int64_t(e.a[k]) + f(e)); return Flow{}; })};
        return {stmt(in + "a" + std::to_string(k) + " = " + v.text + ";\n", [k, f](Env& e) { e.a[k] = f(e); return Flow{}; })};
      }
      case 2: {  // a singular assignment, where control is singular
        if (c.plural != 0) return union_or_jump(c);
        int k = pick(4);
        Ex v = expr(false, 2);
        ExprFn f = v.eval;
        return {stmt(in + "s" + std::to_string(k) + " = " + v.text + ";\n", [k, f](Env& e) { e.s[k] = f(e); return Flow{}; })};
      }
      case 3: return union_or_jump(c);
      case 4: case 5: {  // if / else, plural or singular
        bool plural = choice == 4;
        Ex cond = expr(plural, 2);
        Ctx inner = plural ? in_plural(c) : c;
        if (!plural) ++inner.depth;
        auto then_b = body(inner);
        std::shared_ptr<Items> else_b = pick(2) ? body(inner) : nullptr;
        std::string text = in + "if (" + cond.text + ") " + block_text(*then_b, in);
        if (else_b) text += in + "else " + block_text(*else_b, in);
        ExprFn f = cond.eval;
        return {stmt(text, [f, then_b, else_b](Env& e) {
          if (f(e)) return run_items(*then_b, e);
          return else_b ? run_items(*else_b, e) : Flow{};
        })};
      }
      case 6: {  // a plural loop, bounded by a counter the body does not write
        Ctx inner = c;
        ++inner.plural;
        ++inner.depth;
        inner.brk = inner.cont = 1;
        inner.brk_crossed = inner.cont_crossed = false;
        int d = inner.depth;
        Ex bound = expr(true, 1);
        auto b = body(inner);
        std::string w = "w" + std::to_string(d);
        std::string text = in + w + " = 0;\n" + in + "while (" + w + " < ((" + bound.text + ") & 3) + 1) {\n" + ind(inner) + w + "++;\n";
        for (const Item& it : *b) text += it.text;
        ExprFn f = bound.eval;
        return {stmt(text + in + "}\n", [d, f, b](Env& e) {
          e.w[d] = 0;
          while (e.w[d] < (f(e) & 3) + 1) {
            e.w[d]++;
            Flow r = run_items(*b, e);
            if (r.sig == Sig::Break) break;
            if (r.sig == Sig::Goto) return r;
          }
          return Flow{};
        })};
      }
      case 7: {  // a singular loop
        Ctx inner = c;
        ++inner.depth;
        inner.brk = inner.cont = 2;
        inner.brk_crossed = inner.cont_crossed = false;
        int d = inner.depth;
        auto b = body(inner);
        std::string k = "k" + std::to_string(d);
        std::string text = in + "for (" + k + " = 0; " + k + " < 3; " + k + "++) " + block_text(*b, in);
        return {stmt(text, [d, b](Env& e) {
          for (e.k[d] = 0; e.k[d] < 3; e.k[d]++) {
            Flow r = run_items(*b, e);
            if (r.sig == Sig::Break) break;
            if (r.sig == Sig::Goto) return r;
          }
          return Flow{};
        })};
      }
      case 8: case 9: return {switch_stmt(c, choice == 8)};
      default:
        if (c.plural == 0 && goto_counters_ < kGotoCounters) return goto_pattern(c);
        return statement(c);
    }
  }

  // break or continue under an if where one may leave (the if plural only when what it leaves
  // is plural), else a write to the plural union through either member.
  Items union_or_jump(const Ctx& c) {
    std::string in = ind(c);
    bool can_break = c.brk && (c.brk == 1 || !c.brk_crossed), can_cont = c.cont && (c.cont == 1 || !c.cont_crossed);
    if ((can_break || can_cont) && pick(2)) {
      bool b = can_break && (!can_cont || pick(2));
      bool plural_target = (b ? c.brk : c.cont) == 1;
      Ex cond = expr(plural_target && pick(2), 2);
      ExprFn f = cond.eval;
      Sig sig = b ? Sig::Break : Sig::Continue;
      return {stmt(in + "if (" + cond.text + ") " + (b ? "break;\n" : "continue;\n"), [f, sig](Env& e) { return f(e) ? Flow{sig, -1} : Flow{}; })};
    }
    int h = pick(3);
    Ex v = expr(true, 2);
    ExprFn f = v.eval;
    if (h == 2) return {stmt(in + "pu.i = " + v.text + ";\n", [f](Env& e) { e.u = f(e); return Flow{}; })};
    return {stmt(in + "pu.h[" + std::to_string(h) + "] = " + v.text + ";\n", [f, h](Env& e) {
      uint32_t mask = 0xffffu << (16 * h);
      e.u = int32_t((uint32_t(e.u) & ~mask) | (uint32_t(uint16_t(f(e))) << (16 * h)));
      return Flow{};
    })};
  }

  // A switch on (value & 7): groups of one or two labels (some spelled as enumerators), a
  // default anywhere or none, bodies that break or fall through.
  Item switch_stmt(const Ctx& c, bool plural) {
    struct Group {
      std::vector<int> labels;
      bool is_default = false;
      std::shared_ptr<Items> body;
    };
    Ctx inner = plural ? in_plural(c) : c;
    if (!plural) ++inner.depth;
    inner.brk = plural ? 1 : 2;
    inner.brk_crossed = false;
    Ex v = expr(plural, 2);
    if (plural && !v.plural) v = {"(" + v.text + " + (iproc & 0))", v.eval, true};  // a plural switch for certain
    std::vector<int> values = {0, 1, 2, 3, 4, 5, 6, 7};
    std::shuffle(values.begin(), values.end(), rng_);
    int ngroups = 1 + pick(4), used = 0, def = pick(ngroups + 1);  // def == ngroups: no default
    auto groups = std::make_shared<std::vector<Group>>();
    std::string in = ind(c), text = in + "switch ((" + v.text + ") & 7) {\n";
    for (int g = 0; g < ngroups; ++g) {
      Group gr;
      gr.is_default = g == def;
      int nl = gr.is_default ? pick(2) : 1 + pick(2);
      for (int l = 0; l < nl; ++l) gr.labels.push_back(values[used++]);
      for (int l : gr.labels) text += in + "case " + (l == 3 ? std::string("K0") : l == 4 ? std::string("K1") : std::to_string(l)) + ":\n";
      if (gr.is_default) text += in + "default:\n";
      Items b = items(inner, pick(3));
      if (pick(2)) b.push_back(stmt(ind(inner) + "break;\n", [](Env&) { return Flow{Sig::Break, -1}; }));
      for (const Item& it : b) text += it.text;
      gr.body = std::make_shared<Items>(std::move(b));
      groups->push_back(std::move(gr));
    }
    ExprFn f = v.eval;
    return stmt(text + in + "}\n", [f, groups](Env& e) {
      int32_t x = f(e) & 7;
      size_t start = groups->size();
      for (size_t g = 0; g < groups->size() && start == groups->size(); ++g)
        for (int l : (*groups)[g].labels)
          if (l == x) start = g;
      for (size_t g = 0; g < groups->size() && start == groups->size(); ++g)
        if ((*groups)[g].is_default) start = g;
      for (size_t g = start; g < groups->size(); ++g) {
        Flow r = run_items(*(*groups)[g].body, e);
        if (r.sig == Sig::Break) return Flow{};
        if (r.sig != Sig::Normal) return r;  // continue and goto leave the switch
      }
      return Flow{};
    });
  }

  // Gotos where control is singular: a forward skip, a backward loop bounded by its own
  // counter, a jump out of a singular loop. The labels stand in the block around.
  Items goto_pattern(const Ctx& c) {
    std::string in = ind(c);
    int label = ++labels_;
    std::string name = "L" + std::to_string(label);
    Item target{in + name + ": ;\n", nullptr, label};
    Ctx inner = c;
    ++inner.depth;
    switch (pick(3)) {
      case 0: {
        Ex cond = expr(false, 2);
        ExprFn f = cond.eval;
        Items out{stmt(in + "if (" + cond.text + ") goto " + name + ";\n", [f, label](Env& e) { return f(e) ? Flow{Sig::Goto, label} : Flow{}; })};
        for (Item& it : items(inner, 1 + pick(2))) out.push_back(std::move(it));
        out.push_back(std::move(target));
        return out;
      }
      case 1: {
        int g = goto_counters_++;
        std::string gv = "g" + std::to_string(g);
        Items out{stmt(in + gv + " = 0;\n", [g](Env& e) { e.g[g] = 0; return Flow{}; }), target};
        for (Item& it : items(inner, 1 + pick(2))) out.push_back(std::move(it));
        out.push_back(stmt(in + "if (++" + gv + " < 3) goto " + name + ";\n", [g, label](Env& e) { return ++e.g[g] < 3 ? Flow{Sig::Goto, label} : Flow{}; }));
        return out;
      }
      default: {
        inner.brk = inner.cont = 2;
        inner.brk_crossed = inner.cont_crossed = false;
        int d = inner.depth;
        Items b = items(inner, pick(2));
        Ex cond = expr(false, 2);
        ExprFn f = cond.eval;
        b.push_back(stmt(ind(inner) + "if (" + cond.text + ") goto " + name + ";\n", [f, label](Env& e) { return f(e) ? Flow{Sig::Goto, label} : Flow{}; }));
        for (Item& it : items(inner, pick(2))) b.push_back(std::move(it));
        auto bp = std::make_shared<Items>(std::move(b));
        std::string k = "k" + std::to_string(d);
        Items out{stmt(in + "for (" + k + " = 0; " + k + " < 3; " + k + "++) " + block_text(*bp, in), [d, bp](Env& e) {
          for (e.k[d] = 0; e.k[d] < 3; e.k[d]++) {
            Flow r = run_items(*bp, e);
            if (r.sig == Sig::Break) break;
            if (r.sig == Sig::Goto) return r;
          }
          return Flow{};
        })};
        out.push_back(std::move(target));
        return out;
      }
    }
  }

  std::mt19937 rng_;
  std::shared_ptr<Items> body_;
  int labels_ = 0;
  int goto_counters_ = 0;
};

// The test suite's share; MPLC_RANDOM_PROGRAMS=N runs more (a longer search).
constexpr uint32_t kPrograms = 40;
uint32_t programs() {
  const char* n = std::getenv("MPLC_RANDOM_PROGRAMS");
  return n ? uint32_t(std::strtoul(n, nullptr, 10)) : kPrograms;
}

}  // namespace

TEST(RandomPrograms, SameOutputAtEveryLevelAndOnAStarvedTarget) {
  for (uint32_t seed = 1; seed <= programs(); ++seed) {
    std::string src = Generator(seed).program();
    SCOPED_TRACE("seed " + std::to_string(seed) + ":\n" + src);
    MplRun r = run_levels(src);
    EXPECT_FALSE(r.console.empty());
    if (::testing::Test::HasFailure()) break;  // one failing program is enough to read
  }
}

// The generator indexes its arrays in range (`& 7`, `% nproc`): with --check-bounds on, the same
// programs run to the same output in the same cycles, at the level that checks by default and
// at the optimised one.
TEST(RandomPrograms, InRangeIndicesNeverTripTheBoundsCheck) {
  for (uint32_t seed = 1; seed <= programs(); ++seed) {
    std::string src = Generator(seed).program();
    SCOPED_TRACE("seed " + std::to_string(seed) + ":\n" + src);
    for (int level : {0, 2}) {
      MplRun plain = run_mpl(src, level);
      MplRun checked = run_mpl(src, level, "mp1-1k", nullptr, Fidelity::Analytic, /*check_bounds=*/true);
      EXPECT_EQ(checked.fault, "") << "-O" << level;
      EXPECT_EQ(checked.console, plain.console) << "-O" << level;
      EXPECT_EQ(checked.cycles, plain.cycles) << "-O" << level;
    }
    if (::testing::Test::HasFailure()) break;
  }
}

TEST(RandomPrograms, SwitchGotoEnumTypedefUnionMatchTheHost) {
  for (uint32_t seed = 1; seed <= programs() * 3 / 4; ++seed) {
    ControlGenerator gen(seed);
    std::string src = gen.program();
    SCOPED_TRACE("seed " + std::to_string(seed) + ":\n" + src);
    MplRun r = run_levels(src);
    Env first = gen.run(0);
    EXPECT_EQ(r.console, std::to_string(first.s[0]) + " " + std::to_string(first.s[1]) + " " + std::to_string(first.s[2]) + " " +
                             std::to_string(first.s[3]) + "\n");
    std::vector<std::vector<int32_t>> out;
    for (int k = 0; k < 5; ++k) out.push_back(r.plural<int32_t>("out", k));
    for (uint32_t p = 0; p < r.npe() && !::testing::Test::HasFailure(); ++p) {
      Env e = gen.run(p);
      for (int k = 0; k < 4; ++k) ASSERT_EQ(e.s[k], first.s[k]) << "the generator let a singular value depend on the PE";
      for (int k = 0; k < 4; ++k) EXPECT_EQ(out[k][p], e.a[k]) << "a" << k << " on PE " << p;
      EXPECT_EQ(out[4][p], e.u) << "pu.i on PE " << p;
    }
    if (::testing::Test::HasFailure()) break;
  }
}
