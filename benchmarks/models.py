"""Model generators for the benchmarks (issue 5): P1, P2, P3 and a scaling series."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

import vibiso
from vibiso import FrequencyTable

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
#: A rubber mount that stiffens 1.0 -> 2.2 times and grows more lossy from 1 Hz to 10 kHz.
RUBBER = FrequencyTable([1.0, 10.0, 100.0, 1000.0, 10000.0],
                        ratio=[1.0, 1.15, 1.4, 1.8, 2.2],
                        loss_factor=[0.06, 0.08, 0.10, 0.13, 0.16])


def _block(mass, a, b, c):
    return [mass * (b * b + c * c) / 12, mass * (a * a + c * c) / 12, mass * (a * a + b * b) / 12]


def p1() -> vibiso.System:
    """The paper's two-stage example (42 DOF), loss factor 0.1 on every spring."""
    system = vibiso.load(EXAMPLES / "paper_two_stage.toml")
    return dataclasses.replace(system, isolators=tuple(
        dataclasses.replace(iso, loss_factor=0.1) for iso in system.isolators))


def _grid(nx: int, ny: int, length: float, width: float) -> np.ndarray:
    xs = np.linspace(-length / 2, length / 2, nx)
    ys = np.linspace(-width / 2, width / 2, ny)
    return np.array([(x, y) for x in xs for y in ys])


def raft_system(machines: int, mounts_per_machine: int, lower_mounts: int,
                machine_mass: float, raft_mass: float, two_stage_lower: bool,
                table: FrequencyTable | None = RUBBER) -> vibiso.System:
    """Machines on two-stage mounts on one raft, the raft on ``lower_mounts`` mounts.

    Machines of ``machine_mass`` (2 x 1 x 1.5 m blocks) stand in a row on a
    raft of ``raft_mass`` (length 3 m per machine, 3 m wide, 0.5 m deep);
    each machine stands on ``mounts_per_machine`` two-stage mounts, the raft
    on a grid of ``lower_mounts`` mounts, two-stage or single.
    """
    length = 3.0 * machines
    raft = vibiso.RigidBody("raft", raft_mass, _block(raft_mass, length, 3.0, 0.5), [0, 0, 0])
    bodies, intermediates, springs = [], [], []
    k_machine = machine_mass * 9.81 / mounts_per_machine / 0.004    # 4 mm static deflection
    stiff_up = [k_machine, k_machine / 3, k_machine / 3, 1e3, 1e3, 1e3]
    for m in range(machines):
        x0 = -length / 2 + 1.5 + 3.0 * m
        name = f"M{m + 1}"
        bodies.append(vibiso.RigidBody(name, machine_mass, _block(machine_mass, 2, 1, 1.5),
                                       [x0, 0, 1.2]))
        cols = max(2, mounts_per_machine // 2)
        for n, (x, y) in enumerate(_grid(cols, 2, 1.8, 0.8)[:mounts_per_machine]):
            parts = vibiso.two_stage_isolator(
                f"{name}.U{n + 1}", name, [x0 + x, y, 0.45], stiff_up,
                body_b="raft", mass=20.0, inertia=[0.2, 0.2, 0.3], table=table,
                lower_table=table, loss_factor=0.1)
            intermediates.append(parts[0])
            springs += parts[1:]
    total = machines * machine_mass + raft_mass
    k_lower = total * 9.81 / lower_mounts / 0.006
    stiff_low = [k_lower, k_lower / 3, k_lower / 3, 1e3, 1e3, 1e3]
    ny = 2 if lower_mounts < 20 else 4
    nx = int(np.ceil(lower_mounts / ny))
    for n, (x, y) in enumerate(_grid(nx, ny, length - 0.2, 2.8)[:lower_mounts]):
        if two_stage_lower:
            parts = vibiso.two_stage_isolator(f"L{n + 1}", "raft", [x, y, -0.3], stiff_low,
                                              mass=10.0, inertia=[0.1, 0.1, 0.15], table=table,
                                              lower_table=table, loss_factor=0.1)
            intermediates.append(parts[0])
            springs += parts[1:]
        else:
            springs.append(vibiso.Isolator(f"L{n + 1}", "raft", [x, y, -0.25], stiff_low,
                                           loss_factor=0.1, table=table))
    return vibiso.System(bodies=(*bodies, raft, *intermediates), isolators=tuple(springs),
                         name=f"{machines} machines, {lower_mounts} lower mounts")


def p2() -> vibiso.System:
    """4 machines of 5 t on 8 two-stage mounts each, a 20 t raft on 24 mounts (222 DOF)."""
    return raft_system(4, 8, 24, 5000.0, 20000.0, two_stage_lower=False)


def p3(lower_mounts: int = 1000) -> vibiso.System:
    """10 machines on 10 two-stage mounts each, a raft on two-stage mounts (6,666 DOF)."""
    return raft_system(10, 10, lower_mounts, 5000.0, 60000.0, two_stage_lower=True)


def large_grid(nx: int = 40, ny: int = 25, isolators: int = 100_000,
               per_link: int = 20) -> vibiso.System:
    """``nx * ny`` bodies (1,000: 6,000 DOF) on ``isolators`` isolators, no two-stage mounts.

    Blocks of 2 t (1 x 1 x 0.5 m) on a 1.2 m grid; each is joined to its
    right and upper neighbours by ``per_link`` isolators spread along their
    shared edge, and to the ground by the rest, spread under it, so that the
    model has exactly ``isolators`` isolators (each body about 10 Hz
    vertically). Every isolator is built directly as a ``vibiso.Isolator``
    with a diagonal stiffness and loss factor 0.05.
    """
    pitch, mass = 1.2, 2000.0
    bodies = []
    for i in range(nx):
        for j in range(ny):
            bodies.append(vibiso.RigidBody(f"B{i}_{j}", mass, _block(mass, 1.0, 1.0, 0.5),
                                           [i * pitch, j * pitch, 0.0]))
    links = [((i, j), (i + 1, j)) for i in range(nx - 1) for j in range(ny)] + \
        [((i, j), (i, j + 1)) for i in range(nx) for j in range(ny - 1)]
    n_links = per_link * len(links)
    n_ground = isolators - n_links
    if n_ground < len(bodies):
        raise ValueError("too few isolators for one to the ground under every body")
    k_vertical = mass * (2 * np.pi * 10.0) ** 2
    out = []
    t = np.linspace(-0.45, 0.45, per_link)
    k_link = [k_vertical / per_link, k_vertical / per_link / 3, k_vertical / per_link / 3,
              1e3, 1e3, 1e3]
    for n, ((i, j), (a, b)) in enumerate(links):
        centre = np.array([(i + a) / 2 * pitch, (j + b) / 2 * pitch, 0.0])
        along = np.array([0.0, 1.0, 0.0]) if a != i else np.array([1.0, 0.0, 0.0])
        for m in range(per_link):
            out.append(vibiso.Isolator(f"C{n}.{m}", f"B{i}_{j}", centre + t[m] * along, k_link,
                                       body_b=f"B{a}_{b}", loss_factor=0.05))
    counts = np.full(len(bodies), n_ground // len(bodies))
    counts[:n_ground % len(bodies)] += 1
    for body, count in zip(bodies, counts):
        side = int(np.ceil(np.sqrt(count)))
        offsets = _grid(side, side, 0.9, 0.9)[:count]
        k = k_vertical / count
        stiffness = [k, k / 3, k / 3, 1e3, 1e3, 1e3]
        for m, (x, y) in enumerate(offsets):
            point = body.cog + np.array([x, y, -0.25])
            out.append(vibiso.Isolator(f"{body.name}.G{m}", body.name, point, stiffness,
                                       loss_factor=0.05))
    return vibiso.System(bodies=tuple(bodies), isolators=tuple(out),
                         name=f"{len(bodies)} bodies on {len(out)} isolators")


def chain(bodies: int = 250, per_body: int = 20) -> vibiso.System:
    """``bodies`` blocks of 1 t in a row (250: 1,500 DOF), each on ``per_body`` isolators
    (5,000 in all): the even ones to the ground, the odd ones to the previous block (the
    first block's all to the ground), spread under it; loss factor 0.05.  A banded K: the
    case the cost-based method choice is for (issue 17 item 3)."""
    pitch, mass = 1.5, 1000.0
    out_bodies, isolators = [], []
    k_vertical = mass * (2 * np.pi * 8.0) ** 2 / per_body
    offsets = _grid(5, int(np.ceil(per_body / 5)), 0.9, 0.9)[:per_body]
    for n in range(bodies):
        body = vibiso.RigidBody(f"B{n}", mass, _block(mass, 1.0, 1.0, 0.5),
                                [n * pitch, 0.0, 0.0])
        out_bodies.append(body)
        for m, (x, y) in enumerate(offsets):
            to_previous = n > 0 and m % 2 == 1
            point = body.cog + np.array([x - (0.75 if to_previous else 0.0), y, -0.25])
            isolators.append(vibiso.Isolator(
                f"{body.name}.I{m}", body.name, point,
                [k_vertical, k_vertical / 3, k_vertical / 3, 1e3, 1e3, 1e3],
                body_b=f"B{n - 1}" if to_previous else vibiso.GROUND, loss_factor=0.05))
    return vibiso.System(bodies=tuple(out_bodies), isolators=tuple(isolators),
                         name=f"a chain of {bodies} bodies on {len(isolators)} isolators")
