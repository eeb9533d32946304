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
import sys, time, xarray
from pathlib import Path
marker = Path(sys.argv[1])
real = xarray.Dataset.to_netcdf
def slow(self, path, *a, **k):
    real(self, path, *a, **k)
    marker.write_text(str(path))
    time.sleep(60)
xarray.Dataset.to_netcdf = slow
from pipelines.cli import main
sys.exit(main(["tensors", "--wing", "delta", "--n-chord", "2", "--n-span", "4", "--h-over-c", "0.5", "1",
               "--first-order-attitude", "--body-x-wake", "--degree", "1", "-o", sys.argv[2]]))
'''


@pytest.mark.parametrize("sig, code, word", [(signal.SIGINT, 130, "interrupted"), (signal.SIGTERM, 143, "terminated")])
def test_a_signal_during_the_database_write_leaves_the_old_file_and_no_temporary(tmp_path, sig, code, word):
    out = tmp_path / "db.h5"
    out.write_bytes(b"the old database")
    marker = tmp_path / "writing"
    p = subprocess.Popen([sys.executable, "-c", _STALLED_WRITE, str(marker), str(out)], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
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
