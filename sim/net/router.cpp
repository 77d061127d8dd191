#include "sim/net/router.h"


namespace mpsim {

using isa::Opcode;

RouterCore::RouterCore(PeArrayCore& pe, const RouterNetworkParams& params)
    : pe_(pe), net_(params), dst_(pe.npe()), addr_(pe.npe()), active_(pe.npe()) {}

RouterOpRecord RouterCore::execute(const isa::Instr& in, const uint32_t* s, Fidelity fidelity) {
  const bool fetch = in.op == Opcode::RFETCH;
  const uint32_t n = pe_.npe();
  const uint8_t* en = pe_.enable();
  const uint32_t* pe_reg = pe_.reg(fetch ? in.b : in.a);  // the other PE's number
  const uint32_t base = uint32_t((in.d == isa::kNoReg ? 0 : s[in.d]) + uint64_t(in.imm));
  const uint32_t* index = in.c == isa::kNoReg ? nullptr : pe_.reg(in.c);
  const unsigned bytes = isa::width_bytes(in.t);

  for (uint32_t i = 0; i < n; ++i) {
    active_[i] = en[i];
    if (!en[i]) continue;
    uint32_t other = pe_reg[i];
    if (other >= n)
      throw PeFault(i, pe_.pe_name(i) + ": router " + (fetch ? "source" : "destination") + " PE " + std::to_string(other) +
                           " out of range (nproc is " + std::to_string(n) + ")");
    uint32_t a = base + (index ? index[i] : 0);
    if (uint64_t(a) + bytes > pe_.memory_bytes() || a % bytes) {
      try {
        pe_.check_address(other, a, bytes);
      } catch (const PeFault& f) {
        throw PeFault(i, pe_.pe_name(i) + ": router " + (fetch ? "fetch from " : "send to ") + f.what());
      }
    }
    dst_[i] = other;
    addr_[i] = a;
  }

  RouterOpRecord rec;
  rec.fetch = fetch;
  rec.data_bits = isa::width_bits(in.t);
  // A direct address is the same instruction field on every PE: only a per-PE address travels.
  if (index) {
    uint32_t abits = 0;
    while ((uint64_t(1) << abits) < pe_.memory_bytes()) ++abits;
    rec.addr_bits = abits;
  }
  RouterRequest req;
  req.npe = n;
  req.dst_pe = dst_.data();
  req.active = active_.data();
  req.data_bits = rec.data_bits;
  req.addr_bits = rec.addr_bits;
  req.fetch = fetch;
  rec.net = net_.resolve(req, fidelity);
  rec.payload_bits = rec.net.messages * rec.data_bits;

  isa::DataType t = in.t;
  if (fetch) {
    // Replies come back to the requesters; reads do not depend on order.
    pe_.gather_mem(dst_.data(), addr_.data(), active_.data(), n, t, pe_.reg(in.a), isa::is_wide(t) ? pe_.reg(in.a + 1) : nullptr);
    return rec;
  }

  // Sends land in PE order, so the highest-numbered sender to an address is the one that stays.
  pe_.scatter_mem(dst_.data(), addr_.data(), active_.data(), n, t, pe_.reg(in.b), isa::is_wide(t) ? pe_.reg(in.b + 1) : nullptr);
  return rec;
}

}  // namespace mpsim
