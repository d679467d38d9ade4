"""Where the compiled loops spend their time, by function and by source line.

    python benchmarks/profile_lines.py [--instance transit-64-n200-l0] [--seconds 30] [--top 40]

Python profilers stop at a compiled call, and `perf` alone shows numba's code as bare
``[JIT]`` addresses. `gdb`, attached to the process, knows those addresses: numba registers
its machine code with gdb's JIT interface, with line tables when it was compiled with
``NUMBA_DEBUGINFO=1``. So this script

1. starts a child that solves the bench instance (``comcore.bench.run.instances``) over and
   over with the compiled loops, compiled afresh with line tables into an empty
   ``NUMBA_CACHE_DIR`` (a few minutes: the package's own cache is not touched);
2. samples it with ``perf record -F 1999 -p PID`` for ``--seconds``, once it has solved once;
3. asks ``gdb -p PID -batch`` for ``info symbol`` and ``info line *ADDR`` of each sampled
   address, and prints the shares of all samples by compiled function and by line, with the
   line's text (inlined helpers are named by their own lines).

The debug build runs a little slower; the proportions are what it is for. Needs ``perf`` and
``gdb`` (Debian packages ``linux-perf`` and ``gdb``) and the extra ``fast``. Session 18 found the
open list's walk this way (docs/bench.md).
"""

from __future__ import annotations

import argparse
import collections
import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

_CHILD = """
import sys
from comcore.bench.run import instances
from comcore.planning import compiled
from comcore.planning.solver import solve
compiled.prefer()
scene = {i.name: i for i in instances(False)}[sys.argv[1]].make()
solve(scene)
print("ready", flush=True)
for _ in range(10**9):  # (stopped by the parent)
    solve(scene)
"""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--instance", default="transit-64-n200-l0")
    ap.add_argument("--seconds", type=float, default=30.0)
    ap.add_argument("--top", type=int, default=40)
    args = ap.parse_args()
    for tool in ("perf", "gdb"):
        if shutil.which(tool) is None:
            sys.exit(f"profile_lines: {tool} is not installed (Debian: apt install linux-perf gdb)")
    with tempfile.TemporaryDirectory(prefix="comcore-lines-") as tmp:
        env = {**os.environ, "NUMBA_CACHE_DIR": str(Path(tmp) / "cache"), "NUMBA_DEBUGINFO": "1"}
        child = subprocess.Popen(
            [sys.executable, "-c", _CHILD, args.instance], env=env, stdout=subprocess.PIPE, text=True
        )
        try:
            print(f"compiling with line tables and solving {args.instance} once ...", flush=True)
            if child.stdout is None or child.stdout.readline().strip() != "ready":
                sys.exit("profile_lines: the child stopped before its first solve")
            samples = _sampled(child.pid, Path(tmp), args.seconds)
            places = _placed(child.pid, Path(tmp), [a for a, _ in samples])
        finally:
            child.kill()
            child.wait()
    _report(samples, places, args.top)


def _sampled(pid: int, tmp: Path, seconds: float) -> list[tuple[str, float]]:
    """``(address, percent of all samples)`` of every sampled ``[JIT]`` address."""
    data = tmp / "perf.data"
    subprocess.run(
        ["perf", "record", "-F", "1999", "-p", str(pid), "-o", str(data), "--", "sleep", str(seconds)],
        check=True,
        capture_output=True,
    )
    report = subprocess.run(
        ["perf", "report", "-i", str(data), "--sort", "sym", "--stdio"], check=True, capture_output=True, text=True
    ).stdout
    out = []
    for line in report.splitlines():
        m = re.match(r"\s*([\d.]+)%\s+\[\.\]\s+(0x[0-9a-f]+)\s*$", line)
        if m:
            out.append((m.group(2), float(m.group(1))))
    return out


def _placed(pid: int, tmp: Path, addresses: list[str]) -> list[tuple[str, str]]:
    """``(function, "file:line")`` of each address, from gdb attached to the process."""
    cmds = tmp / "cmds.gdb"
    cmds.write_text("".join(f"echo @@\\n\ninfo symbol {a}\ninfo line *{a}\n" for a in addresses))
    said = subprocess.run(
        ["gdb", "-p", str(pid), "-batch", "-x", str(cmds)], capture_output=True, text=True, timeout=600
    ).stdout
    out = []
    for block in said.split("@@\n")[1 : len(addresses) + 1]:
        fn = re.search(r"^(\S+?)(?:\[abi|\(| \+ \d+ in section)", block, re.M)
        line = re.search(r'Line (\d+) of "([^"]+)"', block)
        out.append((fn.group(1) if fn else "?", f"{line.group(2)}:{line.group(1)}" if line else "?"))
    out += [("?", "?")] * (len(addresses) - len(out))
    return out


def _report(samples: list[tuple[str, float]], places: list[tuple[str, str]], top: int) -> None:
    by_function: collections.Counter[str] = collections.Counter()
    by_line: collections.Counter[str] = collections.Counter()
    for (_, share), (fn, line) in zip(samples, places, strict=True):
        by_function[fn] += share
        by_line[line] += share
    print(f"compiled code: {sum(by_function.values()):.1f} % of all samples")
    print("\nby function (% of all samples)")
    for fn, share in by_function.most_common(12):
        print(f"{share:6.2f} %  {fn}")
    print("\nby line (% of all samples)")
    for place, share in by_line.most_common(top):
        print(f"{share:6.2f} %  {place:28s} {_text(place)}")


def _text(place: str) -> str:
    """The source line named ``file:line``, looked for in the package."""
    name, _, number = place.rpartition(":")
    if not number.isdigit():
        return ""
    root = Path(__file__).resolve().parents[1] / "src" / "comcore"
    found = next(iter(root.rglob(name)), None)
    if found is None:
        return ""
    lines = found.read_text().splitlines()
    k = int(number) - 1
    return lines[k].strip()[:80] if 0 <= k < len(lines) else ""


if __name__ == "__main__":
    main()
