#!/usr/bin/env python3
"""core/extremes.h against SciPy (Debian's python3-scipy, installed by
scripts/setup.sh --test): the maximum-likelihood fit against scipy.stats.gumbel_r.fit
to 1e-6 relative, the Anderson-Darling statistic against scipy.stats.anderson, and the
ends of each 95% profile interval against a profile likelihood maximised by
scipy.optimize. Exits 77 (reported as skipped) where SciPy is missing.

    gumbel_scipy_test.py BUILD/tests/gumbel_tool
"""
import subprocess
import sys

try:
    import numpy as np
    from scipy import optimize, stats
except ImportError:
    print("SKIP: SciPy is not installed (scripts/setup.sh --test installs python3-scipy)")
    sys.exit(77)

TOOL = sys.argv[1]
REL = 1e-6
failures = []


def check(name, got, want, tol):
    if not abs(got - want) <= tol:
        failures.append(f"{name}: got {got!r}, SciPy {want!r} (tolerance {tol:g})")


def profile(x, fixed, y=0.0):
    """max over beta of ln L with mu = fixed - beta y (y = 0: mu held at `fixed`)."""
    def neg(u):
        b = np.exp(u)
        return -np.sum(stats.gumbel_r.logpdf(x, loc=fixed - b * y, scale=b))
    r = optimize.minimize_scalar(neg, bracket=(np.log(np.std(x)) - 1, np.log(np.std(x)) + 1),
                                 tol=1e-12)
    return -r.fun


def scale_profile(x, b):
    r = optimize.minimize_scalar(
        lambda m: -np.sum(stats.gumbel_r.logpdf(x, loc=m, scale=b)),
        bracket=(np.mean(x) - b, np.mean(x) + b), tol=1e-12)
    return -r.fun


THRESHOLD = stats.chi2.ppf(0.95, 1) / 2
cases = 0
for seed, n, loc, scale, exposure in [(1, 3, 0.3e6, 0.04e6, 10.0), (2, 5, 0.6e6, 0.05e6, 3.6),
                                      (3, 10, 1.0, 0.2, 100.0), (4, 30, 250.0, 40.0, 10.0),
                                      (5, 100, -3.0, 1.5, 1e4), (6, 500, 2e7, 1e5, 2.0)]:
    x = stats.gumbel_r.rvs(loc=loc, scale=scale, size=n, random_state=np.random.default_rng(seed))
    text = " ".join(repr(float(v)) for v in x)
    out = subprocess.run([TOOL], input=f"{exposure!r} {text}", capture_output=True, text=True,
                         check=True).stdout.split()
    mu, beta, ll, a2, crit, mlo, mhi, blo, bhi, zlo, zhi, z = map(float, out)
    fl, fs = stats.gumbel_r.fit(x)
    tag = f"n={n} seed={seed}"
    check(f"{tag} scale", beta, fs, REL * fs)
    check(f"{tag} location", mu, fl, REL * fs)
    check(f"{tag} log-likelihood", ll, np.sum(stats.gumbel_r.logpdf(x, loc=fl, scale=fs)), 1e-8 * n)
    if n >= 5:  # scipy.stats.anderson refuses fewer
        ad = stats.anderson(x, "gumbel_r")
        check(f"{tag} Anderson-Darling", a2, ad.statistic, 1e-6 * max(1.0, ad.statistic))
        check(f"{tag} 5% critical value", crit, ad.critical_values[2], 1e-3)
    yN = -np.log(-np.log1p(-1.0 / exposure))
    check(f"{tag} return level", z, fl + fs * yN, REL * fs * max(1.0, yN))
    for name, end, prof in [("location", mlo, lambda v: profile(x, v)),
                            ("location", mhi, lambda v: profile(x, v)),
                            ("scale", blo, lambda v: scale_profile(x, v)),
                            ("scale", bhi, lambda v: scale_profile(x, v)),
                            ("return level", zlo, lambda v: profile(x, v, yN)),
                            ("return level", zhi, lambda v: profile(x, v, yN))]:
        check(f"{tag} {name} interval end {end:.6g}: ln L drop", ll - prof(end), THRESHOLD, 1e-4)
    cases += 1

if failures:
    print("\n".join(failures))
    sys.exit(1)
print(f"ok: {cases} samples agree with SciPy")
