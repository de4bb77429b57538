"""The study figures' text stays on the page: the robustness maps' titles inside the figure, the open-loop
figure's legends inside their panels (python/robustness.py, python/figures.py; drawn, not saved)."""

import numpy as np
import pytest

from support import script

pytest.importorskip("matplotlib")


def inside(inner, outer, slack=1.0) -> bool:
    return (inner.x0 >= outer.x0 - slack and inner.x1 <= outer.x1 + slack
            and inner.y0 >= outer.y0 - slack and inner.y1 <= outer.y1 + slack)


def drawn(module, monkeypatch, draw):
    """The figure `draw()` makes, caught where the module would save it, drawn once."""
    figures = []
    monkeypatch.setattr(module, "_save" if hasattr(module, "_save") else "save",
                        lambda fig, path, *a, **k: figures.append(fig) or path)
    draw()
    (fig,) = figures
    fig.canvas.draw()
    return fig, fig.canvas.get_renderer()


def test_robustness_titles_fit_the_figure(monkeypatch, tmp_path):
    rob = script("robustness")
    rows = rob.load(rob.OUT / "sweep_initial_conditions.csv")
    fig, renderer = drawn(rob, monkeypatch, lambda: rob.initial_condition_maps(
        rows, "rms_e1", "RMS e1 over 10–20 s (deg)", rob.LogNorm(1e-4 * rob.DEG, 1e-2 * rob.DEG), "viridis",
        tmp_path / "x.png"))
    title = fig._suptitle
    assert title is not None and inside(title.get_window_extent(renderer), fig.bbox), title.get_text()


def test_open_loop_legends_fit_their_panels(monkeypatch, tmp_path):
    fig_module = script("figures")
    t = np.linspace(0, 1500, 3001)
    loops = [dict(alpha=a, phi0=phi0, p0=p0, error=end is not None, t=t if end is None else t[t <= end],
                  phi=0.3 * np.cos(t if end is None else t[t <= end]), p=0.05 * np.sin(t if end is None else t[t <= end]))
             for a, phi0, p0, end in ((25.0, 0.2, 0.05, None), (25.0, 1.0, 0.0, None), (21.5, 0.2, 0.05, None),
                                      (21.5, 0.9, 0.0, None), (15.0, 0.25, 0.0, None), (15.0, 0.32, 0.0, 325.0),
                                      (15.0, 0.2, 0.05, 24.0))]
    fig, renderer = drawn(fig_module, monkeypatch, lambda: fig_module.open_loop(loops, tmp_path / "x.png"))
    legends = [(ax, ax.get_legend()) for ax in fig.axes if ax.get_legend() is not None]
    assert len(legends) == 3
    for ax, legend in legends:
        assert inside(legend.get_window_extent(renderer), ax.get_window_extent(renderer)), ax.get_title()


def test_actuator_figure_legends_and_title_fit(monkeypatch, tmp_path):
    """fig10 (python/figures.py `actuator`): four panels of the runs through the actuator, three
    at the default limits ending in a runaway, one with the rate limit lifted."""
    from types import SimpleNamespace

    fig_module = script("figures")
    t = np.linspace(0, 20, 20001)

    def run(tau, rate_max, end):
        m = t <= end
        phi = np.sin(t[m]) + 0.1 * np.exp(t[m] - end)
        data = SimpleNamespace(t=t[m], phi=phi, e1=phi - np.sin(t[m]), u=1e3 * np.sinh(3 * t[m]) * np.cos(5 * t[m]),
                               u_applied=np.clip(20 * np.sin(5 * t[m]), -20, 20))
        ended = end < 20
        return SimpleNamespace(case="small", alpha=25.0, tau=tau, rate_max=rate_max, data=data,
                               metrics={"runaway": end if ended else None, "suppressed": not ended, "rms_e1": 1e-3})

    acts = [run(0.01, 80.0, 1.85), run(0.02, 80.0, 1.85), run(0.05, 80.0, 1.88), run(0.05, 200.0, 20.0)]
    fig, renderer = drawn(fig_module, monkeypatch, lambda: fig_module.actuator(
        acts, (0.01, 0.02, 0.05), (0.05, 200.0), tmp_path / "x.png"))
    assert len(fig.axes) == 8
    legends = [(ax, ax.get_legend()) for ax in fig.axes if ax.get_legend() is not None]
    assert len(legends) == 2
    for ax, legend in legends:
        assert inside(legend.get_window_extent(renderer), ax.get_window_extent(renderer)), ax.get_title()
    title = fig._suptitle
    assert title is not None and inside(title.get_window_extent(renderer), fig.bbox), title.get_text()
