"""The animation: each frame shows the vessels where the run has them, and not once they have left."""

from PIL import Image

from comcore.demo import scenario_path
from comcore.io.scenario_file import load_scenario
from comcore.sim.simulator import simulate
from comcore.viz.motion import save_animation

RED, BLUE = (255, 0, 0), (0, 0, 255)


def _pixels(frame, colour, tolerance=40):
    """The pixels of ``frame`` within ``tolerance`` of ``colour`` (each channel)."""
    rgb = frame.convert("RGB")
    w, h = rgb.size
    data = rgb.load()
    return {
        (x, y)
        for x in range(w)
        for y in range(h)
        if all(abs(a - b) <= tolerance for a, b in zip(data[x, y], colour, strict=True))
    }


def test_frames_follow_the_vessels_and_drop_one_that_has_left(tmp_path):
    result = simulate(load_scenario(scenario_path("paper-crossing")))  # red gives way (+2 steps), blue does not
    assert result.arrival_s["blue"] < result.arrival_s["red"] - 2  # (blue leaves the area first)
    gif = tmp_path / "run.gif"
    n = save_animation(gif, result, max_frames=24, progress=False)
    im = Image.open(gif)
    assert im.n_frames == n and n >= 20
    frames = []
    for k in range(n):
        im.seek(k)
        frames.append(im.copy())
    first, middle, last = frames[0], frames[n // 2], frames[-1]
    for frame in (first, middle):
        assert _pixels(frame, RED) and _pixels(frame, BLUE)  # both drawn, plans and glyphs
    assert _pixels(first, RED) != _pixels(middle, RED)  # red has moved on
    assert _pixels(last, RED) and not _pixels(last, BLUE)  # blue has left the area (leave): not drawn


def test_the_run_figure_of_a_lone_vessel_names_no_closest_approach_and_a_fine_grid_gets_small_marks(tmp_path):
    from comcore.traffic import transit_scene
    from comcore.viz.motion import run_figure

    lone = tmp_path / "lone.yaml"
    lone.write_text("grid: {width: 5, height: 5}\nvessels: [{id: a, start: [0, 2], goal: [4, 2], heading: E}]\n")
    fig = run_figure(simulate(load_scenario(lone)))
    assert "no two vessels at sea at one time" in fig.axes[0].get_title() and "inf" not in fig.axes[0].get_title()
    small = run_figure(simulate(load_scenario(scenario_path("paper-head-on"))))
    fine = run_figure(simulate(transit_scene(1, width=128, height=128, vessels=4)))

    def start_size(f):
        return max(line.get_markersize() for line in f.axes[0].lines if line.get_marker() == "o")

    assert start_size(small) == 8 and start_size(fine) < 4  # about a cell wide, on 7 × 7 and on 128 × 128
    assert fine.get_size_inches()[1] > small.get_size_inches()[1]  # and the plot grows with the grid


def test_the_frames_are_as_large_as_asked(tmp_path):
    result = simulate(load_scenario(scenario_path("paper-head-on")))
    for dpi, side in ((100, 600), (50, 300)):
        gif = tmp_path / f"run-{dpi}.gif"
        save_animation(gif, result, max_frames=5, dpi=dpi, progress=False)
        assert Image.open(gif).size == (side, side)
