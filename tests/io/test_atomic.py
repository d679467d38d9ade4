"""Atomic writes: whole files only, with the permissions an ordinary write would give them."""

import os
import stat
import subprocess
import sys

import pytest

from comcore.errors import OutputError
from comcore.io.atomic import write_bytes_atomic, write_text_atomic

posix_only = pytest.mark.skipif(os.name != "posix", reason="permission bits are POSIX")


def _mode(path):
    return stat.S_IMODE(path.stat().st_mode)


def _write_under_umask(umask, path):
    # In a child process: the umask is per process, and setting it here would race with other threads.
    code = (
        f"import os; os.umask({umask}); from comcore.io.atomic import write_text_atomic; "
        f"write_text_atomic({str(path)!r}, 'x')"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


@posix_only
@pytest.mark.parametrize(("umask", "mode"), [(0o022, 0o644), (0o077, 0o600), (0o002, 0o664)])
def test_a_new_file_gets_the_umask_s_permissions(tmp_path, umask, mode):
    path = tmp_path / "out.json"
    _write_under_umask(umask, path)
    assert _mode(path) == mode and path.read_text() == "x"


@posix_only
def test_a_replaced_file_keeps_its_permissions(tmp_path):
    path = tmp_path / "mission.plan"
    path.write_text("old")
    path.chmod(0o640)
    write_text_atomic(path, "new")
    assert path.read_text() == "new" and _mode(path) == 0o640


def test_nothing_is_left_beside_the_file_and_a_failed_write_leaves_the_old_one(tmp_path, monkeypatch):
    path = tmp_path / "solution.json"
    write_bytes_atomic(path, b"one")
    assert [p.name for p in tmp_path.iterdir()] == ["solution.json"]

    def crash(*_):
        raise OSError("disk full")

    monkeypatch.setattr(os, "fsync", crash)
    with pytest.raises(OutputError, match="solution.json: cannot be written: disk full"):
        write_bytes_atomic(path, b"two")
    assert path.read_bytes() == b"one" and [p.name for p in tmp_path.iterdir()] == ["solution.json"]


def test_a_place_that_cannot_be_written_is_an_output_error_and_an_os_error(tmp_path):
    (tmp_path / "plans").write_text("a file where a folder should be")
    with pytest.raises(OutputError) as caught:
        write_text_atomic(tmp_path / "plans" / "red.plan", "{}")
    assert isinstance(caught.value, OSError) and caught.value.source == str(tmp_path / "plans")
    target = tmp_path / "folder"
    target.mkdir()
    with pytest.raises(OutputError, match="cannot be written"):
        write_text_atomic(target, "x")  # a folder is in the place of the file
    assert sorted(p.name for p in tmp_path.iterdir()) == ["folder", "plans"] and not any(target.iterdir())
