"""The counting programme's linear algebra (`dexgroup.actuation.programme._meet`): a state kept by its
complement meets an option exactly as the sum of their projectors would, also where an
eigenvalue sits next to the tolerance."""

from __future__ import annotations

import signal
import sys
from pathlib import Path

import numpy as np
import pytest

from dexgroup.actuation.programme import EIG_TOL, GRAY, _eigh2, _meet, _paths
from dexgroup.actuation.schemes import survey


def _pairs(seed: int, d: int, C: int = 12, m: int = 40):
    """m random states of complement dimension d and C random options of rank 1 to 3 whose
    excluded twists lean on each state's complement by a tiny amount (their quadratic forms
    spread over 1e-14 … 1e-10, across EIG_TOL and the window up to GRAY), or not at all."""
    rng = np.random.default_rng(seed)
    N = np.array([np.linalg.qr(rng.normal(size=(6, 6)))[0][:, :d] for _ in range(m)])
    base = N[0]
    OP, OR = [], []
    for c in range(C):
        r = int(rng.integers(1, 4))
        U = rng.normal(size=(6, r))
        lean = 10 ** rng.uniform(-7, -5) if c % 3 else 0.0  # ~ the square root of the forms
        U = U - (1 - lean) * base @ (base.T @ U) if c % 4 else U  # some options are generic
        Q = np.linalg.qr(U)[0]
        OP.append(Q @ Q.T)
        OR.append(r)
    N[1:] = base + 1e-9 * rng.normal(size=(m - 1, 6, d))  # states close to the first one
    N = np.array([np.linalg.qr(x)[0] for x in N])
    return N, np.array(OP), np.array(OR)


def _by_the_sum(N, OP):
    """For every pair: the eigen-decomposition of P + OP, P = I − N Nᵀ."""
    P = np.eye(6) - N @ N.transpose(0, 2, 1)
    M = P[:, None] + OP[None]
    return np.linalg.eigh(M.reshape(-1, 6, 6))


@pytest.mark.parametrize("d", [1, 2, 3, 4])
@pytest.mark.parametrize("seed", range(6))
def test_meet_counts_what_the_sum_of_projectors_leaves(d, seed):
    N, OP, OR = _pairs(seed, d)
    lam_M, _ = _by_the_sum(N, OP)
    expect = (lam_M <= EIG_TOL).sum(axis=1)
    after, new, basis = _meet(N, OP, OR, last=False)
    assert after.shape == (len(N), len(OP))  # state by option
    after = after.reshape(-1)
    assert np.array_equal(after, expect)
    last, _, _ = _meet(N, OP, OR, last=True)
    assert np.array_equal(last.reshape(-1) == 0, expect == 0)  # at the last finger: rigid or not
    assert np.array_equal(new, np.sort(new))
    # a new state's complement: as many orthonormal twists as the sum has eigenvalues
    # ≤ EIG_TOL, on which the sum's form stays ≤ EIG_TOL
    P = np.eye(6) - N @ N.transpose(0, 2, 1)
    for j, p in enumerate(new):
        e = after[p]
        B = basis[j][:, :e]
        M = P[p // len(OP)] + OP[p % len(OP)]
        assert np.allclose(B.T @ B, np.eye(e), atol=1e-12)
        assert np.linalg.eigvalsh(B.T @ M @ B).max() <= EIG_TOL + 1e-15
    # and every pair not listed keeps its state or becomes rigid
    rest = np.setdiff1d(np.arange(len(after)), new)
    assert np.all((after[rest] == d) | (after[rest] == 0))


def test_the_pairs_exercise_the_window_next_to_the_tolerance():
    """The cases above are not all far from EIG_TOL: some forms fall in (EIG_TOL, GRAY],
    where the complement's test alone could differ from the sum's."""
    hits = 0
    for seed in range(6):
        N, OP, _ = _pairs(seed, 1)
        G = np.einsum("mi,cij,mj->mc", N[:, :, 0], OP, N[:, :, 0])
        hits += int(((G > EIG_TOL) & (G <= GRAY)).sum())
    assert hits > 0


def test_eigh2_is_numpys_eigh():
    rng = np.random.default_rng(3)
    A = rng.normal(size=(500, 2, 2))
    u = rng.normal(size=(500, 2))
    cases = np.concatenate([A @ A.transpose(0, 2, 1), u[:, :, None] * u[:, None, :],  # full rank, rank 1
                            np.zeros((1, 2, 2)), np.eye(2)[None], np.diag([1e-13, 1.0])[None]])
    lam, V = _eigh2(cases)
    lam_np, _ = np.linalg.eigh(cases)
    assert np.allclose(lam, lam_np, atol=1e-14, rtol=1e-12)
    assert np.allclose(cases @ V, V * lam[:, None, :], atol=1e-13)
    assert np.allclose(V.transpose(0, 2, 1) @ V, np.eye(2), atol=1e-14)


# -- progress and Ctrl-C while counting ------------------------------------------------

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
from hands import scheme_hand  # noqa: E402  (the hands of the scale benchmark)


def _hand(n: int):
    import dexgroup

    h = dexgroup.loads(scheme_hand(n))
    return h, dexgroup.mobility(h).M


def test_counting_moves_the_progress_and_counts_the_rigid_schemes_as_it_goes():
    """The bar moves while counting, batch by batch, by the schemes known rigid so far
    (each with all its completions by the later fingers); the last such figure is the
    rigid count got the other way, all schemes less those still mobile at the end."""
    h, k = _hand(6)
    seen = []
    s = survey(h, k, progress=lambda done, total: seen.append((done, total)))
    counting = [d for d, _ in seen if d <= s.rigid]
    assert len({d for d in counting if 0 < d < s.rigid}) > 5  # it moves before the end of the count
    assert counting[-1] == s.rigid
    assert [d for d, _ in seen] == sorted(d for d, _ in seen) and seen[-1] == (s.total, s.total)


def test_an_interrupt_while_counting_keeps_the_schemes_known_rigid():
    h, k = _hand(6)
    full = survey(h, k)
    calls = []

    def stop(done, total):  # Ctrl-C at the second batch that finds rigid schemes
        calls.append(done)
        if len(set(calls) - {0}) == 2:
            raise KeyboardInterrupt

    s = survey(h, k, progress=stop)
    assert not s.complete and not s.classes
    assert s.rigid == calls[-1] and 0 < s.rigid < full.rigid


@pytest.mark.parametrize("n, line", [(n, line) for n in (7, 8, 9) for line in (1, 3000)])
def test_ctrl_c_at_any_moment_of_the_count_exits_130_with_a_partial_summary(n, line, tmp_path, monkeypatch,
                                                                             capsys):
    """A real SIGINT (what Ctrl-C sends) lands inside the counting programme of hands of 7 to
    9 fingers, at its first line or deep inside it (the 3,000th line it runs: a third of the
    count of 7 fingers, a sixth of 9's): the CLI prints the partial summary, says so on stderr
    and exits 130, without a traceback.

    The moment is counted in the programme's own lines (a trace function), not in seconds:
    a timer thread 20 ms into the count often fired before the count began on a loaded
    machine, while the main thread still waited to run again after starting the timer."""
    from dexgroup import cli
    from dexgroup.actuation import schemes

    path = tmp_path / "hand.hand"
    path.write_text(scheme_hand(n))
    real, ran, landed = schemes._programme, [0], []

    def local(frame, event, arg):
        if event == "line":
            ran[0] += 1
            if ran[0] == line:
                signal.raise_signal(signal.SIGINT)  # handled at the next instruction, as Ctrl-C is
        return local

    def trace(frame, event, arg):  # the lines of the programme's module, not numpy's
        return local if frame.f_globals is real.__globals__ else None

    def programme(*a, **kw):
        tracing = sys.gettrace()
        sys.settrace(trace)
        try:
            return real(*a, **kw)
        except KeyboardInterrupt:
            landed.append(ran[0])
            raise
        finally:
            sys.settrace(tracing)

    monkeypatch.setattr(schemes, "_programme", programme)
    # Python's own Ctrl-C handler, whatever the process inherited: a command started in the
    # background by a script ignores SIGINT, and then Python installs none.
    handler = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        cli.main(["schemes", str(path)])
        code = 0
    except SystemExit as exc:
        code = exc.code
    finally:
        signal.signal(signal.SIGINT, handler)
    out, err = capsys.readouterr()
    assert landed == [line], f"the count ran {ran[0]} lines, no interrupt inside it"
    assert code == 130 and "INTERRUPTED" in out and "interrupted" in err and "Traceback" not in err + out


@pytest.mark.slow
def test_the_rigid_schemes_are_the_same_whether_or_not_they_are_read_back():
    """With `controlling_classes` (what --minimal lists) the rigid schemes are kept as one
    state instead of dropped: the programme must find the same ones, for every K. (It once
    lost those that reached the rigid state before the thumb and met its option that
    excludes nothing, and derived them instead: at K = 7 on 5F-21axes, --minimal showed its
    4 controlling schemes as unreduced intersections, not rigid at first order.)"""
    from support import catalog_hand

    from dexgroup.actuation.programme import _order, _programme
    from dexgroup.actuation.schemes import actuable_axes

    h = catalog_hand("5F-21axes")
    order = _order(h)
    for k in range(len(actuable_axes(h)) + 1):
        dropped = _programme(h, k, order)[2]
        layers, _, kept, state = _programme(h, k, order, keep_rigid=True)
        assert kept == dropped and layers[-1].counts[state, k] == kept


def _mobile_paths(layers, options, size, skip=None):
    last = layers[-1]
    return sorted(p for s in np.flatnonzero(last.counts[:, size] > 0) if s != skip
                  for p in _paths(layers, options, int(s), size, len(layers) - 1))


@pytest.mark.parametrize("n", [6, pytest.param(7, marks=pytest.mark.slow)])
def test_dropping_the_hopeless_states_of_rank_5_changes_no_class(n):
    """Without `keep_rigid` the programme drops at once each state of rank 5 that every
    completion makes rigid (`_hopeful`); with it nothing is dropped. Both must read back
    the same mobile paths, the programme's classes, and count the same rigid schemes."""
    from dexgroup.actuation.programme import _order, _programme

    h, k = _hand(n)
    order = _order(h)
    layers, options, rigid, _ = _programme(h, k, order)
    full, options_, kept, state = _programme(h, k, order, keep_rigid=True)
    assert rigid == kept
    assert sum(len(x.counts) for x in layers) < sum(len(x.counts) for x in full) / 2  # it does drop
    assert _mobile_paths(layers, options, k) == _mobile_paths(full, options_, k, skip=state)


def test_progress_adds_each_class_once(monkeypatch):
    """The progress of the derivations is a running sum: summing every class so far at each
    class made `schemes --size all` quadratic in the classes (4,816 at K = 6 on 5F-21axes
    took 7 s for that alone, 28,313 at K = 9 minutes)."""
    from support import catalog_hand

    from dexgroup.actuation.schemes import Survey

    looked = []
    real = Survey.derived
    monkeypatch.setattr(Survey, "derived", property(lambda self: looked.append(1) or real.fget(self)))
    seen = []
    s = survey(catalog_hand("3F-2UR1RR"), 3, progress=lambda done, total: seen.append(done))
    assert len(s.classes) > 10 and not looked
    assert seen[-1] == s.rigid + sum(c.count for c in s.classes) == s.total
