// `mpsim render`: the paper's renderer on a simulated machine. The front end lays the volume
// out over the PEs, compiles programs/volren/render.mpl for the frame (its sizes are constants),
// loads the volume and the frame's parameters, runs the machine, reads the warped volume and
// the image back, and checks them against the host golden model bit for bit.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "programs/volren/driver/layout.h"
#include "programs/volren/frontend/golden.h"
#include "programs/volren/frontend/image_io.h"
#include "sim/host/session.h"

namespace mpsim::volren {

struct RenderRequest {
  std::string machine = "mp1-16k";
  std::vector<std::string> sets;  // --set key=value
  std::string volume = "phantom:sphere:128";
  Filter filter = Filter::Foh;
  Compositing compositing = Compositing::Over;
  Arithmetic arithmetic = Arithmetic::Float32;
  ShearSequence sequence = ShearSequence::ULUConditioned;
  EulerDegrees rotation;
  ClusterMapping mapping = ClusterMapping::Linear;
  int shorter_axis = 2;       // the axis with fewer processor divisions
  bool optimised = true;      // -O2 (registers, shifts) or the general -O0 build
  bool pps_in_frame = false;  // the frame timer includes PPS
  // Where the shaded volume comes from: the machine runs PPS (machine), or the front end loads
  // the golden model's PPS, bit-exact with the machine's (golden: the frame is the same, PPS is
  // not simulated; timing studies of a frame that excludes PPS need no more).
  enum class PpsSource { Machine, Golden };
  PpsSource pps = PpsSource::Machine;
  // Run every pass of the shear sequence whatever the angle, as a program looping over a fixed
  // sequence does (the paper's timed code: "the eight passes ... which we use in our
  // permutation calculation"): passes the decomposition leaves out (a zero angle) run as
  // identity shears. Off: only the steps the decomposition needs.
  bool fixed_passes = true;
  // Samples that stay on their PE are stored or read locally, and router operations no PE
  // needs are skipped: the identity view then communicates nothing (a reading of the paper's
  // "router start-up penalty and/or the rule overhead account for the rest of the difference").
  enum class LocalFastPath { None, Foh, Both };
  LocalFastPath local_fast_path = LocalFastPath::None;
  // The permutation warp also sends the edge ring the data needs (golden.h EdgeRing): the
  // samples at faces the data reaches. Off: only the volume's voxels, as the paper's program.
  bool edge_ring = true;
  bool check_golden = true;   // compare with the host golden model
  bool explain_memory = false;  // list what each PE's memory holds, array by array
  RunOptions run;             // fidelity, trace, VCD, heat map, SystemC or plain, console
  // Programmatic use (the filter-error study): a volume and a view given in memory instead of
  // `volume` and the default view of `rotation`; and the data itself warped (no shading:
  // opacity is the sample's value), as the paper's section 4 measures its filters.
  const Volume* volume_data = nullptr;
  const ViewSpec* view = nullptr;
  bool warp_data = false;
  std::string image_path, dump_warped, stats_path;
  PixelFormat image_format = PixelFormat::U8;
};

struct RenderOutcome {
  double frame_seconds = 0, warp_seconds = 0, pps_seconds = 0;  // the program's dpuTimer figures
  int64_t sent = 0, dropped = 0;
  EdgeRing ring;  // the permutation warp's
  bool golden_checked = false, golden_equal = false;
  std::string golden_difference;  // the first difference, when not equal
  Layout layout;
  Image image;
  Volume warped_alpha, warped_intensity;  // the screen volume before compositing
  nlohmann::json stats;  // the stats JSON (sim/stats/stats.h) with a "render" section
  std::string model_toml;  // the effective machine model, loadable again
  // With req.run.profile: the profile file's JSON (sim/stats/profile.h) and its costliest lines.
  nlohmann::json profile;
  std::string profile_summary;
  std::string memory_listing;  // with req.explain_memory: isa::describe_pe_memory
};

// Throws UserError for anything the user gave that cannot be rendered (volume, options, a
// volume that does not fit the machine), naming what and why.
RenderOutcome render_on_machine(const RenderRequest& req);

// The source of the renderer (programs/volren/render.mpl), found in the source tree.
std::string renderer_source_path();

}  // namespace mpsim::volren
