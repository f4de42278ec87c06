r"""Joint friction in the Pinocchio plant: an implicit (Moreau) friction step around RK4.

The plant's joints obey M q̈ = τ − C q̇ − G − Jᵀ F̄ − B q̇ − f, with B = diag(b) the viscous
friction and f the dry friction, set-valued: f_j = F_c,j sign(q̇_j) while joint j slides,
any f_j in [−F_s,j, F_s,j] while it sticks.

**The step.** Over one plant step h the other forces give the free acceleration
a_free = M⁻¹(τ − C q̇ − G − Jᵀ F̄) (ABA without friction), and the friction is the one at the
velocity *at the end of the step* (implicit in f and in B q̇: Moreau's sweeping process at
the velocity level, as in Stewart–Trinkle time stepping):

    (M + hB) v⁺ = M (v + h a_free) − h f,     f_j ∈ F_j ∂|v⁺_j|,     (1)

F_j = F_s,j if joint j is at rest at the start of the step (v_j = 0) and F_c,j if it
slides. (1) says: f_j = F_j sign(v⁺_j) if the joint still moves at the end of the step,
|f_j| ≤ F_j if it stops there. It is the optimality condition of the strictly convex
problem min ½ (v⁺ − v_free)ᵀ (M + hB) (v⁺ − v_free) + h Σ F_j |v⁺_j| (maximal
dissipation), whose dual is the box-constrained quadratic programme (QP)

    min_f ½ fᵀ A f − fᵀ v_free,  |f_j| ≤ F_j,  A = h (M + hB)⁻¹ > 0,
    v_free = (M + hB)⁻¹ M (v + h a_free),                                           (2)

with one solution: v⁺ = v_free − A f is the multiplier (v⁺_j ≥ 0 where f_j = F_j, ≤ 0 where
f_j = −F_j, 0 in between). :func:`dry_friction_torque` solves (2) exactly by a primal-dual
active-set method (Hintermüller, Ito, Kunisch 2003) with c_j = A_jj: joint j is put at its
upper bound when v⁺_j + A_jj f_j, the velocity it would have without its own friction,
exceeds A_jj F_j, the most its friction can take off in one step (for f = 0 this is
Karnopp's per-joint stick test); the others stick and their f solves A_SS f_S = v_free,S −
A_S,¬S f_¬S (one Cholesky). It stops when the sets repeat, in one to three passes on the
arms here; projected Gauss–Seidel takes over if it has not after 4n + 4 passes. With
N = M⁻¹ and D = diag(√(h b)), (M + hB)⁻¹ = N − N D S⁻¹ D N and (M + hB)⁻¹ M = I − N D S⁻¹ D,
S = I + D N D symmetric positive definite (Woodbury): one Cholesky, no inverse of M.

**With RK4.** The friction torque f + B v⁺ is held over the step like τ
(:meth:`PinocchioPlant.step`): while a joint slides F_c sign(q̇) is constant, so RK4 keeps its
order for the dry friction; the viscous torque B v⁺ is first-order (linearly implicit
Euler), which keeps the step stable for any b: the xArm 7's URDF declares 2 N·m·s/rad on a
wrist of 1.4·10⁻⁴ kg·m², h b/m = 7.3 at 0.5 ms, where explicit RK4 (stable below 2.78)
diverges. ABA is affine in τ, so the integrator's first stage is a_free − M⁻¹(f + B v⁺), no
second ABA. A stuck joint ends the RK4 step with q̇ = O(h²), not 0 (the torque it needs
changes as the others move within the step); :func:`hold_stuck_joints` applies the impulse
the stick constraint would, p = ((M⁻¹)_SS)⁻¹ v_S and v ← v − M⁻¹_:,S p, which sets v_S = 0
exactly and moves the sliding joints consistently. The next step then finds those joints at
rest (v_j = 0, no velocity threshold) and gives them F_s: breakaway at F_s, sliding at F_c,
sticking again when a sliding joint's velocity would cross zero within a step and F_c
suffices to hold it.

**Why not a smooth law.** A regularised Coulomb law F_c tanh(q̇/v_s) creeps at stick
(q̇ ≈ v_s artanh(τ/F_c) under a torque τ < F_c) and is stiff: its slope F_c/v_s on a joint
of inertia m adds a rate F_c/(v_s m), and explicit RK4 needs h · rate < 2.78. On a
0.1 kg·m² joint with F_c = 1 N·m at h = 0.2 ms that is v_s ≥ 0.72 mrad/s, and pushed at
95 % of F_c the joint creeps at 1.3 mrad/s instead of sticking
(``examples/joint_friction_two_link.py``). LuGre's bristles are a stiff spring with the
same limit. The implicit step has no stiffness and no creep: a joint pushed below its
breakaway torque does not move (``tests/test_joint_friction_step.py``: |Δq| < 10⁻¹² rad
over 1 s at 0.99 F_s), one pushed above it accelerates at (τ − F_c)/I from the first step.
The price is first-order accuracy at the instants a joint sticks or breaks away (the
transition is located within one step) and in the viscous torque.
"""

from __future__ import annotations

import math

import numpy as np

from afsmc_pin.compiled import kernel

#: Columns of the float work array of :func:`friction_step_torque`, (n, 4n + WORK_COLUMNS):
#: A (n), the solver's Cholesky factor (n) and v⁺, right-hand side, new sets (3), S and
#: S⁻¹ D N (n each), then v_free, F, D, S⁻¹ D u (4).
WORK_COLUMNS = 7
#: Sweeps of projected Gauss–Seidel if the active-set passes have not settled.
GAUSS_SEIDEL_SWEEPS = 500


def friction_work(n: int) -> tuple[np.ndarray, np.ndarray]:
    """The float and index scratch of the friction kernels for n joints."""
    return np.zeros((n, 4 * n + WORK_COLUMNS)), np.zeros(n, dtype=np.int64)


@kernel(inline=True)
def _solve_on_subset(A, indices, count, rhs, factor, out):
    """out[S] = (A[S, S])⁻¹ rhs[S] by Cholesky, S = indices[:count] (A symmetric > 0).

    ``factor`` (≥ count, ≥ count) is scratch; ``out`` and ``rhs`` are distinct arrays.
    """
    for a in range(count):
        for b in range(a + 1):
            total = A[indices[a], indices[b]]
            for p in range(b):
                total -= factor[a, p] * factor[b, p]
            if a == b:
                factor[a, a] = math.sqrt(total)
            else:
                factor[a, b] = total / factor[b, b]
    for a in range(count):  # L y = rhs
        total = rhs[indices[a]]
        for p in range(a):
            total -= factor[a, p] * out[indices[p]]
        out[indices[a]] = total / factor[a, a]
    for a in range(count - 1, -1, -1):  # Lᵀ x = y
        total = out[indices[a]]
        for p in range(a + 1, count):
            total -= factor[p, a] * out[indices[p]]
        out[indices[a]] = total / factor[a, a]


@kernel(inline=True)
def _solve_free_set(A, v_free, bound, state, torque, factor, rhs, indices):
    """f_j = state_j F_j where state_j = ±1; A_SS f_S = v_free,S − A_S,¬S f_¬S on state 0."""
    n = v_free.size
    count = 0
    for j in range(n):
        if state[j] != 0.0:
            torque[j] = state[j] * bound[j]
        else:
            indices[count] = j
            count += 1
    for a in range(count):
        i = indices[a]
        total = v_free[i]
        for k in range(n):
            if state[k] != 0.0:
                total -= A[i, k] * torque[k]
        rhs[i] = total
    _solve_on_subset(A, indices, count, rhs, factor, torque)


@kernel(inline=True)
def _end_velocity(A, v_free, torque, out):
    """v⁺ = v_free − A f."""
    n = v_free.size
    for j in range(n):
        total = v_free[j]
        for k in range(n):
            total -= A[j, k] * torque[k]
        out[j] = total


@kernel
def dry_friction_torque(A, v_free, bound, torque, state, work, indices):
    """Solve the box QP (2) of the module docstring: f into ``torque``, the sets into ``state``.

    Parameters
    ----------
    A : h M⁻¹ [rad/(s·N·m)], (n, n), symmetric positive definite.
    v_free : v + h a_free [rad/s], (n,).
    bound : F_j ≥ 0 [N·m], (n,) (F_s at rest, F_c sliding).
    torque : f [N·m], (n,), written.
    state : +1 / −1 where f_j = ±F_j (the joint slides at the end of the step), 0 where it
        sticks (v⁺_j = 0), (n,), written; a joint without friction (F_j = 0) is +1, f_j = 0.
    work : float scratch, (n, ≥ n + 3): a Cholesky factor, v⁺, a right-hand side, new sets.
    indices : int64 scratch, (n,).

    Returns
    -------
    The active-set passes it took (more than 4n + 4: Gauss–Seidel finished it).
    """
    n = v_free.size
    factor, velocity, rhs, new_state = work[:, 0:n], work[:, n], work[:, n + 1], work[:, n + 2]
    for j in range(n):
        torque[j] = 0.0
        velocity[j] = v_free[j]  # v⁺ at f = 0
        state[j] = 2.0  # no set yet
    limit = 4 * n + 4
    for passes in range(1, limit + 1):
        changed = False
        for j in range(n):
            if bound[j] <= 0.0:
                new_state[j] = 1.0
            else:
                own = velocity[j] + A[j, j] * torque[j]  # v⁺_j without joint j's own friction
                reach = A[j, j] * bound[j]  # what F_j takes off in one step
                new_state[j] = 1.0 if own > reach else (-1.0 if own < -reach else 0.0)
            if new_state[j] != state[j]:
                changed = True
            state[j] = new_state[j]
        if not changed:
            return passes
        _solve_free_set(A, v_free, bound, state, torque, factor, rhs, indices)
        _end_velocity(A, v_free, torque, velocity)
    # Projected Gauss–Seidel from the last iterate, then the exact solve on its sets.
    for _ in range(GAUSS_SEIDEL_SWEEPS):
        for j in range(n):
            total = v_free[j]
            for k in range(n):
                total -= A[j, k] * torque[k]
            torque[j] = min(max(torque[j] + total / A[j, j], -bound[j]), bound[j])
    for j in range(n):
        if bound[j] <= 0.0 or torque[j] >= bound[j]:
            state[j] = 1.0
        elif torque[j] <= -bound[j]:
            state[j] = -1.0
        else:
            state[j] = 0.0
    _solve_free_set(A, v_free, bound, state, torque, factor, rhs, indices)
    for j in range(n):
        torque[j] = min(max(torque[j], -bound[j]), bound[j])
    return limit + GAUSS_SEIDEL_SWEEPS


@kernel
def friction_step_torque(
    M_inv, v, a_free, h, coulomb, static, viscous, friction, held, state, work, indices
):
    """The joint friction of one plant step (module docstring, (1)-(2)).

    F_j = F_s,j where v_j = 0 (at rest), F_c,j elsewhere.

    Parameters
    ----------
    M_inv : N = M⁻¹ at the step's start [1/(kg·m²)], (n, n), symmetric.
    v : q̇ at the step's start [rad/s], (n,).
    a_free : q̈ without joint friction [rad/s²], (n,); overwritten with the first stage's
        q̈ with it, a_free − M⁻¹ (f + B v⁺).
    h : plant step [s].
    coulomb, static, viscous : F_c, F_s [N·m], b [N·m·s/rad], (n,).
    friction : the dry friction f [N·m], (n,), written.
    held : f + B v⁺ [N·m], the friction torque held over the step, (n,), written.
    state : as in :func:`dry_friction_torque`, written.
    work, indices : :func:`friction_work` (n).

    Returns
    -------
    The active-set passes (:func:`dry_friction_torque`).
    """
    n = v.size
    A, solver_work = work[:, 0:n], work[:, n : 2 * n + 3]
    S, X = work[:, 2 * n + 3 : 3 * n + 3], work[:, 3 * n + 3 : 4 * n + 3]
    v_free, bound = work[:, 4 * n + 3], work[:, 4 * n + 4]
    d, z = work[:, 4 * n + 5], work[:, 4 * n + 6]
    factor, rhs = solver_work[:, 0:n], solver_work[:, n + 1]
    damped = False
    for i in range(n):
        v_free[i] = v[i] + h * a_free[i]  # u
        bound[i] = static[i] if v[i] == 0.0 else coulomb[i]
        d[i] = math.sqrt(h * viscous[i])
        if viscous[i] > 0.0:
            damped = True
    for i in range(n):
        for j in range(n):
            A[i, j] = h * M_inv[i, j]
    if damped:  # (M + hB)⁻¹ = N − N D S⁻¹ D N, (M + hB)⁻¹ M u = u − N D S⁻¹ D u
        for i in range(n):
            indices[i] = i
            for j in range(n):
                S[i, j] = d[i] * M_inv[i, j] * d[j] + (1.0 if i == j else 0.0)
        for j in range(n):  # X = S⁻¹ D N, column by column
            for i in range(n):
                rhs[i] = d[i] * M_inv[i, j]
            _solve_on_subset(S, indices, n, rhs, factor, X[:, j])
        for i in range(n):
            rhs[i] = d[i] * v_free[i]
        _solve_on_subset(S, indices, n, rhs, factor, z)
        for i in range(n):
            total = 0.0
            for k in range(n):
                total += M_inv[i, k] * d[k] * z[k]
            rhs[i] = total
            for j in range(n):
                correction = 0.0
                for k in range(n):
                    correction += M_inv[i, k] * d[k] * X[k, j]
                A[i, j] -= h * correction
        for i in range(n):
            v_free[i] -= rhs[i]
    passes = dry_friction_torque(A, v_free, bound, friction, state, solver_work, indices)
    for i in range(n):  # held = f + B v⁺, v⁺ = v_free − A f
        total = v_free[i]
        for j in range(n):
            total -= A[i, j] * friction[j]
        held[i] = friction[i] + viscous[i] * total
    for i in range(n):
        total = 0.0
        for j in range(n):
            total += M_inv[i, j] * held[j]
        a_free[i] -= total
    return passes


@kernel
def hold_stuck_joints(M_inv, state, v_next, work, indices):
    """Set the stuck joints' (state 0) velocities to 0 by the stick constraint's impulse.

    p = ((M⁻¹)_SS)⁻¹ v_S, v ← v − M⁻¹_:,S p; then v_S = 0 exactly (module docstring). The
    work array's first 2n + 1 columns are used.

    Parameters
    ----------
    M_inv : M⁻¹ [1/(kg·m²)], (n, n).
    state : the sets of :func:`dry_friction_torque`, (n,).
    v_next : the step's q̇ [rad/s], (n,), changed in place.
    work, indices : :func:`friction_work` (n).
    """
    n = v_next.size
    factor, impulse = work[:, n : 2 * n], work[:, 2 * n]
    count = 0
    for j in range(n):
        if state[j] == 0.0:
            indices[count] = j
            count += 1
    if count == 0:
        return
    _solve_on_subset(M_inv, indices, count, v_next, factor, impulse)
    for i in range(n):
        total = 0.0
        for a in range(count):
            total += M_inv[i, indices[a]] * impulse[indices[a]]
        v_next[i] -= total
    for a in range(count):
        v_next[indices[a]] = 0.0
