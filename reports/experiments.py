"""The report's experiments, declared as data.

A cell is one `mpsim` invocation; a point is a cell plus the labels the report reads it by
(filter, axes, angle, size, ...). Cells with the same command line are one cell, whichever
experiments share them: Table IV's cells are also Figure 9's, Table V's 128^3 row and the
cycle level of the fidelity comparison. `quick=True` marks the points `make report-quick` runs.

Render experiments need `mpsim render`; until it exists they are skipped with a note, and the
example-program experiments at the end keep the pipeline honest (run, cache, re-cost, report).
"""
from mpsim_report.cells import RENDER, RUN, Cell, Point
from mpsim_report.declare import Calibration, Experiment, FittedParameter, Plan, QualitySource, Sensitivity, Switch
from mpsim_report.paths import REPO_ROOT, repo_relative

# --- the paper's setting -------------------------------------------------------------------

PAPER_MACHINE = "mp1-16k"       # every timing table is the optimised code on the 16K MP-1
# The paper timed "128^3 byte volumes" without naming the data. The renderer's SIMD code spends
# the same time whatever the voxel values (no data-dependent early exits), so the cube phantom at
# 8 bits (`bytes:N`) stands for them; the MRI head is rendered for the pictures.
TIMING_VOLUME = "bytes:{size}"
# The readings of what the paper leaves open that every timing cell uses (each argued in
# SWITCHES below; the switch experiments vary one at a time). Passed explicitly, so that the
# report does not depend on the renderer's own defaults (which suit pictures).
TIMING_DEFAULTS = (
    ("sequence", "nine-shear"),     # "the eight passes from [27], which we use in our permutation calculation"
    ("passes", "fixed"),            # a compiled loop over that sequence runs every pass at every angle
    ("composite", "max"),           # "We take advantage of the MasPar instruction ScanMax"
    ("arith", "float32"),
    ("mapping", "z-in-cluster"),
    ("local-fast-path", "foh"),     # the permutation code short-circuits the identity view
    ("pps-in-frame", "no"),         # Table V: rendering minus warping only is the 5 ms of compositing
    ("check", "no"),                # the golden comparison is the test suite's job, not the timing's
    # With PPS outside the frame its result is all the frame needs: the front end loads the golden
    # model's shading (bit-exact with the machine's, tests/render) instead of simulating it.
    ("pps", "golden"),
)
TIMED_FILTERS = ("foh", "zoh")  # the paper's "trilinear" is the first order hold
AXIS_SETS = ("x", "y", "z", "xyz")
TABLE4_SIZE = 128
TABLE4_ANGLES = (0, 20, 40, 60, 80)
FIGURE9_ANGLES = tuple(range(0, 91, 5))
TABLE5_SIZES = (32, 64, 128, 256)
# Table V is "the mean over all angles", angles unnamed. We take Table IV's rotations (the
# identity, and 20 to 80 degrees in 20-degree steps about x, y, z and all three: 17 rotations),
# the set the paper sampled for its other table; its 128^3 row then is the mean of Table IV's.
TABLE5_ANGLES = TABLE4_ANGLES
FRAME_RATE_SIZES = (32, 128)    # the sizes the text quotes frame rates for
# The fidelity comparison covers Table IV and the Table V sizes up to 128^3 (256^3 at every level
# would alone exceed the full run's 30-minute budget on two cores).
FIDELITY_LEVELS_TIMED = ("analytic", "cycle")
FIDELITY_FLOOR = "functional"
FIDELITY_MAX_SIZE = 128
# Switch variants are timed where Table IV's pattern is most telling, at fewer angles to fit the
# budget: the identity, the middle and the end of the table's range.
SWITCH_ANGLES = (0, 40, 80)
SENSITIVITY_PERCENT = 20        # each cost parameter moved by this much either way
SENSITIVITY_ROTATION_DEG = 40   # about all three axes: a typical, congested view
# Parameters whose allowed values come in steps (the model refuses the others): a PE-memory path
# is a whole number of bytes wide.
PARAMETER_STEPS = {"cost.mem.path_bits": 8}
MULTIPASS_SIZE = 128
# The multipass filter on the machine fetches every sample through the router twice per pass (a
# general implementation, not a tuned one): a 128^3 frame costs about 30 host seconds, so it is
# timed at the identity and at 40 degrees only.
MULTIPASS_ON_MACHINE = True
MULTIPASS_ANGLES = (0, 40)


def rotation(axes: str, angle: int) -> tuple:
    """The --rotate X,Y,Z degrees of a Table IV row: one axis, or the same angle about all three."""
    if axes == "xyz":
        return (angle, angle, angle)
    return tuple(angle if a == axes else 0 for a in "xyz")


def rotations(axis_sets, angles) -> list:
    """(axes, angle, rotation) for every distinct rotation, the identity once (as axes 'none')."""
    out = [("none", 0, (0, 0, 0))] if 0 in angles else []
    out += [(axes, a, rotation(axes, a)) for axes in axis_sets for a in angles if a != 0]
    return out


def render_cell(filter_name: str, size: int, rot: tuple, fidelity: str = "cycle", machine: str = PAPER_MACHINE,
                sets: tuple = (), **switches) -> Cell:
    options = [("machine", machine), ("volume", TIMING_VOLUME.format(size=size)),
               ("filter", filter_name), ("rotate", ",".join(str(a) for a in rot))]
    chosen = dict(TIMING_DEFAULTS)
    chosen.update({k.replace("_", "-"): v for k, v in switches.items()})
    if chosen.get("pps-in-frame") == "yes":
        chosen["pps"] = "machine"   # a frame that holds PPS simulates it
    options += sorted(chosen.items())
    return Cell(RENDER, options=tuple(options), sets=tuple(sets), fidelity=fidelity)


def angle_sweep(name, title, angles, size=TABLE4_SIZE, fidelity="cycle", quick_angles=()):
    """Points for each filter and axis set over the angles; the identity is one cell shared by
    the four axis sets (each axis set keeps its own point, so the rows stay complete)."""
    points = []
    for f in TIMED_FILTERS:
        for axes in AXIS_SETS:
            for a in angles:
                points.append(Point(render_cell(f, size, rotation(axes, a), fidelity),
                                    {"filter": f, "axes": axes, "angle": a, "size": size, "fidelity": fidelity},
                                    quick=a in quick_angles))
    return Experiment(name, title, RENDER, points)


def table5_points(sizes, fidelity="cycle", quick_sizes=()):
    return [Point(render_cell(f, n, rot, fidelity),
                  {"filter": f, "size": n, "axes": axes, "angle": a, "fidelity": fidelity},
                  quick=(n in quick_sizes and a == 0))
            for f in TIMED_FILTERS for n in sizes for axes, a, rot in rotations(AXIS_SETS, TABLE5_ANGLES)]


def fidelity_points():
    """Table IV's cells and Table V's (up to FIDELITY_MAX_SIZE) at every fidelity level, labelled
    with the table they stand for, so each level's error is taken over the same entries."""
    tables = (("table4", angle_sweep("table4", "", TABLE4_ANGLES).points),
              ("table5", table5_points([n for n in TABLE5_SIZES if n <= FIDELITY_MAX_SIZE])))
    return [Point(p.cell.with_fidelity(fid), {**p.labels, "fidelity": fid, "table": table})
            for fid in (*FIDELITY_LEVELS_TIMED, FIDELITY_FLOOR) for table, pts in tables for p in pts]


# --- the released tables: VII (1K -> 16K speedups), VI (other methods); and predictions ------

# Table VII timed the "more general implementation which works on any size volumes, and doesn't
# have the register optimization": the general build (-O0: every variable in PE memory).
GENERAL_BUILD = ("build", "general")
TABLE7_MACHINES = ("mp1-1k", "mp1-16k")
TABLE7_SIZES = (32, 64, 128, 256)
# The paper rendered 256^3 on its 1K machine: 16,384 voxels per PE in at most 64 KB, about 4
# bytes per voxel. The renderer here keeps float32 opacity and intensity (8 bytes per voxel and
# more with the overlap), so the 1K machine's PE memory is raised to hold them; memory size does
# not enter the timing (the cluster memory's rate does).
TABLE7_MEMORY_BYTES = {"mp1-1k": 1 << 20}
# The MP-2 machines of the paper's blind table and its 16K sibling: mean, minimum and maximum over
# Table IV's rotations of a non-optimised 128^3 frame, stated before any comparison.
PREDICTION_MACHINES = ("mp2-4k", "mp2-16k")
PREDICTION_SIZE = 128


def general_cell(filter_name, size, rot, machine):
    sets = tuple((("pe.memory_bytes", str(TABLE7_MEMORY_BYTES[machine])),) if machine in TABLE7_MEMORY_BYTES else ())
    return render_cell(filter_name, size, rot, machine=machine, sets=sets, **{GENERAL_BUILD[0]: GENERAL_BUILD[1]})


def table7_points():
    return [Point(general_cell(f, n, rot, m), {"filter": f, "size": n, "axes": axes, "angle": a, "machine": m})
            for m in TABLE7_MACHINES for f in TIMED_FILTERS for n in TABLE7_SIZES
            for axes, a, rot in rotations(AXIS_SETS, TABLE4_ANGLES)]


def prediction_points():
    return [Point(general_cell(f, PREDICTION_SIZE, rot, m), {"filter": f, "size": PREDICTION_SIZE, "axes": axes,
                                                              "angle": a, "machine": m})
            for m in PREDICTION_MACHINES for f in TIMED_FILTERS for axes, a, rot in rotations(AXIS_SETS, TABLE4_ANGLES)]


# --- what the paper leaves open: each a renderer switch -------------------------
# Option names and readings are `mpsim render`'s (programs/volren/driver); a switch whose option
# `mpsim render --help` does not list is skipped with a note naming it.
SWITCHES = [
    Switch("shear sequence", "sequence", ("nine-shear", "ulu"), default="nine-shear",
           question="which shear sequence the timed code used: the older 8/9-pass one the text says "
                    "it used for the permutation, or the new 5/6-pass U L U form",
           evidence="nine-shear: the new decomposition is offered \"versus the eight passes from [27], which we "
                    "use in our permutation calculation\""),
    Switch("passes", "passes", ("fixed", "needed"), default="fixed",
           question="whether the permutation code ran every pass of its sequence at every angle (a loop over a "
                    "fixed sequence), or only the passes the angle needs (no work at 0 degrees)",
           evidence="fixed: the text reports \"constant run time over angles 5 to 75 degrees\" and a 0-degree frame "
                    "that costs most of a rotated one, which a loop over a fixed sequence gives"),
    Switch("compositing", "composite", ("max", "over"), default="max", stats_field="composite",
           question="the compositing operator of the timed runs: maximum (ScanMax, which the text says it used) "
                    "or over (Scan + ScanAdd)",
           evidence="max: \"We take advantage of the MasPar instruction ScanMax\""),
    Switch("arithmetic", "arith", ("float32", "fixed8"), default="float32", stats_field="arithmetic",
           question="8-bit data with fixed point, or float (several-fold on the MP-1's 4-bit ALU)",
           evidence="silent on the arithmetic; it timed \"128^3 byte volumes\" (programs/volren/ARITHMETIC.md argues "
                    "float32 for the resampling)"),
    Switch("cluster mapping", "mapping", ("z-in-cluster", "tiled", "linear", "z-fastest"), default="z-in-cluster",
           question="how the slice-and-dice processor bits map onto the PE grid and its 4 x 4 clusters: the "
                    "address <t|r|s> as iproc (linear), z-slabs as grid tiles, a z-column per cluster, or "
                    "z fastest in iproc (what a segmented scan across z needs)",
           evidence="silent beyond \"slice and dice virtualization\" and ScanMax compositing \"across z in "
                    "segments\"; the x/y/z pattern of Table IV is the evidence"),
    Switch("local fast path", "local-fast-path", ("foh", "no", "yes"), default="foh",
           question="whether samples that stay on their PE skipped the router: in the permutation warp only "
                    "(it short-circuits the identity view), in neither, or in both filters; the paper: the "
                    "'router start-up penalty and/or the rule overhead account for the rest of the difference'",
           evidence="silent beyond \"The router start-up penalty and/or the rule overhead account for the rest "
                    "of the difference\""),
    Switch("PPS in frame", "pps-in-frame", ("no", "yes"), default="no",
           question="whether shading (PPS) was inside the timed frame (Table V: rendering minus warping "
                    "is 5 ms at 128^3)",
           evidence="no: Table V's rendering minus warping-only time is 5 ms at 128^3, the compositing alone"),
    # The router's two undocumented choices (models/mp1.toml, sim/net/ROUTER.md A3 and A6), as model
    # keys: they decide how the rotations' traffic blocks, so they are readings of Table IV too.
    Switch("router arbitration", "set", ("router.arbitration=head-of-line", "router.arbitration=any-pending"),
           default="router.arbitration=head-of-line",
           question="how a cluster's 16 PEs take turns on its router port: a fixed order in which a blocked "
                    "PE holds the port (head of line), or any pending PE whose circuit can open",
           evidence="silent; the congestion figures (19-29% foh, 40-43% zoh) are the evidence"),
    Switch("router port order", "set", ("router.port_order=row-major", "router.port_order=square-boards"),
           default="router.port_order=row-major",
           question="how cluster ports are numbered in the router's address space: row-major (a 1024-PE board "
                    "is a strip of the grid) or square boards (8 x 8 clusters a board)",
           evidence="silent; the near-equal congestion about x, y and z in Table IV is the evidence"),
]


def switch_experiments():
    out = []
    for s in SWITCHES:
        points = []
        for reading in s.readings:
            for f in TIMED_FILTERS:
                for axes in AXIS_SETS:
                    for a in SWITCH_ANGLES:
                        opts = {} if reading == s.default else {s.option.replace("-", "_"): reading}
                        points.append(Point(render_cell(f, TABLE4_SIZE, rotation(axes, a), **opts),
                                            {"switch": s.name, "reading": reading, "filter": f, "axes": axes,
                                             "angle": a, "size": TABLE4_SIZE}))
        out.append(Experiment(f"switch:{s.name}", f"Switch: {s.name}", RENDER, points))
    return out


# --- the example programs: the pipeline's own check until the renderer lands ----------------

EXAMPLE_PROGRAMS = sorted(repo_relative(p) for p in (REPO_ROOT / "programs" / "examples").glob("*.s"))
EXAMPLE_MACHINES = ("mp1-1k", "mp1-16k", "mp2-16k")
EXAMPLE_FIDELITIES = ("functional", "analytic", "cycle")
QUICK_EXAMPLE_PROGRAMS = ("programs/examples/router_permutation.s", "programs/examples/xnet_stencil.s")
QUICK_EXAMPLE_MACHINES = ("mp1-1k", "mp1-16k")


def example_points():
    return [Point(Cell(RUN, program=prog, options=(("machine", m),), fidelity=fid),
                  {"program": prog, "machine": m, "fidelity": fid},
                  quick=prog in QUICK_EXAMPLE_PROGRAMS and m in QUICK_EXAMPLE_MACHINES)
            for prog in EXAMPLE_PROGRAMS for m in EXAMPLE_MACHINES for fid in EXAMPLE_FIDELITIES]


def example_sensitivity_bases():
    return [Point(Cell(RUN, program=prog, options=(("machine", "mp1-16k"),)), {"program": prog, "machine": "mp1-16k"},
                  quick=prog == "programs/examples/router_permutation.s")
            for prog in ("programs/examples/router_permutation.s", "programs/examples/xnet_stencil.s",
                         "programs/examples/scan.s")]


# --- where the sweep is declared (the report lists these so that a reader can change them) -----

HOOKS = (
    ("reports/experiments.py SWITCHES", "the `mpsim render` option names, readings and defaults of the open "
     "questions; a switch whose option `mpsim render --help` does not list is skipped, and a default that the "
     "stats' render.composite / render.arithmetic contradict is flagged"),
    ("reports/experiments.py TIMING_VOLUME", "the volume spec the timing cells render (`bytes:N`, the paper's "
     "128^3 byte volumes at every size)"),
    ("reports/experiments.py plan(): calibration", "the fitted parameters (`cost.pe.float_over_peak`, "
     "`router.op_startup_cycles`; at most two, each with its unit and plausible range) and the calibration cells "
     "(the two 0-degree cells of Table IV)"),
    ("reports/experiments.py TABLE7_*, PREDICTION_*", "Table VII's machines, sizes and build, the 1K machine's PE "
     "memory, and the MP-2 predictions' machines and size"),
    ("reports/mpsim_report/cache.py RENDER_INPUT_GLOBS", "the files `mpsim render` reads at run time, so that "
     "changing them re-runs the render cells"),
    ("reports/mpsim_report/quality.py", "Tables II and III, Figures 7 and 8 and time against quality from "
     "`reports/quality/*.json` (written by `mpsim filter-error --json`)"),
    ("reports/experiments.py TABLE5_ANGLES, FIDELITY_MAX_SIZE, SWITCH_ANGLES", "the sweep sizes (the full run "
     "stays under 30 minutes on two cores)"),
)


# --- the plan ------------------------------------------------------------------------------

def table4_is_calibration_cell(point: Point) -> bool:
    """The two 0-degree cells of Table IV (foh and zoh): no congestion, so the angle dependence
    (the router) and the size dependence (virtualisation) stay predictions."""
    return point.label("size") == TABLE4_SIZE and point.label("angle") == 0


def plan() -> Plan:
    experiments = [
        angle_sweep("table4", "Table IV: 128^3 on the 16K MP-1", TABLE4_ANGLES, quick_angles=(0,)),
        angle_sweep("figure9", "Figure 9: time against angle, 0-90 degrees", FIGURE9_ANGLES),
        Experiment("table5", "Table V: time against volume size, mean over Table IV's rotations", RENDER,
                   table5_points(TABLE5_SIZES, quick_sizes=(32,))),
        Experiment("fidelity", "Fidelity levels: host time against timing error", RENDER, fidelity_points()),
        *([Experiment("multipass", "Multipass filter timing (for time against quality)", RENDER,
                      [Point(render_cell("multipass", MULTIPASS_SIZE, rot), {"filter": "multipass", "axes": axes,
                                                                             "angle": a, "size": MULTIPASS_SIZE})
                       for axes, a, rot in rotations(AXIS_SETS, MULTIPASS_ANGLES)])] if MULTIPASS_ON_MACHINE else []),
        *switch_experiments(),
        Experiment("examples", "Example programs on three machines at every fidelity", RUN, example_points()),
        Experiment("table7", "Table VII: 1K -> 16K speedups, non-optimised, over Table IV's rotations", RENDER,
                   table7_points()),
        Experiment("predictions", "Predictions: the MP-2, non-optimised 128^3 frames", RENDER, prediction_points()),
    ]
    sensitivity_rotation = rotation("xyz", SENSITIVITY_ROTATION_DEG)
    sensitivities = [
        Sensitivity("render", f"Frame time, 128^3 at {sensitivity_rotation}", RENDER,
                    [Point(render_cell(f, TABLE4_SIZE, sensitivity_rotation), {"filter": f}) for f in TIMED_FILTERS],
                    SENSITIVITY_PERCENT, measure="frame", steps=PARAMETER_STEPS),
        Sensitivity("examples", "Example programs on mp1-16k", RUN, example_sensitivity_bases(),
                    SENSITIVITY_PERCENT, measure="run", quick=True, steps=PARAMETER_STEPS),
    ]
    # Two parameters for two cells: the two costs the sources leave least determined, each a
    # physical quantity with a unit, and the two 0-degree cells tell them apart. With the FOH
    # identity short-circuit the 0-degree FOH frame makes almost no router operations and the ZOH
    # frame 256, while both are mostly float arithmetic.
    calibration = Calibration(
        parameters=(
            FittedParameter("cost.pe.float_over_peak", "cost of a program's float operations over the vendor's peak-rate "
                            "figures", "x (1 = the peak rate)", (1.0, 2.0),
                            "a peak rate counts each operation's best case; the array runs every operation's slowest "
                            "alignment and normalisation on all PEs; past 2x the vendor's figure would be far off",
                            step=0.05, integer=False),
            FittedParameter("router.op_startup_cycles", "router start-up per operation (the paper's \"router start-up "
                            "penalty\")", "cycles", (0, 2000),
                            "the ACU sets the router up and the PEs latch their destinations; up to the cost of a "
                            "full 32-bit permutation's 16 rounds (about 1,300 cycles at 80 ns) and a half again",
                            step=50)),
        subset_name="the two 0-degree cells of Table IV (foh and zoh)",
        is_calibration_cell=table4_is_calibration_cell, measure="frame")
    # HOOK (volren-host): drop its filter-error JSON here (format below, mpsim_report/quality.py).
    quality = QualitySource(directory="reports/quality", format="volren-filter-error-1",
                            notes="written by volren-host filter-error (programs/volren/frontend)")
    return Plan(experiments, sensitivities, calibration, SWITCHES, quality, extra={"table5_angles": TABLE5_ANGLES, "hooks": HOOKS})
