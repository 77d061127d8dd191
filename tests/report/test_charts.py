"""The report's charts read as their captions say: a tornado's readings apart from its cost
parameters, each on its own scale; every marker of Figures 7/8 named in a legend; the example
programs' bars on a log scale or as 100% shares. Each chart is drawn from made-up data and its
figure inspected before it is closed."""
import sys
import tempfile
import unittest
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "reports"))

from mpsim_report import charts  # noqa: E402


class Drawn:
    """charts.save replaced for a test: keeps the figure open for inspection, writes nothing."""

    def __enter__(self):
        self.figures, self.saved = [], charts.save
        charts.save = lambda fig, path: self.figures.append(fig) or Path(path).name
        return self

    def __exit__(self, *exc):
        charts.save = self.saved
        for fig in self.figures:
            charts.plt.close(fig)


def markers(ax) -> list:
    return [line for line in ax.get_lines() if line.get_marker() not in (None, "None", "", " ")]


class Tornado(unittest.TestCase):
    BASE = 1.0
    PARAMETERS = [("cost.pe.f32_add", 0.9, 1.1), ("router.cycles_per_bit", 0.97, 1.03)]
    READINGS = [("switch pps-in-frame=yes", 7.0), ("switch arith=fixed8", 0.8)]

    def test_readings_have_a_panel_and_a_scale_of_their_own(self):
        with Drawn() as d:
            charts.tornado(Path("t.png"), self.PARAMETERS, self.READINGS, self.BASE, "t", 20)
        params, readings = d.figures[0].axes
        self.assertEqual([t.get_text() for t in params.get_yticklabels()], ["cost.pe.f32_add", "router.cycles_per_bit"])
        self.assertEqual([t.get_text() for t in readings.get_yticklabels()],
                         ["switch pps-in-frame=yes", "switch arith=fixed8"])
        # +600% of a reading must not set the parameters' axis, which spans about +-10%.
        self.assertLess(params.get_xlim()[1], 20)
        self.assertGreater(readings.get_xlim()[1], 500)

    def test_without_readings_one_panel(self):
        with Drawn() as d:
            charts.tornado(Path("t.png"), self.PARAMETERS, [], self.BASE, "t", 20)
        self.assertEqual(len(d.figures[0].axes), 1)


class MaxError(unittest.TestCase):
    def test_the_legend_names_every_marker(self):
        series = {(f, o): [(5, 10.0 * i + 1), (45, 10.0 * i + 2)]
                  for i, f in enumerate(("multipass", "trilinear", "zoh")) for o in ("cube", "sphere")}
        paper_max = {(f, o): 3.0 for f, o in series if f != "multipass"}
        with Drawn() as d:
            charts.max_error_vs_angle(Path("m.png"), series, 45, paper_max, "m")
        for ax in d.figures[0].axes:
            named = {t.get_text() for t in ax.get_legend().get_texts()}
            self.assertEqual(len(markers(ax)), 2)
            for line in ax.get_lines():
                self.assertIn(line.get_label(), named)


class ExampleBars(unittest.TestCase):
    CATEGORIES = ["reduce", "router_hotspot"]
    STACKS = {"router": [0.0, 0.09], "global": [4e-5, 0.0], "pe_alu": [1e-6, 1e-3]}

    def test_shares_fill_every_bar_and_name_its_total(self):
        with Drawn() as d:
            charts.stacked_bars(Path("a.png"), self.CATEGORIES, self.STACKS, "a", "seconds", share=True)
        ax = d.figures[0].axes[0]
        tops = {}
        for bar in ax.patches:
            x = round(bar.get_x() + bar.get_width() / 2)
            tops[x] = max(tops.get(x, 0.0), bar.get_y() + bar.get_height())
        self.assertEqual([round(tops[i], 9) for i in range(2)], [100.0, 100.0])
        self.assertEqual([t.get_text() for t in ax.get_xticklabels()], ["reduce (4.1e-05 s)", "router_hotspot (0.091 s)"])

    def test_log_bars_are_side_by_side_not_stacked(self):
        with Drawn() as d:
            charts.grouped_bars_log(Path("p.png"), self.CATEGORIES, self.STACKS, "p", "seconds")
        ax = d.figures[0].axes[0]
        self.assertEqual(ax.get_yscale(), "log")
        heights = sorted(bar.get_height() for bar in ax.patches)
        self.assertEqual(heights, sorted(v for vs in self.STACKS.values() for v in vs if v > 0))
        self.assertEqual({t.get_text() for t in ax.get_legend().get_texts()}, set(self.STACKS))

    def test_linear_bars_unchanged(self):
        with tempfile.TemporaryDirectory() as t:
            name = charts.stacked_bars(Path(t) / "l.png", self.CATEGORIES, self.STACKS, "l", "seconds")
            self.assertTrue((Path(t) / name).is_file())


if __name__ == "__main__":
    unittest.main()
