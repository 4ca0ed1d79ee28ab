"""Statistics, fits and C(r) from Python against answers computed here with numpy: exact moments of a
two-point sample, numpy's histogram, a noise-free creep curve, a running sum, and a brute-force pair sum."""
import itertools

import numpy as np
import pytest

import creepkit


def test_non_gaussian_of_a_two_point_sample_and_the_mask():
    x = np.array([-1.0, 1.0] * 50 + [np.nan, 1e9])
    valid = np.array([1] * 100 + [0, 0])
    assert creepkit.non_gaussian(x, valid) == pytest.approx(-2.0 / 3.0, abs=1e-15)
    with pytest.raises(ValueError):
        creepkit.non_gaussian(np.ones(10))


def test_density_histogram_and_gaussian_fit():
    rng = np.random.default_rng(5)
    x = rng.normal(0.3, 2.0, 200000)
    h = creepkit.density_histogram(x, 60)
    m, s = x.mean(), x.std(ddof=1)
    assert h.mean == pytest.approx(m, rel=1e-12) and h.std == pytest.approx(s, rel=1e-12)
    assert np.allclose(h.edges, np.linspace(m - 5 * s, m + 5 * s, 61), rtol=0, atol=1e-12)
    counts, _ = np.histogram(x, bins=h.edges)
    assert np.array_equal(h.count, counts)
    assert np.allclose(h.density, counts / (len(x) * (h.edges[1] - h.edges[0])), rtol=1e-14)
    g = creepkit.gaussian_fit(h)
    assert g.converged
    assert g.mu == pytest.approx(0.3, abs=0.02) and g.w == pytest.approx(2.0, rel=0.01)
    assert np.allclose(g.density(np.array([g.mu])), 1 / (np.sqrt(2 * np.pi) * g.w), rtol=1e-14)


def test_creep_law_fit_recovers_a_noise_free_curve():
    p = dict(gamma0=2e-5, tau1=30.0, gamma1=4e-6, tau2=200.0)
    t = np.logspace(-1, 4, 60)
    gamma = p["gamma0"] * (1 - np.exp(-t / p["tau1"])) + p["gamma1"] * np.log(t / p["tau2"] + 1)
    fit = creepkit.creep_law_fit(t, gamma)
    assert fit["converged"] and fit["n"] == 60
    for k, v in p.items():
        assert fit["params"][k] == pytest.approx(v, rel=1e-5), k
    assert fit["r2"] == pytest.approx(1.0, abs=1e-10)
    assert set(fit["std_error"]) == set(p)


def test_cumulative_nonaffine_is_the_running_sum_on_uniform_times():
    d2 = np.array([0.5, 0.25, 1.0, 2.0])
    assert np.array_equal(creepkit.cumulative_nonaffine(np.arange(5.0) * 0.5, d2), [0.0, 0.5, 0.75, 1.75, 3.75])
    with pytest.raises(ValueError, match="uniform"):
        creepkit.cumulative_nonaffine(np.array([0.0, 1.0, 2.0, 4.0, 5.0]), d2)


def brute_force_correlation(h, r, v, width, nbins):
    num, cnt = np.zeros(nbins), np.zeros(nbins)
    mean, var = v.mean(), v.var()
    hinv = np.linalg.inv(h)
    for i, j in itertools.permutations(range(len(r)), 2):
        ds = hinv @ (r[j] - r[i])
        d = np.linalg.norm(h @ (ds - np.round(ds)))
        k = int(d // width)
        if k < nbins:
            num[k] += v[i] * v[j]
            cnt[k] += 1
    with np.errstate(invalid="ignore"):
        return (num / cnt - mean ** 2) / var


def test_correlation_estimators():
    rng = np.random.default_rng(9)
    h = np.array([[6.0, 0.5, 0.0], [0.0, 6.5, 0.3], [0.0, 0.0, 7.0]])
    box = creepkit.Box.from_matrix(h)
    r = rng.uniform(0, 1, (150, 3)) @ h.T
    v = np.sin(r[:, 0]) + 0.3 * rng.normal(size=150)
    direct = creepkit.correlation(box, r, v, method="direct", bin_width=0.5)
    want = brute_force_correlation(h, r, v, 0.5, len(direct.r))
    assert np.allclose(direct.C, want, rtol=1e-10, atol=1e-12, equal_nan=True)
    assert direct.r_max == pytest.approx(box.min_width / 2, abs=0.5)
    hybrid = creepkit.correlation(box, r, v, bin_width=0.5, r_direct=2.0)
    near = hybrid.direct.astype(bool)
    assert near.sum() == 4 and np.allclose(hybrid.C[near], direct.C[near], rtol=1e-12, atol=1e-14)
    fft = creepkit.correlation(box, r, v, bin_width=0.5, method="fft")
    assert not fft.direct.any() and len(fft.C) == len(direct.C)
    valid = np.ones(150, np.uint8)
    valid[:10] = 0
    masked = creepkit.correlation(box, r, np.where(valid == 1, v, np.nan), valid=valid, method="direct", bin_width=0.5)
    assert masked.n_valid == 140
    keep = valid == 1
    want = brute_force_correlation(h, r[keep], v[keep], 0.5, len(masked.r))
    assert np.allclose(masked.C, want, rtol=1e-10, atol=1e-12, equal_nan=True)
