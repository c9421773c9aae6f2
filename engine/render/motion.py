"""The object moved along one drawn screw, and the fingers following it: the report's sliders.

A drawn screw ξ is a twist of the object at the grasp. Where the certificate's local analysis
(higher order, at the drawn geometry) shows that the object's set near the grasp is a smooth
manifold whose tangent space is the twist space T (verdict `finite` or `finite-image`, of
dimension dim T), the slider follows that manifold, the finite branch: for each value s, a
configuration Θ of the closed chain with

    closure(Θ) = 0,   the locked axes at 0,   Tᵀ log g(Θ) = s Tᵀ ξ,

g(Θ) the object's displacement. The last equations are a chart of the manifold (its tangent
at the grasp is T, so Tᵀ log is a local diffeomorphism onto a neighbourhood of 0), so the
point is unique near the grasp; where ξ's one-parameter subgroup lies in the set (a factor of
a proved product), it is exp(sξ) itself. Θ is found by Gauss–Newton, continued from the grasp
outwards, least-norm steps (so the idle motions stay still); a value the chain cannot reach,
or reaches only by a jump, ends the slider's range there, and says so.

Elsewhere (a branch point, a cone, undecided) the tangent space does not say which twists
extend, and the slider moves the object alone by exp(sξ), marked "first order only".
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..certificate import lie
from ..certificate.verdicts import LocalVerdict

STEPS = 10  # frames on either side of the grasp
ROTATION_RANGE = 0.5  # radians, either way, for rotations and screws
TRANSLATION_RANGE = 0.8  # in drawn axis lengths (a quarter of the hand), for translations
TOL = 1e-10  # residual of a frame's equations
ITERATIONS = 25
HALVINGS = 8  # of a Gauss–Newton step that does not reduce the residual
SPLITS = 4  # halvings of a slider step the chain cannot take at once
JUMP = 8.0  # joints moving this many times faster per unit of s than at the first frame: a jump, not the branch


@dataclass
class Path:
    """The configurations along a screw: `values` (s, sorted) and, for a finite branch, Θ at each."""

    mode: str  # finite, first-order, or none (the twist is not the hand's)
    values: list[float]
    thetas: list[np.ndarray] | None  # None for first-order
    note: str
    unit: str  # rad, or "" for a length


def twist(motion: str, anchor, u, pitch) -> np.ndarray:
    """The unit twist of a drawn screw: rotation (|ω| = 1), screw, or translation (|v| = 1)."""
    if motion == "translation":
        return lie.translation_twist(np.asarray(u, float))
    if motion == "helical":
        return lie.screw_twist(np.asarray(anchor, float), np.asarray(u, float), float(pitch))
    return lie.rotation_twist(np.asarray(anchor, float), np.asarray(u, float))


def _ad(x: np.ndarray) -> np.ndarray:
    """ad_x for twists (ω, v): [x, y] = ad_x y."""
    A = np.zeros((6, 6))
    A[:3, :3] = A[3:, 3:] = lie.hat(x[:3])
    A[3:, :3] = lie.hat(x[3:])
    return A


def _dlog(x: np.ndarray) -> np.ndarray:
    """d log at g = exp(x), applied to a spatial velocity ġ g⁻¹: dexp⁻¹ = Σ Bₖ adₓᵏ / k!, to
    the third term (the Gauss–Newton steps only need a good direction; the residual is exact)."""
    A = _ad(x)
    return np.eye(6) - 0.5 * A + (A @ A) / 12.0


class Follower:
    """The closed chain of the drawn hand with some axes locked, and a chart of its object set."""

    def __init__(self, cc, locked_rows: np.ndarray, T: np.ndarray):
        self.cc, self.locked, self.T = cc, locked_rows, T
        P = cc.params if cc.params is not None else np.eye(sum(cc.sizes))
        self.P1 = P[: cc.offsets[1]]  # finger 1's angles from ψ

    def _equations(self, Theta: np.ndarray, target: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        cc = self.cc
        gs, Js = zip(*(lie.forward(c, t) for c, t in zip(cc.chains, cc.split(Theta))))  # one pass per finger
        x = lie.log(gs[0])  # the object's displacement, in the chart
        r = np.concatenate([cc._closure(list(gs)), self.locked @ Theta, self.T.T @ x - target])
        A = np.vstack([cc._matrix(list(Js)), self.locked, self.T.T @ _dlog(x) @ Js[0] @ self.P1])
        return r, A

    def solve(self, Theta: np.ndarray, target: np.ndarray) -> np.ndarray | None:
        """Damped Gauss–Newton from Θ: least-norm steps, halved until the residual decreases."""
        with np.errstate(all="ignore"):
            r, A = self._equations(Theta, target)
            for _ in range(ITERATIONS):
                size = np.linalg.norm(r)
                if not np.isfinite(size):
                    return None
                if size < TOL:
                    return Theta
                try:
                    step = np.linalg.lstsq(A, r, rcond=None)[0]
                except np.linalg.LinAlgError:
                    return None
                for _ in range(HALVINGS):
                    r2, A2 = self._equations(Theta - step, target)
                    if np.linalg.norm(r2) < size:
                        break
                    step = step / 2
                else:
                    return None
                Theta, r, A = Theta - step, r2, A2
        return Theta if np.linalg.norm(r) < TOL else None


def follow(follower: Follower, xi: np.ndarray, half: float) -> tuple[list[float], list[np.ndarray]]:
    """Θ(s) for s from −half to half, continued from the grasp both ways. Where the chain cannot
    follow that far (a fold: the fingers reach a singular configuration, or a jump), that
    side's frames are spread over the part it reaches, found to 1/2^SPLITS of a step (measured
    on the catalog and the real hands: there the fingers approach a singular configuration, the
    closure's least singular value going to 0). Returns
    the values (sorted, 0 among them) and their configurations."""
    c = follower.T.T @ xi
    zero = np.zeros(follower.cc.n)

    def march(targets):
        """Continue along the targets from the grasp; the frames reached, up to the first that is not."""
        out, prev, s_prev, rate = [], zero, 0.0, None
        for s in targets:
            Theta = follower.solve(prev, s * c)
            if Theta is None:
                break
            speed = np.linalg.norm(Theta - prev) / abs(s - s_prev)  # joint motion per unit of s
            rate = rate if rate is not None else max(speed, 1e-12)
            if speed > JUMP * rate:
                break
            out.append((s, Theta))
            prev, s_prev = Theta, s
        return out

    frames = {0.0: zero}
    for sign in (1, -1):
        grid = [sign * half * k / STEPS for k in range(1, STEPS + 1)]
        got = march(grid)
        if len(got) < STEPS:  # the chain stops short: find where, and spread the frames up to there
            edge, start = got[-1] if got else (0.0, zero)
            step = half / STEPS
            for _ in range(SPLITS):
                step /= 2
                Theta = follower.solve(start, (edge + sign * step) * c)
                if Theta is not None:
                    edge, start = edge + sign * step, Theta
            got = march([edge * k / STEPS for k in range(1, STEPS + 1)]) if edge else []
        frames.update(got)
    values = sorted(frames)
    return values, [frames[s] for s in values]


def screw_range(motion: str, L: float) -> tuple[float, str]:
    """How far a slider goes either way, and its unit."""
    if motion == "translation":
        return TRANSLATION_RANGE * L, ""
    return ROTATION_RANGE, "rad"


def finite_branch(local, tangent_dim: int) -> bool:
    """Does the local analysis show a smooth manifold near the grasp, tangent to all T?"""
    return local.verdict in (LocalVerdict.FINITE, LocalVerdict.FINITE_IMAGE) and local.dim == tangent_dim


def path(follower: Follower, local, xi: np.ndarray, motion: str, L: float, checked: bool | None) -> Path:
    """The slider's path along the screw ξ; its note says which kind it is, in a few words (what
    the local analysis found is said once for all the screws it covers: `Local.describe`)."""
    half, unit = screw_range(motion, L)
    T = follower.T
    if T.shape[1] == 0 or np.linalg.norm(xi - T @ (T.T @ xi)) > 1e-6 * np.linalg.norm(xi) or checked is False:
        return Path("none", [0.0], [np.zeros(follower.cc.n)], "not a motion of the object here: the certificate's "
                    "twists do not contain it", unit)
    if not finite_branch(local, T.shape[1]):
        values = [half * k / STEPS for k in range(-STEPS, STEPS + 1)]
        return Path("first-order", values, None, "first order only: the object alone moves along the twist; "
                    "the local analysis gives no finite branch here", unit)
    reached, thetas = follow(follower, xi, half)
    note = "along the finite branch, the fingers following"
    if reached[0] > -half or reached[-1] < half:
        note += f"; from s = {reached[0]:.2g} to {reached[-1]:.2g}, and no farther (the closed chain cannot follow)"
    return Path("finite", reached, thetas, note, unit)
