"""Unit tests of the report pipeline's logic: the paper's tables as transcribed, cells and cache
keys, reading stats and re-costs, sensitivity, calibration, and the report's determinism.
Run with the report's Python (scripts/python-env.sh) and MPSIM set to the simulator binary."""
import json
import os
import re
import sys
import tempfile
import unittest
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "reports"))

from mpsim_report import analysis, paper  # noqa: E402
from mpsim_report.cache import Cache, binary_identity, cell_key  # noqa: E402
from mpsim_report.cells import RENDER, RUN, Cell, Point  # noqa: E402
from mpsim_report.declare import Calibration, FittedParameter  # noqa: E402
from mpsim_report.engine import SerialEngine  # noqa: E402
from mpsim_report.measures import StatsError, parse_recost, render_figures, timing_of  # noqa: E402
from mpsim_report.pipeline import Capabilities, Pipeline, recost_cell  # noqa: E402

MPSIM = Path(os.environ.get("MPSIM", REPO / "build" / "sim" / "cli" / "mpsim"))
NO_RENDER = Capabilities(False, 2, "")
SMALL_PLAN = Path(__file__).resolve().parent / "small_experiments.py"


def example(program: str, machine: str = "mp1-1k") -> Cell:
    return Cell(RUN, program=f"programs/examples/{program}.s", options=(("machine", machine),))


def pipeline(tmp: str) -> Pipeline:
    return Pipeline(MPSIM, SerialEngine(), Cache(Path(tmp) / "cache"), "full", NO_RENDER)


def run_cells(pipe, cells):
    pipe.simulate(cells)
    assert not pipe.results.failures, pipe.results.failures
    return pipe


class PaperTables(unittest.TestCase):
    """The transcribed tables against the relations the paper's own numbers obey: a slip in a
    transcription breaks one of them."""

    def test_table4_and_table5_agree(self):
        # Table V's 128^3 rendering time is the mean over angles; the mean of Table IV's 17
        # rotations (the identity once) comes within 1% of it for both filters.
        t4, t5 = paper.table4(), paper.table5()
        self.assertEqual(len(t4), 40)
        for f in ("foh", "zoh"):
            rotated = [t for (ff, axes, a), t in t4.items() if ff == f and a != 0]
            identity = [t for (ff, axes, a), t in t4.items() if ff == f and a == 0]
            self.assertEqual(len(rotated), 16)
            self.assertLess(max(identity) - min(identity), 0.0015)
            mean17 = (sum(rotated) + identity[0]) / 17
            self.assertAlmostEqual(mean17 / t5[(f, 128)]["frame"], 1.0, delta=0.01)
        for (f, n), v in t5.items():
            self.assertLess(v["warp"], v["frame"], (f, n))

    def test_table2_percentages_follow_its_means(self):
        rows = {(r["filter"], r["object"]): r for r in paper.table("table2")}
        for (f, obj), r in rows.items():
            worse = 100 * (r["mean_error"] / rows[("trilinear", obj)]["mean_error"] - 1)
            self.assertAlmostEqual(worse, r["percent_worse_than_trilinear"], delta=1.0, msg=(f, obj))

    def test_table3_maxima_bound_the_means(self):
        for (f, obj), v in paper.table3().items():
            self.assertGreater(v["max"], v["mean"], (f, obj))

    def test_table6_speedups_follow_table5(self):
        t5 = paper.table5()
        for r in paper.table6():
            warp_ms = 1e3 * t5[(r["compared_filter"], int(r["size"]))]["warp"]
            self.assertAlmostEqual(r["milliseconds"] / warp_ms / r["paper_speedup"], 1.0, delta=0.005, msg=r["method"])

    def test_table7_orders_its_columns(self):
        t7 = paper.table7()
        self.assertEqual(len(t7), 8)
        for key, v in t7.items():
            self.assertLessEqual(v["min"], v["mean"], key)
            self.assertLessEqual(v["mean"], v["max"], key)

    def test_congestion_from_table4(self):
        c = paper.table4_congestion()
        # (T(80) - T(0)) / T(80): foh 18.6, 19.2, 19.9, 28.5 and zoh 38.8, 38.8, 39.2, 42.7, which the
        # text's rounded ranges (19-29%, 40-43%) quote.
        for (f, axes), expected in {("foh", "x"): 18.6, ("foh", "y"): 19.2, ("foh", "z"): 19.9, ("foh", "xyz"): 28.5,
                                    ("zoh", "x"): 38.8, ("zoh", "y"): 38.8, ("zoh", "z"): 39.2, ("zoh", "xyz"): 42.7}.items():
            self.assertAlmostEqual(100 * c[(f, axes, 80)], expected, delta=0.05)
        low, high = paper.congestion_ranges()["foh"]
        self.assertLessEqual(low, 100 * c[("foh", "x", 80)] + 0.5)

    def test_every_row_names_its_source(self):
        for name in ("table2", "table3", "table4", "table5", "table6", "table7", "congestion", "frame_rates", "speed_ratio"):
            for row in paper.table(name):
                self.assertRegex(row["source"], r"^(Table [IVX]+|section \d)", name)


class CellsAndKeys(unittest.TestCase):
    def test_argv_and_name(self):
        c = Cell(RENDER, options=(("machine", "mp1-16k"), ("volume", "phantom:cube:128")), sets=(("cost.pe.issue", "1"),))
        self.assertEqual(c.argv(), ["render", "--machine", "mp1-16k", "--volume", "phantom:cube:128",
                                    "--fidelity", "cycle", "--set", "cost.pe.issue=1"])
        self.assertEqual(c.name, " ".join(c.argv()))
        with self.assertRaises(ValueError):
            Cell(RUN, options=())  # a run cell names its program

    def test_key_follows_command_inputs_and_binary(self):
        with tempfile.TemporaryDirectory() as tmp:
            prog = Path(tmp) / "p.s"
            prog.write_text("        halt\n")
            cell = Cell(RUN, program=str(prog), options=(("machine", "mp1-1k"),))
            k = cell_key(cell, "sha256:a")
            self.assertEqual(k, cell_key(cell, "sha256:a"))
            self.assertNotEqual(k, cell_key(cell, "sha256:b"))
            self.assertNotEqual(k, cell_key(cell.with_fidelity("analytic"), "sha256:a"))
            prog.write_text("        nop\n        halt\n")
            self.assertNotEqual(k, cell_key(Cell(RUN, program=str(prog), options=(("machine", "mp1-1k"),)), "sha256:a"))

    def test_missing_input_is_named(self):
        cell = Cell(RUN, program="programs/examples/no_such_program.s")
        with self.assertRaisesRegex(FileNotFoundError, "no_such_program.s"):
            cell_key(cell, "sha256:a")


class ReadingStats(unittest.TestCase):
    RECOST_TEXT = ("phase                run cycles      re-costed\nmain                        323            515\n"
                   "permute                    1521           1521\ntotal                      2594           2978  (0.000238 s on mp1-4k)\n")

    def test_parse_recost(self):
        r = parse_recost(self.RECOST_TEXT, "c")
        self.assertEqual(r["total"], {"run": 2594, "recost": 2978})
        self.assertEqual(r["phases"]["main"], {"run": 323, "recost": 515})
        with self.assertRaisesRegex(StatsError, "cell 'c'.*no total row"):
            parse_recost("nothing\n", "c")

    def render_stats(self, **render):
        with tempfile.TemporaryDirectory() as tmp:
            pipe = run_cells(pipeline(tmp), [example("router_permutation")])
            stats = json.loads(json.dumps(next(iter(pipe.results.outcomes.values())).stats))
        clock = stats["clock_hz"]
        cycles = {p["name"]: p["cycles"] for p in stats["phases"]}
        base = {"volume": "phantom:cube:32", "size": [32, 32, 32], "filter": "foh", "rotation": [0, 0, 0],
                "composite": "over", "arithmetic": "fixed8", "dropped": 0, "image": None,
                "phases": ["main", "permute", "check"],
                "frame_seconds": (cycles["permute"] + cycles["check"] + 3) / clock,  # timer calls outside
                "warp_seconds": cycles["permute"] / clock}
        base.update(render)
        stats["render"] = base
        return stats

    def test_render_figures_infer_the_timed_phases(self):
        f = render_figures(self.render_stats(), "cell")
        self.assertEqual(f["render"]["frame_phases"], ["permute", "check"])
        self.assertEqual(timing_of(f, "frame"), f["render"]["frame_seconds"])
        explicit = render_figures(self.render_stats(frame_phases=["main", "permute"]), "cell")
        self.assertEqual(explicit["render"]["frame_phases"], ["main", "permute"])

    def test_a_missing_render_field_names_the_cell_and_the_field(self):
        stats = self.render_stats()
        del stats["render"]["warp_seconds"]
        with self.assertRaisesRegex(StatsError, "cell 'render X': the stats have no field 'warp_seconds'"):
            render_figures(stats, "render X")
        del stats["render"]
        with self.assertRaisesRegex(StatsError, "no field 'render'"):
            render_figures(stats, "render X")

    def test_a_frame_no_phases_add_up_to_is_refused(self):
        with self.assertRaisesRegex(StatsError, "no subset of the phases"):
            render_figures(self.render_stats(frame_seconds=1.0), "cell")


class Recosting(unittest.TestCase):
    def test_sensitivity_is_exact_for_linear_parameters(self):
        with tempfile.TemporaryDirectory() as tmp:
            pipe = run_cells(pipeline(tmp), [example("router_permutation")])
            point = Point(example("router_permutation"))
            keys = ("router.round_setup_cycles", "cost.mem.path_bits", "cost.pe.alu_step", "cost.pe.f32_add")
            rows = {r["key"]: r for r in analysis.sensitivity(pipe, [point], 20, "run", {"cost.mem.path_bits": 8}, keys)}
            self.assertEqual(set(rows), set(keys))
            self.assertEqual(rows["cost.pe.f32_add"]["swing"], 0.0)   # no float in this program
            r = rows["router.round_setup_cycles"]
            self.assertTrue(r["linear"])
            self.assertAlmostEqual(r["high"] - r["base"], r["base"] - r["low"])
            self.assertAlmostEqual(r["high"] - r["base"], 0.2 * r["value"] * r["slope_per_unit"])
            self.assertNotIn("cost.mem.path_bits=33", " ".join(pipe.results.recosts))  # steps of 8 only
            self.assertFalse(pipe.results.failures)

    def test_calibration_recovers_known_parameters(self):
        """Targets made by re-costing under known values, one integer and one not: the fit must find
        them again (the schedule overlaps units, so the fit iterates on exact re-costs)."""
        known = {"router.round_setup_cycles": 11, "cost.pe.float_over_peak": 1.35}
        cells = [example("router_permutation"), example("router_transpose"), example("reduce")]
        # A program with float work, so that the float parameter has cells that depend on it.
        cells.append(Cell(RUN, program="programs/examples/cannon.mpl", options=(("machine", "mp1-1k"),)))
        with tempfile.TemporaryDirectory() as tmp:
            pipe = run_cells(pipeline(tmp), cells)
            truth = pipe.recost([recost_cell(c, known) for c in cells])
            entries = [analysis.Entry("test", {"cell": c.program}, timing_of(truth[recost_cell(c, known).name], "run"),
                                      [Point(c)], "run", calibration=True) for c in cells]
            analysis.evaluate(entries, lambda p: pipe.results.figures(p.cell))
            params = (FittedParameter("router.round_setup_cycles", "round set-up", "cycles", (0, 40), "test"),
                      FittedParameter("cost.pe.float_over_peak", "float over peak", "x", (1, 2), "test", step=0.05,
                                      integer=False))
            cal = Calibration(params, "four example cells", lambda p: True, measure="run")
            result = analysis.calibrate(pipe, cal, entries)
            self.assertEqual(result.sets["router.round_setup_cycles"], 11)
            self.assertAlmostEqual(result.sets["cost.pe.float_over_peak"], 1.35, places=2)
            self.assertLess(analysis.mape(result.calibration_entries), 0.05)
            self.assertTrue(all(p["in_range"] for p in result.parameters))

    def test_more_than_two_parameters_are_refused(self):
        p = FittedParameter("a", "a", "cycles", (0, 1), "test")
        with self.assertRaises(ValueError):
            Calibration((p, p, p), "x", lambda p: True)


class OpenQuestions(unittest.TestCase):
    """The switches section's measures and its argument, on numbers worked by hand."""

    def setUp(self):
        from mpsim_report.declare import Switch
        from mpsim_report.sections import switches
        self.switches, self.Switch = switches, Switch

    def test_congestion_gap_is_the_mean_distance_from_the_paper(self):
        # (T - T0) / T = 50% and 20% against the paper's 40% and 30%: 10 points each way.
        times = {("zoh", "x", 0): 1.0, ("zoh", "x", 40): 2.0, ("zoh", "y", 40): 1.25}
        published = {("zoh", "x", 40): 0.40, ("zoh", "y", 40): 0.30}
        self.assertAlmostEqual(self.switches.congestion_gap(times, published), 10.0)
        self.assertIsNone(self.switches.congestion_gap({("zoh", "x", 40): 2.0}, published))  # no 0-degree cell

    def test_spread_and_error(self):
        times = {("foh", "x", 80): 0.5, ("foh", "y", 80): 0.6, ("foh", "z", 80): 0.55, ("foh", "x", 40): 9.0}
        self.assertAlmostEqual(self.switches.axis_spread(times)["foh"], 0.1)
        self.assertAlmostEqual(self.switches.mean_error({("foh", "x", 80): 0.55}, {("foh", "x", 80): 0.5}), 10.0)
        spread = self.switches.axis_spread(paper.table4())
        self.assertAlmostEqual(spread["foh"], 0.607 - 0.533)
        self.assertAlmostEqual(spread["zoh"], 0.253 - 0.237)

    def test_the_text_decides_where_it_speaks(self):
        sw = self.Switch("q", "opt", ("a", "b"), default="a", question="?", evidence='a: "the text"')
        lines = self.switches.switch_argument(sw, {"a": (8.0, 5.0), "b": (6.0, 4.0)})
        self.assertIn("`b`, by 2.0 points of error, which the text outweighs", lines[-1])
        lines = self.switches.switch_argument(sw, {"a": (5.0, 5.0), "b": (6.0, 4.0)})
        self.assertTrue(lines[-1].endswith("the timing agrees."))

    def test_a_silent_text_leaves_a_disagreeing_timing_open(self):
        sw = self.Switch("q", "opt", ("a", "b"), default="a", question="?", evidence="silent; the timing is the evidence")
        self.assertIn("an open question", self.switches.switch_argument(sw, {"a": (5.0, 5.0), "b": (6.0, 4.0)})[-1])
        self.assertIn("favours it on both counts", self.switches.switch_argument(sw, {"a": (5.0, 3.0), "b": (6.0, 4.0)})[-1])
        self.assertIn("no calibrated cells", self.switches.switch_argument(sw, {"a": (None, None)})[-1])


class Determinism(unittest.TestCase):
    def test_same_cells_same_report(self):
        """Two reports from the same cached cells: identical Markdown, data and charts."""
        from mpsim_report.cli import main
        with tempfile.TemporaryDirectory() as tmp:
            outs = [Path(tmp) / "a", Path(tmp) / "b"]
            for out in outs:
                rc = main(["--mode", "quick", "--serial", "--quiet", "--mpsim", str(MPSIM), "--out", str(out),
                           "--cache", str(Path(tmp) / "cache"), "--experiments", str(SMALL_PLAN)])
                self.assertEqual(rc, 0)
            files = sorted(p.relative_to(outs[0]) for p in outs[0].rglob("*") if p.is_file())
            self.assertIn(Path("REPORT.md"), files)
            for rel in files:
                a, b = (outs[0] / rel).read_bytes(), (outs[1] / rel).read_bytes()
                if rel.name in ("REPORT.md", "host_figures.json"):
                    # Host figures differ by construction (wall time, cached counts): compare the rest.
                    cut = re.compile(rb"## Host figures.*", re.S)
                    a, b = cut.sub(b"", a), cut.sub(b"", b)
                    if rel.name == "host_figures.json":
                        continue
                self.assertEqual(a, b, str(rel))


if __name__ == "__main__":
    unittest.main(verbosity=2)
