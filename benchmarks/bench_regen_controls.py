"""`wig regen` of the reference vehicle (2352 rings) with and without control surfaces, from
scratch, one after the other in one run on this machine: the cost of the control families
(its elevator, ailerons and rudder, against the same file with its [[surface.control]] tables
removed: `tests/conftest.py`'s `vehicle_with_controls`, which keeps every integration). Each a whole
`wig regen` process into a temporary folder; prints the wall times, peak memory and the ratio
against the issue's floor (at most 1.3 times the regeneration without controls).

Run: python benchmarks/bench_regen_controls.py
"""

import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TARGET_RATIO = 1.3


def _run(geometry, out):
    t = time.perf_counter()
    subprocess.run([sys.executable, "-m", "pipelines.cli", "regen", str(geometry), "-o", str(out)], check=True,
                   cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
    return time.perf_counter() - t, resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024.0


def main():
    import importlib.util

    # the tests' vehicle with controls (tests/ is not a package: its folders would shadow ours)
    spec = importlib.util.spec_from_file_location("wig_tests_conftest", ROOT / "tests" / "conftest.py")
    conftest = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(conftest)
    vehicle_with_controls = conftest.vehicle_with_controls

    import re

    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        text = vehicle_with_controls()
        (tmp / "controls.toml").write_text(text)
        (tmp / "clean.toml").write_text(re.sub(r"\n *\[\[surface\.control\]\]\n(?: +\S.*\n?)+", "\n", text))
        rows = [("without controls", *_run(tmp / "clean.toml", tmp / "a.h5")),
                ("elevator, ailerons, rudder", *_run(tmp / "controls.toml", tmp / "b.h5"))]
    base = rows[0][1]
    print("wig regen of data/reference_vehicle.toml (2352 rings) with and without its controls, from scratch")
    print(f"{'case':<28} {'wall [s]':>9} {'peak so far [MiB]':>18} {'/ without':>10} {'/ floor 1.3':>12}")
    for name, t, mem in rows:
        print(f"{name:<28} {t:9.1f} {mem:18.0f} {t / base:10.3f} {t / base / TARGET_RATIO:12.3f}")


if __name__ == "__main__":
    main()
