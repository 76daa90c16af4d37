"""The condensed solver path: exact elimination of two-stage isolators' intermediate masses.

An intermediate mass touches only its two neighbours, so its six equations
are solved per frequency and eliminated exactly (a Schur complement), and
the remaining bodies are solved densely; identical mounts between the same
bodies are eliminated once per mount type.  Used by
:func:`vibiso.engine.solvers.solve` (``method="condensed"``); exact with
frequency tables.
"""

from __future__ import annotations

from collections import defaultdict
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from ..model.units import angular
from .elements import (
    MountTypes,
    element_dynamic_stiffness,
    element_map,
    element_maps,
    mount_types,
    type_stiffness,
)

if TYPE_CHECKING:
    from ..model.system import System
    from .assembly import Maps

__all__ = ["CHUNK_ENTRIES", "condensable", "two_stage_plan", "mount_groups", "solve_condensed",
           "outer_positions",
           "observe_outputs", "loads_at"]

#: Complex entries per chunk of batched matrices.
CHUNK_ENTRIES = 4_000_000


def observe_outputs(observe, q):
    """``(nfreq, nout, nloads)`` = ``observe @ q[f]`` for every frequency (sparse or dense).

    A real map is applied to the float view of ``q`` (real and imaginary parts
    interleaved): one real product instead of a complex one.
    """
    nf, ndof, nl = q.shape
    flat = np.ascontiguousarray(q.transpose(1, 0, 2)).reshape(ndof, nf * nl)
    if observe.dtype.kind == "f":
        product = np.ascontiguousarray(observe @ flat.view(float)).view(complex)
    else:
        product = np.asarray(observe @ flat)
    return product.reshape(-1, nf, nl).transpose(1, 0, 2)


def loads_at(loads, part, nf):
    """``(nf, ndof, nloads)`` the loads of one frequency chunk (a view for constant loads)."""
    if loads.ndim == 3:
        return loads[part]
    return np.broadcast_to(loads, (nf, *loads.shape))


def condensable(system: System) -> bool:
    """Every intermediate mass touches only ordinary bodies and the ground."""
    intermediate = {b.name for b in system.bodies if b.intermediate_of is not None}
    for iso in system.isolators:
        if iso.body_a in intermediate and iso.body_b in intermediate:
            return False
        if iso.body_a in intermediate and iso.body_b == iso.body_a:
            return False
    return True


def _element_blocks(system: System, omega: NDArray[np.float64], maps: Maps):
    """Per pair of bodies, the (nfreq, 6, 6) blocks of the dynamic stiffness."""
    blocks: dict[tuple[int, int], NDArray[np.complex128]] = defaultdict(
        lambda: np.zeros((len(omega), 6, 6), dtype=complex))
    for n, body in enumerate(system.bodies):
        blocks[n, n] -= omega[:, None, None] ** 2 * body.mass_matrix
    for n, iso in enumerate(system.isolators):
        emap = element_map(system, n, maps=maps)
        stiffness = element_dynamic_stiffness(iso, omega)
        block = np.einsum("ai,fab,bj->fij", emap.local, stiffness, emap.local)
        bodies = [d // 6 for d in emap.dofs[::6]]
        for r, body_r in enumerate(bodies):
            for c, body_c in enumerate(bodies):
                blocks[body_r, body_c] += block[:, 6 * r:6 * r + 6, 6 * c:6 * c + 6]
    return blocks


def two_stage_plan(system: System, maps: Maps | None = None):
    """Index arrays for eliminating all intermediate masses at once, or None.

    Applies when every intermediate mass has exactly two isolators: one from
    an ordinary body to it (``body_b`` is the mass) and one from it to an
    ordinary body or the ground (``body_a`` is the mass), as two-stage
    isolators are built.  :attr:`vibiso.engine.plan.Plan.two_stage` holds it.
    """
    bodies, index = system.bodies, system.body_index
    inner = [n for n, b in enumerate(bodies) if b.intermediate_of is not None]
    outer = [n for n, b in enumerate(bodies) if b.intermediate_of is None]
    where = {n: k for k, n in enumerate(outer)}
    upper, lower, others = {}, {}, []
    for e, iso in enumerate(system.isolators):
        a, b = index[iso.body_a], index.get(iso.body_b)
        if b is not None and b not in where and a in where and b not in upper:
            upper[b] = e
        elif a not in where and (b is None or b in where) and a not in lower:
            lower[a] = e
        elif a in where and (b is None or b in where):
            others.append(e)
        else:
            return None
    if not inner or set(upper) != set(inner) or set(lower) != set(inner):
        return None
    isos = system.isolators
    batched = element_maps(system) if maps is None else maps
    each = [element_map(system, n, maps=batched) for n in range(len(isos))]
    g: dict[str, list[NDArray[np.float64]]] = {"au": [], "iu": [], "il": [], "bl": []}
    a_of, b_of = [], []
    for i in inner:
        up, low = each[upper[i]].local, each[lower[i]].local
        g["au"].append(up[:, :6])
        g["iu"].append(up[:, 6:])
        g["il"].append(low[:, :6])
        grounded = isos[lower[i]].body_b not in index
        g["bl"].append(np.zeros((6, 6)) if grounded else low[:, 6:])
        a_of.append(where[index[isos[upper[i]].body_a]])
        b_of.append(-1 if grounded else where[index[isos[lower[i]].body_b]])
    plan = {"inner": np.array(inner), "outer": outer, "where": where,
            "upper": [isos[upper[i]] for i in inner], "lower": [isos[lower[i]] for i in inner],
            "upper_types": mount_types([isos[upper[i]] for i in inner]),
            "lower_types": mount_types([isos[lower[i]] for i in inner]),
            "others": [(isos[e], each[e]) for e in others],
            "others_types": mount_types([isos[e] for e in others]),
            "a": np.array(a_of), "b": np.array(b_of),
            **{k: np.array(v) for k, v in g.items()},
            "mass": np.array([bodies[i].mass_matrix for i in inner])}
    return plan


def _stiffness_stack(types: MountTypes, omega):
    """``(n, nfreq, 6, 6)`` ``K*(w) + i w C`` of each isolator, evaluated once per mount type."""
    return type_stiffness(types.representatives, omega)[types.type_of]


def mount_groups(system: System, plan) -> dict | None:
    """Identical two-stage mounts, for eliminating each kind once per frequency.

    Mounts are of one *type* when their springs (stiffness, damping, loss
    factor, table), intermediate mass and own-side maps are equal; a *group*
    is a type between the same two bodies.  For each group the sums
    ``sum_i A_i^T X B_i`` over its mounts are linear in ``X``: a real 36x36
    operator, built here once (:attr:`vibiso.engine.plan.Plan.groups` holds it).
    """
    types: dict[bytes, int] = {}
    kinds: list[int] = []
    for n in range(len(plan["inner"])):
        up, low = plan["upper"][n], plan["lower"][n]
        key = b"".join([up.stiffness.tobytes(), low.stiffness.tobytes(), up.damping.tobytes(),
                        low.damping.tobytes(), np.array([up.loss_factor, low.loss_factor,
                                                         id(up.table), id(low.table)]).tobytes(),
                        plan["mass"][n].tobytes(), plan["iu"][n].tobytes(),
                        plan["il"][n].tobytes()])
        kinds.append(types.setdefault(key, len(types)))
    type_of = np.array(kinds)
    first = {t: int(np.flatnonzero(type_of == t)[0]) for t in range(len(types))}

    def operator(left, right, members):
        # vec(A^T X B) = T vec(X) with T[p, q, r, s] = sum_i A_i[r, p] B_i[s, q]
        return np.einsum("irp,isq->pqrs", left[members], right[members]).reshape(36, 36)

    groups = []
    for t in range(len(types)):
        for a_body in np.unique(plan["a"][type_of == t]):
            for b_body in np.unique(plan["b"][(type_of == t) & (plan["a"] == a_body)]):
                members = np.flatnonzero((type_of == t) & (plan["a"] == a_body)
                                         & (plan["b"] == b_body))
                au, bl = plan["au"], plan["bl"]
                groups.append({"type": t, "a": int(a_body), "b": int(b_body),
                               "aa": operator(au, au, members), "ab": operator(au, bl, members),
                               "ba": operator(bl, au, members), "bb": operator(bl, bl, members)})
    return {"type_of": type_of, "first": first, "groups": groups, "count": len(types)}


def _add_outer(system, plan, omega, schur) -> None:
    """Add the ordinary bodies' masses and the isolators joining only them to ``schur``.

    ``schur`` is ``(n_outer, n_outer, nfreq, 6, 6)``, by pairs of ordinary bodies.
    """
    for k, n in enumerate(plan["outer"]):
        schur[k, k] -= omega[:, None, None] ** 2 * system.bodies[n].mass_matrix
    if not plan["others"]:
        return
    types = plan["others_types"]
    stiffness = type_stiffness(types.representatives, omega)  # once per mount type
    for (_iso, emap), t in zip(plan["others"], types.type_of, strict=True):
        block = emap.local.T @ stiffness[t] @ emap.local
        ks = [plan["where"][d // 6] for d in emap.dofs[::6]]
        for r, kr in enumerate(ks):
            for c, kc in enumerate(ks):
                schur[kr, kc] += block[:, 6 * r:6 * r + 6, 6 * c:6 * c + 6]


def outer_positions(system: System, dofs: NDArray[np.intp], *,
                    plan=None) -> NDArray[np.intp] | None:
    """The rows of the condensed (ordinary bodies') matrix of the global ``dofs``, or None
    when the condensed path cannot take a stiffness added there (no two-stage plan, or a
    DOF of an intermediate mass).  ``plan``: the solver plan, which holds the two-stage
    plan."""
    plan = two_stage_plan(system) if plan is None else plan.two_stage
    if plan is None:
        return None
    body = np.asarray(dofs) // 6
    if not all(int(n) in plan["where"] for n in body):
        return None
    return np.array([6 * plan["where"][int(n)] for n in body], dtype=np.intp) \
        + np.asarray(dofs) % 6


def _add_stiffness(dense, added, part) -> None:
    """``dense[f][positions, positions] += matrices[f]`` for one frequency chunk."""
    if added is not None:
        positions, matrices = added
        dense[:, positions[:, None], positions[None, :]] += matrices[part]


def _condensed_by_type(system, plan, groups, freq, loads, observe, added=None):
    """Eliminate the intermediate masses once per mount type (no loads on them)."""
    inner, outer, a, b = plan["inner"], plan["outer"], plan["a"], plan["b"]
    n_outer, nl = len(outer), loads.shape[-1]
    t = lambda m: np.swapaxes(m, -1, -2)  # noqa: E731  (complex symmetric: transpose)
    out = np.empty((len(freq), observe.shape[0], nl), dtype=complex)
    omega_all = angular(freq)
    chunk = max(1, CHUNK_ENTRIES // (len(inner) * 6 * nl + (6 * n_outer) ** 2
                                     + 36 * 8 * groups["count"]))
    operators = {id(g): {name: np.ascontiguousarray(g[name].T, dtype=complex)
                         for name in ("aa", "ab", "ba", "bb")} for g in groups["groups"]}
    for start in range(0, len(freq), chunk):
        part = slice(start, start + chunk)
        omega = omega_all[part]
        nf = len(omega)
        per_type = []
        for ty in range(groups["count"]):
            n = groups["first"][ty]
            k_up, k_low = type_stiffness((plan["upper"][n], plan["lower"][n]), omega)
            g_iu, g_il = plan["iu"][n], plan["il"][n]
            u, low = k_up @ g_iu, k_low @ g_il
            z_ii = g_iu.T @ u + g_il.T @ low - omega[:, None, None] ** 2 * plan["mass"][n]
            w = np.linalg.inv(z_ii)
            w_ut, w_lt = w @ t(u), w @ t(low)
            per_type.append({"u": u, "l": low, "w_ut": w_ut, "w_lt": w_lt,
                             "aa": k_up - u @ w_ut, "ab": -(u @ w_lt), "ba": -(low @ w_ut),
                             "bb": k_low - low @ w_lt})
        schur = np.zeros((n_outer, n_outer, nf, 6, 6), dtype=complex)
        for g in groups["groups"]:
            x = per_type[g["type"]]
            pairs = [("aa", g["a"], g["a"])]
            if g["b"] >= 0:
                pairs += [("ab", g["a"], g["b"]), ("ba", g["b"], g["a"]), ("bb", g["b"], g["b"])]
            for name, r, c in pairs:  # complex @ complex: BLAS (a mixed product is not)
                schur[r, c] += (x[name].reshape(nf, 36) @ operators[id(g)][name]
                                ).reshape(nf, 6, 6)
        _add_outer(system, plan, omega, schur)
        rhs = loads_at(loads, part, nf).reshape(nf, -1, 6, nl)[:, outer] \
            .reshape(nf, 6 * n_outer, nl)
        dense = schur.transpose(2, 0, 3, 1, 4).reshape(nf, 6 * n_outer, 6 * n_outer)
        _add_stiffness(dense, added, part)
        q_outer = np.linalg.solve(dense, rhs).reshape(nf, n_outer, 6, nl)
        # q_i = -W (U^T G_au q_a + L^T G_bl q_b), one mount type at a time
        q = np.zeros((nf, system.ndof, nl), dtype=complex)
        for k, n in enumerate(outer):
            q[:, 6 * n:6 * n + 6] = q_outer[:, k]
        by_body = q.reshape(nf, -1, 6, nl)
        for ty in range(groups["count"]):
            x = per_type[ty]
            members = np.flatnonzero(groups["type_of"] == ty)
            value = np.zeros((nf, 6, len(members), nl), dtype=complex)
            for bodies, side, w in ((a[members], "au", x["w_ut"]), (b[members], "bl", x["w_lt"])):
                for body in np.unique(bodies[bodies >= 0]):
                    sel = np.flatnonzero(bodies == body)
                    # the side maps of every mount on this body times its motion: one real
                    # product on the float view, then W at each frequency (BLAS, not einsum)
                    motion = np.ascontiguousarray(q_outer[:, body].transpose(1, 0, 2))
                    at = (plan[side][members[sel]].reshape(-1, 6)
                          @ motion.reshape(6, -1).view(float)).view(complex)
                    at = at.reshape(len(sel), 6, nf, nl).transpose(2, 1, 0, 3)
                    value[:, :, sel] -= (w @ at.reshape(nf, 6, -1)).reshape(nf, 6, len(sel), nl)
            by_body[:, inner[members]] = value.transpose(0, 2, 1, 3)
        out[part] = observe_outputs(observe, q)
    return out


def solve_condensed(system, freq, loads, observe, added=None, *, plan=None):
    """The condensed solve; ``added``, ``(positions, (nfreq, k, k) matrices)`` from
    :func:`outer_positions`, is a dynamic stiffness added at ordinary bodies' DOFs (a
    flexible foundation's, seen through the grounded isolators).  ``plan``: the solver
    plan (:class:`vibiso.engine.plan.Plan`), which holds the two-stage plan and groups."""
    solver_plan = plan
    plan = two_stage_plan(system) if solver_plan is None else solver_plan.two_stage
    if plan is None:
        if added is not None:
            raise ValueError("a stiffness added to the condensed path needs a two-stage plan")
        maps = element_maps(system) if solver_plan is None else solver_plan.element_maps
        return _condensed_generic(system, freq, loads, observe, maps)
    if not np.any(loads.reshape(*loads.shape[:-2], -1, 6, loads.shape[-1])[..., plan["inner"],
                                                                          :, :]):
        groups = mount_groups(system, plan) if solver_plan is None else solver_plan.groups
        if groups["count"] < len(plan["inner"]):  # worth it: some mounts are alike
            return _condensed_by_type(system, plan, groups, freq, loads, observe, added)
    inner, outer, a, b = plan["inner"], plan["outer"], plan["a"], plan["b"]
    n_inner, n_outer, nl = len(inner), len(outer), loads.shape[-1]
    has_b = b >= 0
    t = lambda m: np.swapaxes(m, -1, -2)  # noqa: E731  (complex symmetric: transpose)
    out = np.empty((len(freq), observe.shape[0], nl), dtype=complex)
    omega_all = angular(freq)
    chunk = max(1, CHUNK_ENTRIES // (n_inner * 6 * (24 + nl) + (6 * n_outer) ** 2))
    g_au, g_iu, g_il, g_bl = (plan[k][:, None] for k in ("au", "iu", "il", "bl"))
    for start in range(0, len(freq), chunk):
        part = slice(start, start + chunk)
        omega = omega_all[part]
        nf = len(omega)
        k_up = _stiffness_stack(plan["upper_types"], omega)
        k_low = _stiffness_stack(plan["lower_types"], omega)
        z_ii = t(g_iu) @ k_up @ g_iu + t(g_il) @ k_low @ g_il \
            - omega[None, :, None, None] ** 2 * plan["mass"][:, None]
        z_ia = t(g_iu) @ k_up @ g_au
        z_ib = t(g_il) @ k_low @ g_bl
        by_body = loads_at(loads, part, nf).reshape(nf, -1, 6, nl)
        f_inner = by_body[:, inner].transpose(1, 0, 2, 3)  # (ni, nf, 6, nl)
        solved = np.linalg.solve(z_ii, np.concatenate([z_ia, z_ib, f_inner], axis=3))
        x_a, x_b, x_f = solved[..., :6], solved[..., 6:12], solved[..., 12:]
        z_ai, z_bi = t(z_ia), t(z_ib)
        schur = np.zeros((n_outer, n_outer, nf, 6, 6), dtype=complex)
        np.add.at(schur, (a, a), t(g_au) @ k_up @ g_au - z_ai @ x_a)
        np.add.at(schur, (a[has_b], b[has_b]), -(z_ai @ x_b)[has_b])
        np.add.at(schur, (b[has_b], a[has_b]), -(z_bi @ x_a)[has_b])
        np.add.at(schur, (b[has_b], b[has_b]),
                  (t(g_bl) @ k_low @ g_bl - z_bi @ x_b)[has_b])
        rhs = by_body[:, outer].transpose(1, 0, 2, 3).astype(complex)  # a copy
        np.add.at(rhs, a, -(z_ai @ x_f))
        np.add.at(rhs, b[has_b], -(z_bi @ x_f)[has_b])
        _add_outer(system, plan, omega, schur)
        dense = schur.transpose(2, 0, 3, 1, 4).reshape(nf, 6 * n_outer, 6 * n_outer)
        _add_stiffness(dense, added, part)
        q_outer = np.linalg.solve(dense, rhs.transpose(1, 0, 2, 3).reshape(nf, 6 * n_outer, nl))
        q_outer = q_outer.reshape(nf, n_outer, 6, nl).transpose(1, 0, 2, 3)  # (no, nf, 6, nl)
        q_inner = x_f - x_a @ q_outer[a]
        q_inner[has_b] -= x_b[has_b] @ q_outer[b[has_b]]
        q = np.zeros((nf, system.ndof, nl), dtype=complex)
        for k, n in enumerate(outer):
            q[:, 6 * n:6 * n + 6] = q_outer[k]
        q.reshape(nf, -1, 6, nl)[:, inner] = q_inner.transpose(1, 0, 2, 3)
        out[part] = observe_outputs(observe, q)
    return out


def _condensed_generic(system, freq, loads, observe, maps):
    bodies = system.bodies
    inner = [n for n, b in enumerate(bodies) if b.intermediate_of is not None]
    outer = [n for n, b in enumerate(bodies) if b.intermediate_of is None]
    where = {n: k for k, n in enumerate(outer)}
    n_out = 6 * len(outer)
    ndof = system.ndof
    nl = loads.shape[-1]
    out = np.empty((len(freq), observe.shape[0], nl), dtype=complex)
    omega_all = angular(freq)
    # Memory per chunk: one 6x6 block per body pair and frequency, and the outer matrix.
    chunk = max(1, CHUNK_ENTRIES // max(36 * (len(bodies) + 2 * len(inner)), n_out**2))
    for start in range(0, len(freq), chunk):
        part = slice(start, start + chunk)
        omega = omega_all[part]
        nf = len(omega)
        blocks = _element_blocks(system, omega, maps)
        schur = np.zeros((nf, n_out, n_out), dtype=complex)
        part_loads = loads_at(loads, part, nf)
        rhs = part_loads[:, [6 * n + d for n in outer for d in range(6)]].copy()
        for (r, c), block in blocks.items():
            if r in where and c in where:
                schur[:, 6 * where[r]:6 * where[r] + 6, 6 * where[c]:6 * where[c] + 6] += block
        # Eliminate each intermediate mass: S -= Z_oi Z_ii^-1 Z_io, F_o -= Z_oi Z_ii^-1 F_i.
        eliminated = {}
        for i in inner:
            neighbours = [c for (r, c) in blocks if r == i and c != i]
            z_io = np.concatenate([blocks[i, c] for c in neighbours], axis=2)  # (nf, 6, 6k)
            f_i = part_loads[:, 6 * i:6 * i + 6]
            solved = np.linalg.solve(blocks[i, i], np.concatenate([z_io, f_i], axis=2))
            x_io, x_f = solved[..., :z_io.shape[2]], solved[..., z_io.shape[2]:]
            eliminated[i] = (neighbours, x_io, x_f)
            for c_a in neighbours:
                rows = slice(6 * where[c_a], 6 * where[c_a] + 6)
                z_oi = blocks[c_a, i]
                rhs[:, rows] -= z_oi @ x_f
                for b, c_b in enumerate(neighbours):
                    cols = slice(6 * where[c_b], 6 * where[c_b] + 6)
                    schur[:, rows, cols] -= z_oi @ x_io[..., 6 * b:6 * b + 6]
        q_outer = np.linalg.solve(schur, rhs)                       # (nf, n_out, nloads)
        q = np.zeros((nf, ndof, nl), dtype=complex)
        for k, n in enumerate(outer):
            q[:, 6 * n:6 * n + 6] = q_outer[:, 6 * k:6 * k + 6]
        for i, (neighbours, x_io, x_f) in eliminated.items():
            q_neighbours = np.concatenate([q_outer[:, 6 * where[c]:6 * where[c] + 6]
                                           for c in neighbours], axis=1)
            q[:, 6 * i:6 * i + 6] = x_f - x_io @ q_neighbours
        out[part] = observe_outputs(observe, q)
    return out
