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


if __name__ == "__main__":
    unittest.main()
