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
