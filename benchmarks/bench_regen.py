"""`wig regen` of the reference vehicle (data/reference_vehicle.toml, its default lattice) from
scratch in-process, from scratch on a local Dask cluster of `--workers` processes, and the
cached rerun, in one run on this machine; each a whole `wig regen` process into a temporary
folder, its wall time printed with its ratio to the in-process run and to the issue's target
(10 minutes from scratch).

Run: python benchmarks/bench_regen.py [--workers 2] [--geometry data/reference_vehicle.toml]
"""

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TARGET_S = 600.0


def _run(args):
    t = time.perf_counter()
    subprocess.run([sys.executable, "-m", "pipelines.cli", "regen", *args], check=True, cwd=ROOT,
                   stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
    return time.perf_counter() - t


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--geometry", default=str(ROOT / "data" / "reference_vehicle.toml"))
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        rows = [("from scratch, in-process", _run([args.geometry, "-o", str(tmp / "a.h5")])),
                (f"from scratch, --workers {args.workers}",
                 _run([args.geometry, "-o", str(tmp / "b.h5"), "--workers", str(args.workers)])),
                ("cached rerun", _run([args.geometry, "-o", str(tmp / "a.h5")]))]
    base = rows[0][1]
    print(f"wig regen {args.geometry}")
    print(f"{'case':<28} {'wall [s]':>9} {'/ in-process':>13} {'/ target':>9}")
    for name, t in rows:
        print(f"{name:<28} {t:9.1f} {t / base:13.3f} {t / TARGET_S:9.3f}")


if __name__ == "__main__":
    main()
