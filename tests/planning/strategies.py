"""Hypothesis strategies shared by the planning tests: short walks on a small grid."""

from hypothesis import strategies as st

cells = st.tuples(st.integers(0, 5), st.integers(0, 5))


def walk(start, moves):
    """The path from ``start`` taking one ``(dx, dy)`` move (or a hold) a step."""
    out = [start]
    for dx, dy in moves:
        out.append((out[-1][0] + dx, out[-1][1] + dy))
    return tuple(out)


def walks(max_moves: int):
    """Paths of up to ``max_moves`` moves, holds included, from any cell of a 6 × 6 grid."""
    moves = st.lists(st.sampled_from([(1, 0), (0, 1), (-1, 0), (0, -1), (0, 0)]), max_size=max_moves)
    return st.builds(walk, cells, moves)
