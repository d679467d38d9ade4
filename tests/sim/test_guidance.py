from comcore.sim.guidance import Guidance, TimedPlan


def test_schedule_with_a_hold():
    plan = TimedPlan(((0, 0), (1, 0), (1, 0), (2, 0)), t0=10.0, step_s=10.0, cell_size=10.0)
    assert plan.due(10.0) == (0.0, True)
    assert plan.due(15.0) == (5.0, True)
    assert plan.due(25.0) == (10.0, False)  # holding in (1, 0)
    assert plan.due(35.0) == (15.0, True)
    assert plan.due(99.0) == (20.0, False)
    assert plan.waypoints() == [(5.0, 5.0), (15.0, 5.0), (25.0, 5.0)]


def test_guidance_steers_along_the_leg_and_keeps_the_schedule():
    plan = TimedPlan(((0, 0), (1, 0), (1, 1)), t0=0.0, step_s=10.0, cell_size=10.0)
    g = Guidance(plan, cruise=2.0)
    heading, speed, arrived = g.command(5.0, 5.0, 5.0)  # half a step late, at the start
    assert 60 < heading < 120 and speed > 1.0 and not arrived  # east-ish, faster than the nominal 1 m/s
    heading, speed, _ = g.command(5.0, 10.0, 5.0)  # on schedule
    assert abs(speed - 1.0) < 1e-9
    _, _, arrived = g.command(30.0, 15.0, 15.0)
    assert arrived
