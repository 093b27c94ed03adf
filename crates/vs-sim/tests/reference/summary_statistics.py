"""Reference summary statistics and histograms for the Monte Carlo summary tests.

The values are x_k = 3 sin(0.7 k) + 0.01 k for k = 0 .. n-1, with n = 101 (odd) and
n = 100 (even). numpy computes the mean, the sample standard deviation (ddof = 1), the
extremes, the median and the 5th/95th percentiles by linear interpolation between order
statistics (numpy's default method "linear", type 7 of Hyndman and Fan), and a 10-bin
histogram over [min, max]. Run: python3 summary_statistics.py > summary_statistics.txt
"""

import numpy as np

BINS = 10

for n in (101, 100):
    k = np.arange(n, dtype=float)
    x = 3.0 * np.sin(0.7 * k) + 0.01 * k
    counts, edges = np.histogram(x, bins=BINS, range=(x.min(), x.max()))
    # The Rust side computes sin with its own libm: a value within a few ulps of an inner
    # edge could land in the neighbouring bin, so make sure none is that close.
    gaps = np.abs(x[:, None] - edges[None, 1:-1])
    assert gaps.min() > 1e-9, gaps.min()
    print(f"n {n}")
    print(f"mean {float(x.mean())!r}")
    print(f"std {float(x.std(ddof=1))!r}")
    print(f"min {float(x.min())!r}")
    print(f"max {float(x.max())!r}")
    print(f"median {float(np.median(x))!r}")
    print(f"p05 {float(np.percentile(x, 5))!r}")
    print(f"p95 {float(np.percentile(x, 95))!r}")
    print("counts " + " ".join(str(c) for c in counts))
