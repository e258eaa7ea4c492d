"""Plotting's user-facing frictions: without matplotlib a clear error names the extra to install,
and a failed plan's long title stays within its figure."""

from __future__ import annotations

import subprocess
import sys

import pytest

from hgaplan import plotting
from hgaplan._extras import MissingExtra


def test_without_matplotlib_plotting_says_which_extra_to_install(scene, failed, monkeypatch, tmp_path):
    monkeypatch.setitem(sys.modules, "matplotlib", None)  # import matplotlib now raises ImportError
    calls = [lambda: plotting.plan_figure(scene, failed), lambda: plotting.save_plan_figure(scene, failed, tmp_path / "x.png"),
             lambda: plotting.global_path_figure(scene), lambda: plotting.plot_workspace(scene),
             lambda: plotting.save_plan_animation(scene, failed, tmp_path / "x.gif")]
    for call in calls:
        with pytest.raises(MissingExtra, match=r"^hgaplan\.plotting\.\w+ needs matplotlib, which is not installed for this "
                                               r"Python 3\.\d+: pip install 'hgaplan\[plot\]'$"):
            call()
    with pytest.raises(ModuleNotFoundError):  # what callers that catch the usual error see
        plotting.plot_workspace(scene)
    # What needs no matplotlib still works: the frames of the motion, the HTML viewer.
    assert len(plotting.interpolate_plan(failed, 2)) == 2 * (len(failed.configurations) - 1) + 1
    assert plotting.save_plan_html(scene, failed, tmp_path / "x.html").exists()


def test_the_demo_command_without_matplotlib_names_the_extra(tmp_path):
    code = ("import sys; sys.modules['matplotlib'] = None; from hgaplan.__main__ import main; "
            f"sys.exit(main(['demo', '--out', {str(tmp_path)!r}]))")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert r.returncode == 2
    assert r.stderr.strip().startswith("hgaplan: error: python -m hgaplan demo needs matplotlib")
    assert "pip install 'hgaplan[plot]'" in r.stderr


def test_a_failed_plans_title_is_wrapped_within_the_figure(scene, failed):  # conftest's failed plan
    assert len(failed.reason) > 40  # a title long enough to need wrapping
    pytest.importorskip("matplotlib")
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    fig = plotting.plan_figure(scene, failed)
    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    title = fig.axes[0].title
    assert failed.reason in title.get_text()
    box, frame = title.get_window_extent(canvas.get_renderer()), fig.bbox
    assert frame.x0 <= box.x0 and box.x1 <= frame.x1 and frame.y0 <= box.y0 and box.y1 <= frame.y1, (box, frame)
    assert box.width < frame.width  # wrapped, not merely squeezed
    assert "\n" in title._get_wrapped_text()
