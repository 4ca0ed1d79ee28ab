#!/usr/bin/env python3
"""The cost of creepkit.affine_fit from Python against the C++ call it makes, for 10^6 grains.

The system is bench_affine_fit.cpp's, built here with numpy: N points uniform in a cube at the number
density 0.7 d_p^-3, sorted along a Morton curve, moved by a small affine map plus Gaussian noise 1e-5,
neighbours within 1.6 d_p (about 12 a grain). The Python call takes Cartesian (N, 3) arrays and a
Neighbors list built once; the C++ side is bench-bench_affine_fit's BM_FitAffineOnce (fit_affine() with
fresh result arrays, as the binding must return new ones). Both medians are printed side by side.

Usage: PYTHONPATH=build/release/python /usr/bin/python3 bench/python_affine_fit.py build/release/bin \
           [--n 1000000] [--threads 2] [--repetitions 5]
"""
import argparse
import json
import os
import subprocess
import sys
import time


def morton_order(s):
    import numpy as np
    q = np.minimum((s * (1 << 20)).astype(np.uint64), np.uint64((1 << 21) - 1))

    def spread(x):
        x = x & np.uint64(0x1fffff)
        for shift, mask in ((32, 0x1f00000000ffff), (16, 0x1f0000ff0000ff), (8, 0x100f00f00f00f00f),
                            (4, 0x10c30c30c30c30c3), (2, 0x1249249249249249)):
            x = (x | (x << np.uint64(shift))) & np.uint64(mask)
        return x

    code = spread(q[:, 0]) | (spread(q[:, 1]) << np.uint64(1)) | (spread(q[:, 2]) << np.uint64(2))
    return np.argsort(code, kind="stable")


def python_median(n, repetitions):
    import numpy as np
    import creepkit
    L = (n / 0.7) ** (1 / 3)
    h_a = L * np.eye(3)
    A = np.diag([1 - 1e-4, 1 + 4e-5, 1 + 4e-5])
    rng = np.random.default_rng(42)
    s = rng.uniform(0, 1, (n, 3))
    s = s[morton_order(s)]
    box_a, box_b = creepkit.Box.from_matrix(h_a), creepkit.Box.from_matrix(A @ h_a)
    r_a = s @ h_a.T
    r_b = s @ (A @ h_a).T + rng.normal(0, 1e-5, (n, 3))
    neighbors = creepkit.neighbors_within(box_a, r_a, 1.6)
    creepkit.affine_fit(box_a, r_a, box_b, r_b, neighbors=neighbors)  # warm-up: page faults, thread pool
    times = []
    for _ in range(repetitions):
        t0 = time.perf_counter()
        fit = creepkit.affine_fit(box_a, r_a, box_b, r_b, neighbors=neighbors)
        times.append(time.perf_counter() - t0)
        del fit
    return sorted(times)[len(times) // 2] * 1e3, neighbors.index.size / n


def cpp_median(bin_dir, n, threads, repetitions):
    out = subprocess.run([os.path.join(bin_dir, "bench-bench_affine_fit"),
                          f"--benchmark_filter=BM_FitAffineOnce/{n}/{threads}/",
                          f"--benchmark_repetitions={repetitions}", "--benchmark_format=json"],
                         check=True, capture_output=True, text=True).stdout
    rows = [b for b in json.loads(out)["benchmarks"] if b.get("aggregate_name") == "median"]
    if not rows:
        sys.exit(f"bench-bench_affine_fit has no BM_FitAffineOnce/{n}/{threads}")
    return rows[0]["real_time"]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("bin_dir")
    ap.add_argument("--n", type=int, default=1000000)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--repetitions", type=int, default=5)
    a = ap.parse_args()
    os.environ["OMP_NUM_THREADS"] = str(a.threads)  # before the module (and its OpenMP runtime) loads
    py, per_grain = python_median(a.n, a.repetitions)
    cpp = cpp_median(a.bin_dir, a.n, a.threads, a.repetitions)
    print(f"affine fit of {a.n} grains ({per_grain:.1f} neighbours each), {a.threads} threads, "
          f"median of {a.repetitions}:")
    print(f"  C++ fit_affine()          {cpp:9.1f} ms")
    print(f"  Python creepkit.affine_fit {py:8.1f} ms   ({100 * (py / cpp - 1):+.1f} %)")


if __name__ == "__main__":
    main()
