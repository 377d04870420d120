"""Regression tests for the file findings of the reliability audit (issue 11, issue 12).

One test per finding, named after it (D1 data loss, W3 wrong result, E4 wrong error type,
K2/K4 cosmetic, H3 unbounded memory); each failed on the code before the fix.
"""

from __future__ import annotations

import json
import os
import resource
import signal
import stat
import subprocess
import sys
import textwrap
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import subdiv
from subdiv.core.errors import InvalidPointsError, PointsFileError
from subdiv.io import read_points, write_points

PYTHON_DIR = Path(subdiv.__file__).resolve().parents[1]  # subprocesses run the same code
STAR = PYTHON_DIR / "subdiv" / "data" / "star.csv"
P = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
EXPECTED_CSV = "x,y\n0.0,0.0\n1.0,0.0\n1.0,1.0\n0.0,1.0\n"
IS_ROOT = hasattr(os, "geteuid") and os.geteuid() == 0


def _cli(*args: str, **kwargs: object) -> subprocess.CompletedProcess[bytes]:
    env = {**os.environ, "PYTHONPATH": str(PYTHON_DIR)}
    streams = {"stdout": subprocess.PIPE, "stderr": subprocess.PIPE, **kwargs}
    return subprocess.run([sys.executable, "-m", "subdiv", *args], env=env, timeout=120,
                          **streams)  # type: ignore[call-overload]


def _mknod_or_skip(path: Path, major: int, minor: int) -> None:
    try:
        os.mknod(path, stat.S_IFCHR | 0o666, os.makedev(major, minor))
    except (PermissionError, OSError) as err:
        pytest.skip(f"cannot create a device node here: {err}")


# D1: the writer renamed a regular file over whatever -o named -------------------------------

def test_d1_device_node_is_written_not_replaced(tmp_path: Path) -> None:
    """`-o /dev/full` replaced the device node with a CSV file (as root)."""
    full = tmp_path / "full"
    _mknod_or_skip(full, 1, 7)  # a copy of /dev/full: writes fail with ENOSPC
    with pytest.raises(PointsFileError, match="No space left"):
        write_points(full, P, "csv")
    assert stat.S_ISCHR(full.lstat().st_mode)
    null = tmp_path / "null"
    _mknod_or_skip(null, 1, 3)
    write_points(null, P, "csv")
    assert stat.S_ISCHR(null.lstat().st_mode)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["full", "null"]


def test_d1_fifo_is_written_through(tmp_path: Path) -> None:
    """A FIFO became a regular file and its reader got nothing."""
    fifo = tmp_path / "f.csv"
    os.mkfifo(fifo)
    received: list[bytes] = []
    reader = threading.Thread(target=lambda: received.append(fifo.read_bytes()))
    reader.start()
    write_points(fifo, P)
    reader.join(timeout=30)
    assert received == [EXPECTED_CSV.encode()]
    assert stat.S_ISFIFO(fifo.lstat().st_mode)


def test_d1_symlink_is_written_through(tmp_path: Path) -> None:
    """The link was replaced by a file and its target left stale."""
    real = tmp_path / "real.csv"
    real.write_text("old\n")
    link = tmp_path / "link.csv"
    link.symlink_to(real.name)
    write_points(link, P)
    assert link.is_symlink() and os.readlink(link) == "real.csv"
    assert real.read_text() == EXPECTED_CSV
    dangling = tmp_path / "dangling.csv"
    dangling.symlink_to("made-through-link.csv")
    write_points(dangling, P)
    assert dangling.is_symlink() and (tmp_path / "made-through-link.csv").read_text() == \
        EXPECTED_CSV


def test_d1_symlink_to_proc_fd_writes_to_the_descriptor(tmp_path: Path) -> None:
    """`ln -s /proc/self/fd/1 s.csv; -o s.csv` wrote nothing to stdout, replaced the link."""
    read_end, write_end = os.pipe()
    link = tmp_path / "s.csv"
    link.symlink_to(f"/proc/self/fd/{write_end}")
    try:
        write_points(link, P)
    finally:
        os.close(write_end)
    with os.fdopen(read_end, "rb") as pipe:
        assert pipe.read() == EXPECTED_CSV.encode()
    assert link.is_symlink()


def test_d1_read_only_file_is_refused_even_for_root(tmp_path: Path) -> None:
    """`chmod 444 ro.csv; -o ro.csv` overwrote it (the shell's `>` refuses)."""
    target = tmp_path / "ro.csv"
    target.write_text("PROTECTED\n")
    target.chmod(0o444)
    with pytest.raises(PointsFileError, match=r"read-only.*chmod u\+w.*another -o"):
        write_points(target, P)
    assert target.read_text() == "PROTECTED\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["ro.csv"]
    result = _cli("refine", "chaikin", "-k", "1", "-i", str(STAR), "-o", str(target))
    assert result.returncode == 2
    assert result.stderr.decode().count("\n") == 1 and "read-only" in result.stderr.decode()
    assert target.read_text() == "PROTECTED\n"


def test_d1_mode_and_owner_are_kept(tmp_path: Path) -> None:
    """A 0600 file owned by uid 1234 became 0644 and owned by root."""
    target = tmp_path / "secret.csv"
    target.write_text("old\n")
    target.chmod(0o600)
    owner = 1234 if IS_ROOT else os.getuid()
    if IS_ROOT:
        os.chown(target, owner, 4321)
    write_points(target, P)
    info = target.stat()
    assert stat.S_IMODE(info.st_mode) == 0o600
    assert info.st_uid == owner
    if IS_ROOT:
        assert info.st_gid == 4321
    assert target.read_text() == EXPECTED_CSV


def test_d1_new_file_gets_the_umask_mode(tmp_path: Path) -> None:
    old = os.umask(0o027)
    try:
        write_points(tmp_path / "new.csv", P)
    finally:
        os.umask(old)
    assert stat.S_IMODE((tmp_path / "new.csv").stat().st_mode) == 0o640


@pytest.mark.parametrize("named_temporary", [False, True], ids=["O_TMPFILE", "mkstemp"])
def test_d2_data_and_rename_are_synced(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                       named_temporary: bool) -> None:
    """Durable writes: the file is fsynced before the rename, its folder after it, so a
    power loss after "wrote ..." cannot leave an empty file (both temporary kinds)."""
    import subdiv.core.atomic as atomic

    if named_temporary:  # the path taken where O_TMPFILE is missing
        monkeypatch.delattr(atomic.os, "O_TMPFILE", raising=False)
    events: list[str] = []
    real_fsync, real_replace = os.fsync, os.replace

    def fsync(fd: int) -> None:
        events.append("fsync dir" if stat.S_ISDIR(os.fstat(fd).st_mode) else "fsync file")
        real_fsync(fd)

    def replace(src: str, dst: str) -> None:
        events.append("rename")
        real_replace(src, dst)

    monkeypatch.setattr(atomic.os, "fsync", fsync)
    monkeypatch.setattr(atomic.os, "replace", replace)
    target = tmp_path / "out.csv"
    write_points(target, np.array([[0.0, 1.0], [2.0, 3.0]]))
    assert events == ["fsync file", "rename", "fsync dir"]
    assert read_points(target).shape == (2, 2)


def test_d2_failed_sync_is_an_error_and_keeps_the_old_file(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import errno

    import subdiv.core.atomic as atomic

    target = tmp_path / "out.csv"
    target.write_text("x,y\n9,9\n")

    def failing(fd: int) -> None:
        raise OSError(errno.EIO, "Input/output error")

    monkeypatch.setattr(atomic.os, "fsync", failing)
    with pytest.raises(PointsFileError, match="Input/output error"):
        write_points(target, np.array([[0.0, 1.0], [2.0, 3.0]]))
    assert target.read_text() == "x,y\n9,9\n"
    assert os.listdir(tmp_path) == ["out.csv"]


def test_d1_dev_stdout_and_dash_write_to_stdout(tmp_path: Path) -> None:
    """`-o /dev/stdout` failed or replaced the node; `-` is stdout."""
    from subdiv.core.atomic import output_kind

    # Checked before the real /dev/stdout is named: a writer that renamed over it would
    # replace this machine's /dev/stdout (it did, as root, before the fix).
    assert output_kind("/dev/stdout") == "direct" and output_kind("-") == "stdout"
    for target in ("/dev/stdout", "-"):
        result = _cli("refine", "chaikin", "-k", "1", "-i", str(STAR), "-o", target,
                      "--format", "csv")
        assert result.returncode == 0, result.stderr
        lines = result.stdout.decode().splitlines()
        assert lines[0] == "x,y" and len(lines) == 1 + 20 + 1  # closed: start repeated
    out = tmp_path / "redirected.csv"
    with out.open("wb") as handle:  # stdout redirected to a file: written through it
        result = _cli("refine", "chaikin", "-k", "1", "-i", str(STAR), "-o", "/dev/stdout",
                      "--format", "csv", stdout=handle)
    assert result.returncode == 0
    assert len(out.read_text().splitlines()) == 22


def test_d1_output_equal_to_input_replaced_only_after_success(tmp_path: Path) -> None:
    data = tmp_path / "in.csv"
    data.write_text(STAR.read_text())
    before = data.read_text()
    overflow = _cli("refine", "--mask", "[1e300, 1e300]", "-k", "3", "-i", str(data),
                    "-o", str(data))
    assert overflow.returncode == 2  # NaN/inf result refused: the input stays
    assert data.read_text() == before
    ok = _cli("refine", "chaikin", "-k", "1", "-i", str(data), "-o", str(data))
    assert ok.returncode == 0
    assert len(read_points(data)) == 2 * (len(read_points(STAR)) - 1) + 1  # closing repeats
    assert sorted(p.name for p in tmp_path.iterdir()) == ["in.csv"]


# K4: SIGTERM / SIGKILL during a write left a hidden temporary of hundreds of MB -------------

_WRITER = textwrap.dedent("""
    import os, sys
    import numpy as np
    from subdiv.io import write_points
    if sys.argv[3] == "named":
        del os.O_TMPFILE  # force the named-temporary fallback
    points = np.random.default_rng(0).normal(size=(int(sys.argv[2]), 3))
    print("ready", flush=True)
    write_points(sys.argv[1], points)
    print("finished", flush=True)
""")


def _partial_temporary(pid: int, folder: Path, target: Path) -> bool:
    """Whether process ``pid`` has a temporary for ``target`` open with some data in it."""
    try:
        fds = os.listdir(f"/proc/{pid}/fd")
    except OSError:
        return False
    for fd in fds:
        try:
            name = os.readlink(f"/proc/{pid}/fd/{fd}")
            size = os.stat(f"/proc/{pid}/fd/{fd}").st_size
        except OSError:
            continue
        if name.startswith(str(folder)) and name != str(target) and size > 0:
            return True
    return False


@pytest.mark.skipif(not Path("/proc/self/fd").is_dir(), reason="needs /proc")
@pytest.mark.parametrize(("sig", "temporary"), [
    (signal.SIGTERM, "unnamed"), (signal.SIGKILL, "unnamed"), (signal.SIGTERM, "named"),
])
def test_k4_killed_write_leaves_old_output_and_no_temporary(tmp_path: Path, sig: int,
                                                            temporary: str) -> None:
    target = tmp_path / "out.csv"
    target.write_text("old output\n")
    env = {**os.environ, "PYTHONPATH": str(PYTHON_DIR)}
    child = subprocess.Popen([sys.executable, "-c", _WRITER, str(target), "3000000",
                              temporary], env=env, stdout=subprocess.PIPE, text=True)
    try:
        assert child.stdout is not None and child.stdout.readline() == "ready\n"
        deadline = time.monotonic() + 60
        while not _partial_temporary(child.pid, tmp_path, target):
            assert child.poll() is None, "the write finished before it could be killed"
            assert time.monotonic() < deadline
            time.sleep(0.002)
        child.send_signal(sig)
        assert child.wait(timeout=60) == -sig
    finally:
        if child.poll() is None:
            child.kill()
            child.wait()
    assert target.read_text() == "old output\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.csv"]


# W3: first point lost ---------------------------------------------------------------------

def test_w3_bom_without_header_keeps_first_point(tmp_path: Path) -> None:
    path = tmp_path / "b.csv"
    path.write_bytes(b"\xef\xbb\xbf0,0\n1,0\n1,1\n0,1\n")
    np.testing.assert_array_equal(read_points(path), P)
    with_header = tmp_path / "h.csv"
    with_header.write_bytes(b"\xef\xbb\xbfx,y\n0,0\n1,0\n1,1\n0,1\n")
    np.testing.assert_array_equal(read_points(with_header), P)


def test_w3_typo_in_first_row_is_an_error_not_a_header(tmp_path: Path) -> None:
    path = tmp_path / "t.csv"
    path.write_text("O,0\n1,0\n1,1\n0,1\n")
    with pytest.raises(PointsFileError, match=r"line 1: 'O,0'.*'O' is not a number"):
        read_points(path)
    path.write_text("x,0\n1,0\n")  # a name and a number: not a header either
    with pytest.raises(PointsFileError, match="line 1"):
        read_points(path)


# E4: Python/numpy errors let through --------------------------------------------------------

def test_e4_deeply_nested_json(tmp_path: Path) -> None:
    path = tmp_path / "d.json"
    path.write_text("[" * 3000 + "1" + "]" * 3000)
    with pytest.raises(PointsFileError, match=r"nested too deeply \(at line 1 column 5\)"):
        read_points(path)
    path.write_text("[" * 100_000 + "]" * 100_000)
    with pytest.raises(PointsFileError, match="nested"):
        read_points(path)


def test_e4_huge_json_integer(tmp_path: Path) -> None:
    path = tmp_path / "i.json"
    path.write_text("[[0, 1], [2, " + "9" * 400 + "]]")
    with pytest.raises(PointsFileError, match=r"400 characters\) at line 1 column 14"):
        read_points(path)


def test_e4_npy_header_claiming_more_than_the_file(tmp_path: Path) -> None:
    path = tmp_path / "h.npy"
    np.save(path, np.zeros((2, 2)))
    raw = path.read_bytes()
    path.write_bytes(raw.replace(b"(2, 2)", b"(100000000000, 2)"))
    with pytest.raises(PointsFileError, match=r"claims shape \(100000000000, 2\)"):
        read_points(path)
    result = _cli("refine", "chaikin", "-i", str(path))
    assert result.returncode == 2 and b"Traceback" not in result.stderr


# K2: non-numbers coerced into coordinates ---------------------------------------------------

@pytest.mark.parametrize(("text", "what"), [
    ("[[true, false], [true, true], [false, false]]", "true/false"),
    ('[["0", "0"], ["1", "0"], ["1", "1"]]', "a string"),
    ("[[0, null], [1, 2]]", "null"),
    ('{"points": [[0, 1], [2, {"a": 1}]]}', "an object"),
])
def test_k2_json_non_numbers_refused(tmp_path: Path, text: str, what: str) -> None:
    path = tmp_path / "p.json"
    path.write_text(text)
    with pytest.raises(PointsFileError, match=f"coordinate .* is {what}"):
        read_points(path)


def test_k2_datetime_arrays_refused(tmp_path: Path) -> None:
    stamps = np.array([["2020-01-01", "2020-01-02"]] * 3, dtype="datetime64[D]")
    path = tmp_path / "t.npy"
    np.save(path, stamps)
    with pytest.raises(PointsFileError, match="numeric"):
        read_points(path)
    with pytest.raises(InvalidPointsError, match="numbers"):
        write_points(tmp_path / "t.csv", stamps)
    with pytest.raises(InvalidPointsError, match="numbers"):
        write_points(tmp_path / "t.csv", stamps - stamps)  # timedelta64
    for coordinates in (stamps, stamps - stamps, np.array([["0", "1"]] * 3)):
        with pytest.raises(InvalidPointsError, match="real numbers"):
            subdiv.refine("chaikin", coordinates, 1)


# W2 (files part): NaN written silently to CSV and SVG, refused by JSON ----------------------

@pytest.mark.parametrize("suffix", ["csv", "tsv", "json", "npy", "npz", "obj", "ply", "svg"])
def test_w2_non_finite_refused_in_every_format(tmp_path: Path, suffix: str) -> None:
    target = tmp_path / f"o.{suffix}"
    target.write_bytes(b"old")
    with pytest.raises(InvalidPointsError, match="NaN or infinite"):
        write_points(target, np.array([[0.0, 1.0], [np.inf, 2.0], [1.0, np.nan]]))
    assert target.read_bytes() == b"old"


# H3 (files part): text writers peaked at 13-17x the result ----------------------------------

_PEAK = textwrap.dedent("""
    import resource, sys
    import numpy as np
    from subdiv.io import write_points
    points = np.random.default_rng(0).normal(size=(2_000_000, 3))  # 48 MB
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    write_points(sys.argv[1], points)
    after = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    print((after - before) * 1024)
""")


@pytest.mark.parametrize("suffix", ["csv", "json"])
def test_h3_text_write_peak_memory_is_near_the_array(tmp_path: Path, suffix: str) -> None:
    env = {**os.environ, "PYTHONPATH": str(PYTHON_DIR)}
    out = subprocess.run([sys.executable, "-c", _PEAK, str(tmp_path / f"o.{suffix}")],
                         env=env, capture_output=True, text=True, timeout=300, check=True)
    extra = int(out.stdout.strip())
    assert extra <= 64 * 2**20, f"text write used {extra / 2**20:.0f} MiB beyond the array"
    assert len(read_points(tmp_path / f"o.{suffix}")) == 2_000_000
    assert resource.getrusage(resource.RUSAGE_SELF).ru_maxrss > 0


def test_json_written_is_what_json_dumps_gives(tmp_path: Path) -> None:
    rng = np.random.default_rng(1)
    batch = rng.normal(size=(3, 5, 2)) * 10.0 ** rng.integers(-30, 30, size=(3, 5, 2))
    path = tmp_path / "b.json"
    write_points(path, batch)
    assert path.read_text() == json.dumps({"points": batch.tolist()}) + "\n"
    t = np.linspace(0, 1, 5)
    write_points(path, batch[0], parameters=t)
    assert path.read_text() == json.dumps({"points": batch[0].tolist(),
                                           "parameters": t.tolist()}) + "\n"


_READ_PEAK = textwrap.dedent("""
    import resource, sys
    from subdiv.io import read_points
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    points = read_points(sys.argv[1])
    after = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    print(points.shape[0], points.nbytes, (after - before) * 1024)
""")


def test_h3_csv_read_is_streamed_near_the_array(tmp_path: Path) -> None:
    """Issue 12: reading a big CSV/TSV is streamed (the old reader held text and lists)."""
    path = tmp_path / "big.csv"
    write_points(path, np.random.default_rng(0).normal(size=(2_000_000, 3)))
    env = {**os.environ, "PYTHONPATH": str(PYTHON_DIR)}
    out = subprocess.run([sys.executable, "-c", _READ_PEAK, str(path)], env=env,
                         capture_output=True, text=True, timeout=300, check=True)
    rows, nbytes, extra = map(int, out.stdout.split())
    assert rows == 2_000_000
    assert extra <= nbytes + 64 * 2**20, f"read used {extra / 2**20:.0f} MiB for " \
        f"a {nbytes / 2**20:.0f} MiB array"


def test_figures_and_meshes_write_like_every_other_output(tmp_path) -> None:
    """plot -o and subdiv surface -o go through the same open_output as refine -o."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    from subdiv.plotting.figures import save_figure
    from subdiv.surface.nets import atomic_path

    fig = Figure()
    fig.add_subplot().plot([0, 1], [0, 1])
    locked = tmp_path / "locked.png"
    locked.write_bytes(b"keep")
    locked.chmod(0o444)
    with pytest.raises(PointsFileError, match="read-only"):
        save_figure(fig, locked)
    assert locked.read_bytes() == b"keep"
    real = tmp_path / "real.png"
    real.write_bytes(b"old")
    real.chmod(0o600)
    link = tmp_path / "link.png"
    link.symlink_to(real)
    save_figure(fig, link)
    assert link.is_symlink() and real.read_bytes().startswith(b"\x89PNG")
    assert stat.S_IMODE(real.stat().st_mode) == 0o600
    mesh_locked = tmp_path / "mesh.obj"
    mesh_locked.write_text("keep")
    mesh_locked.chmod(0o444)
    with pytest.raises(PointsFileError, match="read-only"), atomic_path(mesh_locked) as tmp:
        Path(tmp).write_text("v 0 0 0\n")
    assert mesh_locked.read_text() == "keep"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["link.png", "locked.png",
                                                          "mesh.obj", "real.png"]


def test_unbuffered_stdout_gets_every_byte_of_a_partial_writer() -> None:
    """``PYTHONUNBUFFERED``: ``sys.stdout.buffer`` is a raw stream whose ``write`` may write
    part of a chunk and return the count; nothing of a chunk may be dropped."""
    import io

    import numpy as np

    from subdiv.io import write_points

    class Trickle(io.RawIOBase):
        def __init__(self) -> None:
            self.data = bytearray()

        def writable(self) -> bool:
            return True

        def write(self, b) -> int:  # at most 7 bytes a call, like a full pipe
            chunk = bytes(b[:7])
            self.data += chunk
            return len(chunk)

    raw = Trickle()

    class Stdout:  # a text stdout whose binary layer is the raw stream
        buffer = raw

        def write(self, text: str) -> int:
            return len(text)

        def flush(self) -> None:
            pass

    points = np.random.default_rng(0).normal(size=(300, 2))
    write_points("-", points, stdout=Stdout())
    assert raw.data.decode().splitlines()[0] == "x,y"
    back = np.array([[float(v) for v in ln.split(",")] for ln in raw.data.decode().split()[1:]])
    np.testing.assert_array_equal(back, points)
