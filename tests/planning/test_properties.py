"""Property tests over random small scenarios (hypothesis)."""

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from comcore.errors import NoPathError
from comcore.io.scenario_file import scenario_from_mapping
from comcore.model.conflict import ConflictKind
from comcore.planning.close_quarters import judge_plan
from comcore.planning.conflicts import iter_conflicts
from comcore.planning.solver import solve
from comcore.planning.validate import validate_plan


@st.composite
def scenario_docs(draw):
    w = draw(st.integers(3, 9))
    h = draw(st.integers(3, 9))
    cells = [(x, y) for x in range(w) for y in range(h)]
    n = draw(st.integers(2, min(7, len(cells) // 3)))
    chosen = draw(st.lists(st.sampled_from(cells), min_size=2 * n, max_size=2 * n + 4, unique=True))
    starts, rest = chosen[:n], chosen[n:]
    land = [c for c in rest[n:] if c not in starts]
    vessels = []
    for k, s in enumerate(starts):
        goal = draw(st.sampled_from([c for c in cells if c not in land]))
        v = {"id": f"v{k}", "start": list(s), "goal": list(goal)}
        heading = draw(st.sampled_from([None, "N", "E", "S", "W"]))
        if heading:
            v["heading"] = heading
        vessels.append(v)
    at_goal = draw(st.sampled_from(["leave", "stay"]))
    return {
        "grid": {"width": w, "height": h, "obstacles": [list(c) for c in land]},
        "at_goal": at_goal,
        "vessels": vessels,
    }


def try_solve(doc):
    sc = scenario_from_mapping(doc, "random.yaml")
    try:
        return sc, solve(sc)
    except NoPathError:
        return sc, None


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(scenario_docs())
def test_every_solved_answer_validates_and_every_unresolved_names_a_conflict(doc):
    sc, sol = try_solve(doc)
    if sol is None:
        return
    if sol.solved:
        assert validate_plan(sc, sol.paths, reported_holds=sol.speed_changes()) == []
        assert not sol.unresolved
        reported = {d.vessels for d in sol.departures}
        for ep in judge_plan(sc, sol.paths):
            assert not ep.judged or ep.compliant or (ep.a, ep.b) in reported
    else:
        assert sol.unresolved
        u = sol.unresolved[0]
        remaining = set(iter_conflicts(sol.paths, sc.at_goal))
        if u.conflict.kind is ConflictKind.CLOSE_QUARTERS:
            assert not remaining  # an unsafe conflict, if any, is named before a breach
        elif not u.reason.startswith("cycle"):
            assert u.conflict in remaining
    # Splices never move a start or a goal.
    for v in sc.vessels:
        assert sol.paths[v.id][0] == v.start and sol.paths[v.id][-1] == v.goal
    assert len(sol.nodes) <= 100 + 20 * len(sc.vessels) + 1


@settings(max_examples=150, deadline=None)
@given(scenario_docs(), st.randoms(use_true_random=False))
def test_answers_are_deterministic_and_ignore_vessel_order(doc, rnd):
    sc, sol = try_solve(doc)
    if sol is None:
        return
    shuffled = dict(doc, vessels=list(doc["vessels"]))
    rnd.shuffle(shuffled["vessels"])
    _, again = try_solve(shuffled)
    assert again.paths == sol.paths
    assert again.encounters == sol.encounters and again.unresolved == sol.unresolved
    assert again.status == sol.status
