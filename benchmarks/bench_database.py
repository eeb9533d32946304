"""Time to build the tensor database of the AR-1.456 delta (16 x 32 cosine panels, default grid,
all families: M, Mw, Nw, Ma, height and attitude derivatives, K of both integrations, fits), the
cost per configuration, and the model's cost per call, measured in one run.

Run: python benchmarks/bench_database.py
"""

import time

from aerodb.database import build_database, default_grid
from aerodb.model import Model
from vlm import delta_wing


def main():
    small = delta_wing(aspect_ratio=1.456, n_chord=4, n_span=8)
    build_database(small, [0.5, 1.0])          # compile or load the cached kernels first
    lat = delta_wing(aspect_ratio=1.456, n_chord=16, n_span=32)
    grid = default_grid()
    t = time.perf_counter()
    ds = build_database(lat, grid, "trailing_edge")
    secs = time.perf_counter() - t
    n_cfg = len(grid) * 7 + 1  # each height: the sample, 2 height and 6 attitude stencil points; free air
    print(f"database: {lat.n_rings} panels, {len(grid)} heights, {n_cfg} configurations: {secs:.2f} s "
          f"({1e3 * secs / n_cfg:.1f} ms per configuration, all right-hand sides from one LU each)")
    model = Model.from_dataset(ds)
    model.coefficients(0.7, 0.1)
    n = 20000
    t = time.perf_counter()
    for _ in range(n):
        model.coefficients(0.7, 0.1, 0.02, 0.08, 0.03, 0.01, 0.02, 0.01)
    print(f"model: {1e6 * (time.perf_counter() - t) / n:.2f} us per call (full model, one condition)")


if __name__ == "__main__":
    main()
