"""Every output is written whole or not at all, with the permissions and links a user expects."""

import os
import signal
import subprocess
import sys
import time

import pytest

from frames.files import check_writable, replacing


def test_replacing_keeps_the_old_file_when_writing_fails(tmp_path):
    out = tmp_path / "sub" / "table.csv"
    with replacing(out) as tmp:
        tmp.write_text("first\n")
    assert out.read_text() == "first\n"
    with pytest.raises(RuntimeError):
        with replacing(out) as tmp:
            tmp.write_text("half")
            raise RuntimeError("interrupted")
    assert out.read_text() == "first\n"
    assert sorted(p.name for p in out.parent.iterdir()) == ["table.csv"]


def test_new_file_takes_the_umask_and_an_old_one_keeps_its_mode(tmp_path):
    old = os.umask(0o022)
    try:
        out = tmp_path / "new.txt"
        with replacing(out) as tmp:
            tmp.write_text("x")
        assert oct(out.stat().st_mode & 0o777) == oct(0o644)
        os.chmod(out, 0o640)
        with replacing(out) as tmp:
            tmp.write_text("y")
        assert oct(out.stat().st_mode & 0o777) == oct(0o640)
        assert out.read_text() == "y"
    finally:
        os.umask(old)


def test_a_symlinked_output_is_written_through(tmp_path):
    real = tmp_path / "real.txt"
    real.write_text("old")
    link = tmp_path / "link.txt"
    link.symlink_to(real)
    with replacing(link) as tmp:
        tmp.write_text("new")
    assert link.is_symlink() and real.read_text() == "new"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["link.txt", "real.txt"]


def test_unwritable_outputs_are_refused_by_name(tmp_path):
    with pytest.raises(ValueError, match="is a folder"):
        check_writable(tmp_path, "--plot")
    f = tmp_path / "file"
    f.write_text("")
    with pytest.raises(ValueError, match="is not a folder"):
        check_writable(f / "out.png", "--plot")
    if os.geteuid() != 0:  # root writes anywhere
        ro = tmp_path / "ro"
        ro.mkdir(mode=0o500)
        with pytest.raises(ValueError, match="not writable"):
            check_writable(ro / "out.png", "--plot")


# `wig tensors` on a tiny lattice whose HDF5 write stalls half-way (a marker file says when), so
# that the signal lands during the write
_STALLED_WRITE = r'''
import sys, time
from contextlib import contextmanager
from pathlib import Path
import aerodb.store
marker = Path(sys.argv[1])
real = aerodb.store.replacing
@contextmanager
def slow(path):  # the database's bytes are in the temporary, not yet renamed over the target
    with real(path) as tmp:
        yield tmp
        marker.write_text(str(tmp))
        time.sleep(60)
aerodb.store.replacing = slow
from pipelines.cli import main
sys.exit(main(["tensors", "--wing", "delta", "--n-chord", "2", "--n-span", "4", "--h-over-c", "0.5", "1",
               "--first-order-attitude", "--body-x-wake", "--degree", "1", "-o", sys.argv[2], "--force"]))
'''


@pytest.mark.parametrize("sig, code, word", [(signal.SIGINT, 130, "interrupted"), (signal.SIGTERM, 143, "terminated")])
def test_a_signal_during_the_database_write_leaves_the_old_file_and_no_temporary(tmp_path, sig, code, word):
    out = tmp_path / "db.h5"
    out.write_bytes(b"the old database")
    marker = tmp_path / "writing"
    # SIGINT's default action restored in the child: a suite started in the background (`nohup ...
    # &`) hands its children SIGINT ignored, and Python then keeps it ignored
    p = subprocess.Popen([sys.executable, "-c", _STALLED_WRITE, str(marker), str(out)], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True,
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    t0 = time.monotonic()
    while not marker.exists():
        assert p.poll() is None, p.communicate()
        assert time.monotonic() - t0 < 300, "the write never started"
        time.sleep(0.1)
    tmp_name = marker.read_text()
    assert os.path.exists(tmp_name)  # the half-written temporary exists now
    p.send_signal(sig)
    _, err = p.communicate(timeout=60)
    assert p.returncode == code
    assert err.strip().splitlines()[-1] == word and "Traceback" not in err
    assert out.read_bytes() == b"the old database"
    assert sorted(x.name for x in tmp_path.iterdir()) == ["db.h5", "writing"]


def test_a_later_write_removes_the_temporaries_of_writers_that_are_gone(tmp_path):
    """A SIGKILL leaves `.NAME.PID.XXXX.tmp`; the next write of NAME removes it (and one of the
    earlier naming without a process id), but never the temporary of a writer still running."""
    out = tmp_path / "fig.png"
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True,
                          text=True).stdout.strip()
    stale = [tmp_path / f".fig.png.{dead}.k3j2ab_9.tmp", tmp_path / ".fig.png.a8b7c6d5.tmp"]
    live = tmp_path / f".fig.png.{os.getpid()}.zz9abcde.tmp"
    # not this write's: another target's (fig.png.h5, fig.h5, other.png), a live writer's, a user's
    kept = [tmp_path / f".other.png.{dead}.k3j2ab_9.tmp", tmp_path / f".fig.png.h5.{dead}.abcdefgh.tmp",
            tmp_path / ".fig.png.notes.tmp", tmp_path / f".fig.png.{dead}.short.tmp", live]
    for p in (*stale, *kept):
        p.write_text("half")
    with replacing(out) as tmp:
        tmp.write_text("whole")
    assert out.read_text() == "whole"
    assert not any(p.exists() for p in stale)
    assert all(p.exists() for p in kept)


def test_figure_formats_are_matplotlibs():
    """The extensions a figure may have are exactly those matplotlib writes."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from frames.files import FIGURE_FORMATS

    assert set(FIGURE_FORMATS) == set(FigureCanvasAgg(Figure()).get_supported_filetypes()) - {"raw", "rgba", "pgf"}


@pytest.mark.parametrize("kind, content, ok", [
    ("png", b"\x89PNG\r\n\x1a\n....", True), ("png", b"my notes\n", False),
    ("pdf", b"%PDF-1.4 ...", True), ("pdf", b"\x89PNG\r\n\x1a\n", False),
    ("csv", b"alpha_deg,CL\n1,2\n", True), ("csv", b"\x00\x01binary", False),
    ("database", b"\x89HDF\r\n\x1a\n not really", False), ("database", b"a geometry = 1\n", False),
])
def test_an_existing_file_is_replaced_only_by_its_own_kind(tmp_path, kind, content, ok):
    from frames.files import check_replaceable

    path = tmp_path / f"out.{'h5' if kind == 'database' else kind}"
    path.write_bytes(content)
    if ok:
        assert check_replaceable(path, "figure" if kind in ("png", "pdf") else kind) == path
    else:
        with pytest.raises(ValueError, match="exists and is not .*--force"):
            check_replaceable(path, "figure" if kind in ("png", "pdf") else kind)
        assert check_replaceable(path, kind if kind != "png" else "figure", force=True) == path
    assert path.read_bytes() == content


def test_a_database_of_this_tool_may_be_replaced_a_foreign_hdf5_not(tmp_path):
    import h5py

    from frames.files import check_replaceable

    ours, foreign = tmp_path / "ours.h5", tmp_path / "foreign.h5"
    with h5py.File(ours, "w") as f:
        f.attrs["schema_version"] = "x"
    with h5py.File(foreign, "w") as f:
        f["data"] = [1.0, 2.0]
    assert check_replaceable(ours, "database") == ours
    with pytest.raises(ValueError, match="foreign.h5 exists and is not a database of this tool"):
        check_replaceable(foreign, "database")


@pytest.mark.parametrize("name", ["fig.h5", "fig.txt", "fig.raw", "fig.pgf"])
def test_a_figure_extension_matplotlib_does_not_write_is_refused(tmp_path, name):
    from frames.files import check_replaceable

    with pytest.raises(ValueError, match="is not a figure format"):
        check_replaceable(tmp_path / name, "figure")
