import math

from comcore.sim.kinematics import ShipState, advance, angle_diff


def test_headings_are_clockwise_from_north():
    for heading, (ex, ey) in ((0, (0, 1)), (90, (1, 0)), (180, (0, -1)), (270, (-1, 0))):
        s = advance(ShipState(0, 0, heading, 1.0), heading_cmd=heading, speed_cmd=1.0, dt=1.0, turn_rate=30)
        assert math.isclose(s.x, ex, abs_tol=1e-9) and math.isclose(s.y, ey, abs_tol=1e-9)


def test_turn_rate_and_acceleration_are_limited():
    s = advance(ShipState(0, 0, 0, 0.0), heading_cmd=90, speed_cmd=5.0, dt=0.5, turn_rate=30, accel=0.5)
    assert s.heading == 15.0 and s.speed == 0.25


def test_turns_the_short_way():
    assert angle_diff(10, 350) == 20 and angle_diff(350, 10) == -20
    s = advance(ShipState(0, 0, 350, 0.0), heading_cmd=10, speed_cmd=0, dt=1, turn_rate=5)
    assert s.heading == 355.0
