"""The independent computation the model-import tests compare with: MuJoCo's own forward
kinematics and Jacobians of a model file (not dexgroup's reading of it), and the dimension of
the object's motions, at a posture, by linear algebra.

At a posture q, finger i moves its contact point's frame by the twists of its joints (MuJoCo's
`mj_jac` at the contact point: angular rows, then the linear velocity of that point); a point
contact with friction adds the three rotations about the contact point. The object's twist t
(expressed at the world origin) must be every finger's: t = Jᵢ q̇ᵢ + Rᵢ ρᵢ. Joint rates obey the
model's linear couplings (q̇ = C ψ) and held actuators (a · q̇ = 0); the object's motions are
the projection onto t of that linear system's solutions, and its dimension their rank.
"""

from __future__ import annotations

import numpy as np


def load(text: str):
    import mujoco

    spec = mujoco.MjSpec.from_string(text)
    spec.compiler.boundmass, spec.compiler.boundinertia = 1e-6, 1e-9  # bodies without geoms: no mass
    return mujoco, spec.compile()


def random_posture(m, rng, names: list[str]) -> dict[str, float]:
    import mujoco

    q = {}
    for n in names:
        j = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, n)
        lo, hi = m.jnt_range[j] if m.jnt_limited[j] else (-np.pi, np.pi)
        q[n] = float(rng.uniform(lo, hi))
    return q


def object_dim(text: str, tips: dict[str, np.ndarray], q: dict[str, float], couplings=(), held=()) -> int:
    """The dimension of the object's twists at posture q. `tips`: tip body -> contact point in
    its frame; `couplings`: (follower, [(ratio, leader)]) as θ_f = Σ r θ_l; `held`: each a
    dict joint -> coefficient of one held combination (a locked joint is {joint: 1})."""
    mujoco, m = load(text)
    d = mujoco.MjData(m)
    for n, v in q.items():
        d.qpos[m.jnt_qposadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, n)]] = v
    mujoco.mj_forward(m, d)
    names = [mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, j) for j in range(m.njnt)]
    dof = {n: m.jnt_dofadr[j] for j, n in enumerate(names)}
    # q̇ = C ψ: followers by their leaders; held combinations: rows of conditions on ψ
    free = [n for n in names if n not in {f for f, _ in couplings}]
    C = np.zeros((m.nv, len(free)))
    for k, n in enumerate(free):
        C[dof[n], k] = 1.0
    for f, terms in couplings:
        for r, leader in terms:
            C[dof[f]] += r * C[dof[leader]]
    blocks = []  # per finger: t - J C ψ - R ρ = 0, as rows over (t, ψ, ρ_1, …, ρ_n)
    nρ = 3 * len(tips)
    for i, (body, local) in enumerate(tips.items()):
        b = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, body)
        c = d.xpos[b] + d.xmat[b].reshape(3, 3) @ local
        jp, jr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
        mujoco.mj_jac(m, d, jp, jr, c, b)
        # the twist at the world origin: angular ω, linear v_O = v_c - ω × c
        J = np.vstack([jr, jp - np.cross(jr.T, c).T]) @ C
        R = np.vstack([np.eye(3), -np.array([np.cross(e, c) for e in np.eye(3)]).T])
        row = np.zeros((6, 6 + len(free) + nρ))
        row[:, :6] = np.eye(6)
        row[:, 6:6 + len(free)] = -J
        row[:, 6 + len(free) + 3 * i: 9 + len(free) + 3 * i] = -R
        blocks.append(row)
    for h in held:
        a = np.zeros(m.nv)
        for n, coef in h.items():
            a[dof[n]] = coef
        row = np.zeros((1, 6 + len(free) + nρ))
        row[0, 6:6 + len(free)] = a @ C
        blocks.append(row)
    A = np.vstack(blocks)
    _, s, vt = np.linalg.svd(A)
    rank = int(np.sum(s > 1e-9 * s[0]))
    N = vt[rank:].T  # the solutions
    return int(np.linalg.matrix_rank(N[:6], tol=1e-8)) if N.size else 0


def generic_dim(text: str, tips, joints: list[str], samples: int = 5, seed: int = 0, **kw) -> int:
    """The dimension at random postures within the joint limits: the greatest (a posture that
    gives less is singular)."""
    _, m = load(text)
    rng = np.random.default_rng(seed)
    return max(object_dim(text, tips, random_posture(m, rng, joints), **kw) for _ in range(samples))
