"""Rigid-body modes found by what they are: motions that meet no stiffness.

A motion ``q`` of the bodies meets no stiffness when every isolator's
deflection ``d_e = G_e q`` lies in the null space of its own stiffness
``K_e`` (``K = sum G_e^T K_e G_e``, each ``K_e`` positive semi-definite).
Whether that holds depends on the directions in which each isolator is
stiff, not on how stiff it is, so it is decided in two steps, neither of
which looks at the global eigenvalues:

1. **Kinematics, per group.**  The bodies fall into connected groups (bodies
   joined by isolators; the ground joins nothing, since it does not move).
   For each group the *direction matrix* ``D = sum G_e^T P_e G_e`` is built,
   ``P_e`` the projector on the directions in which isolator ``e`` has any
   stiffness, with rotations measured in metres through the model's length
   scale so that ``D`` is dimensionless and of order one whatever the
   stiffnesses are (1 N/m and 1e12 N/m count alike).  Its null space holds
   the group's free rigid motions (6 for a group that touches no ground)
   and any mechanism (a body on one axial spring has 5).  A group of up to
   :data:`DENSE_GROUP_DOFS` DOFs takes a small dense eigen-solution of
   ``D``; a larger one a sparse shift-invert solution of its lowest few.
2. **Energy, per group.**  Each candidate motion's Rayleigh quotient
   ``q^T K q / q^T M q``, from the isolators' strain energies (so a 1e12 N/m
   spring's rounding does not swamp a 1 N/m one), is compared with the
   group's own smallest stiffness-to-mass scale (its softest isolator
   direction over its heaviest body); only a motion below
   :data:`ENERGY_TOLERANCE` of that scale is a rigid-body mode.

The result is an M-orthonormal basis of the rigid-body modes
(:func:`rigid_body_modes`), from which the modal analysis removes them
exactly before it solves for the elastic modes.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import scipy.linalg
from numpy.typing import NDArray

from .assembly import scatter
from .elements import element_maps, element_points, element_rows

if TYPE_CHECKING:
    import scipy.sparse

    from ..model.system import System

__all__ = ["RigidGroup", "RigidMotions", "rigid_motions", "rigid_body_modes",
           "has_rigid_body_modes", "stiffness_root", "length_scale", "negative_eigenvalues",
           "LDL_OPTIONS",
           "DIRECTION_TOLERANCE", "ENERGY_TOLERANCE", "DENSE_GROUP_DOFS"]

#: A direction of the dimensionless direction matrix whose eigenvalue is at most
#: this fraction of its largest is free (a misalignment of about 1e-6 rad).
DIRECTION_TOLERANCE = 1e-12
#: A free candidate motion is a rigid-body mode when its Rayleigh quotient is at
#: most this fraction of its group's smallest stiffness-to-mass scale.
ENERGY_TOLERANCE = 1e-8
#: Groups with more DOFs than this take a sparse eigen-solution of their directions.
DENSE_GROUP_DOFS = 600
#: An element stiffness eigenvalue at most this fraction of its largest is no stiffness
#: (the rounding of a 6x6 matrix given in other axes; a diagonal is taken exactly).
_ELEMENT_ROUNDING = 64 * np.finfo(float).eps


@dataclass(frozen=True, eq=False)
class RigidGroup:
    """One connected group of bodies and the motions of it that meet no stiffness.

    Attributes
    ----------
    bodies : tuple of str
        The bodies of the group, joined to each other by isolators.
    grounded : bool
        Whether any isolator joins the group to the ground.
    count : int
        How many independent motions of the group meet no stiffness.
    whole : int
        How many of them move the whole group as one rigid body (the rest
        are mechanisms: bodies moving against each other, or a body free in
        some directions on its isolators).
    """

    bodies: tuple[str, ...]
    grounded: bool
    count: int
    whole: int


@dataclass(frozen=True, eq=False)
class RigidMotions:
    """The rigid-body modes of a system.

    Attributes
    ----------
    basis : (ndof, nrigid) ndarray
        M-orthonormal: ``basis.T @ M @ basis = I`` and ``K @ basis = 0`` to rounding.
    groups : tuple of RigidGroup
        Every connected group of bodies, with the count of its free motions.
    """

    basis: NDArray[np.float64]
    groups: tuple[RigidGroup, ...]

    def __len__(self) -> int:
        return self.basis.shape[1]

    def summary(self) -> str:
        """Which bodies move freely, e.g. ``body "m" (5 motions: mechanism)``."""
        parts = []
        for group in self.groups:
            if not group.count:
                continue
            who = (f'body "{group.bodies[0]}"' if len(group.bodies) == 1 else
                   "bodies " + ", ".join(f'"{b}"' for b in group.bodies))
            how = ("not joined to the ground" if not group.grounded and group.whole == 6
                   else "free on its isolators" if len(group.bodies) == 1
                   else "free on their isolators")
            parts.append(f"{who} ({group.count} motion{'s' if group.count > 1 else ''}, {how})")
        return "; ".join(parts)


def length_scale(system: System, points=None) -> float:
    """The model's length (m) that turns rotations into displacements: the largest
    distance of an attachment point from its body's CoG, or 1 m if all are zero.
    ``points``: :func:`~vibiso.engine.elements.element_points`, if in hand."""
    if not system.isolators:
        return 1.0
    # batched (10^5 isolators in a second)
    bodies, points = element_points(system) if points is None else points
    cogs = np.array([b.cog for b in system.bodies], dtype=float).reshape(-1, 3)
    arms = np.abs(points - cogs[np.maximum(bodies, 0)]).max(axis=2)
    largest = float(arms[bodies >= 0].max(initial=0.0))
    return largest if largest > 0 else 1.0


def _sparse():
    """``scipy.sparse``, imported when a model needs it (a small one never does)."""
    import scipy.sparse

    return scipy.sparse


def _unscale(scale: float) -> NDArray[np.float64]:
    """``(6,)`` the diagonal of ``S^-1``, ``S = diag(1, 1, 1, L, L, L)``: rotations in metres."""
    inverse = 1.0 / scale
    return np.array((1.0, 1.0, 1.0, inverse, inverse, inverse))


def _element_roots(system: System, scale: float, reference_hz: float | None = None):
    """Each isolator's stiffness square root and stiff directions.

    Returns
    -------
    roots : (n, 6, 6) ndarray
        ``R_e`` with ``R_e.T @ R_e = K_e`` (local axes, SI units).
    directions : (n, 6, 6) ndarray
        Projector on the directions with stiffness, rotations measured in
        metres through ``scale``.
    softest : (n,) ndarray
        The smallest non-zero stiffness of each element in those units (N/m);
        inf for an element with none.
    """
    n = len(system.isolators)
    stiffness = np.array([i.stiffness for i in system.isolators]).reshape(n, 6, 6)
    if reference_hz is not None:
        for e, iso in enumerate(system.isolators):
            if iso.table is not None:
                ratio = np.sqrt(iso.table.at([reference_hz], iso.name)[0][0])
                stiffness[e] = stiffness[e] * ratio[:, None] * ratio[None, :]
    # Rotations in metres: K' = S^-1 K S^-1 with S = diag(1, 1, 1, L, L, L).
    unscale = _unscale(scale)
    scaled = stiffness * unscale[:, None] * unscale[None, :]
    diagonal = np.all(stiffness == stiffness * np.eye(6), axis=(1, 2))
    # A diagonal stiffness is taken exactly; otherwise rounding-level values are zero.
    values = np.diagonal(scaled, axis1=1, axis2=2).copy()
    vectors = np.broadcast_to(np.eye(6), (n, 6, 6)).copy()
    if not diagonal.all():
        values[~diagonal], vectors[~diagonal] = np.linalg.eigh(scaled[~diagonal])
    top = np.abs(values).max(axis=1, initial=0.0)
    stiff = np.where(diagonal[:, None], values > 0, values > _ELEMENT_ROUNDING * top[:, None])
    kept = np.where(stiff, values, 0.0)
    # K' = V diag(w) V^T, so R' = diag(sqrt w) V^T and R = R' S^-1... in SI: R = R' S.
    roots = np.sqrt(kept)[:, :, None] * vectors.transpose(0, 2, 1) / unscale[None, None, :]
    directions = np.einsum("nij,nj,nkj->nik", vectors, stiff.astype(float), vectors)
    softest = np.where(stiff, kept, np.inf).min(axis=1, initial=np.inf)
    return roots, directions, softest


def stiffness_root(system: System, reference_hz: float | None = None) -> scipy.sparse.csr_matrix:
    """A square root ``B`` of the stiffness matrix: ``K = B.T @ B``.

    Six rows per isolator, ``R_e G_e``, with ``R_e.T R_e`` the isolator's
    local stiffness.  Strain energies from ``B`` are accurate for each
    isolator on its own scale, where ``q^T K q`` from the assembled ``K``
    carries the rounding of the stiffest one; and the singular values of
    ``B M^{-1/2}`` are the natural angular frequencies with a relative
    accuracy of ``eps sqrt(w_max^2 / w^2)`` instead of ``eps w_max^2 / w^2``.

    Parameters
    ----------
    system : System
    reference_hz : float, optional
        Frequency at which isolators with a frequency table take their
        stiffness; default the static stiffness.

    Returns
    -------
    (6 nisolators, ndof) scipy.sparse.csr_matrix
    """
    if not system.isolators:
        return _sparse().csr_matrix((0, system.ndof))
    columns, local = element_maps(system)
    roots, _, _ = _element_roots(system, length_scale(system), reference_hz)
    return element_rows(columns, roots @ local, system.ndof)


def _groups(system: System, bodies: NDArray[np.intp]):
    """Connected groups of bodies (the ground joins nothing)."""
    nbodies = len(system.bodies)
    joined = bodies[(bodies >= 0).all(axis=1)]
    if nbodies <= 64:  # a few bodies: union-find costs less than building a graph
        parent = list(range(nbodies))

        def root(k: int) -> int:
            while parent[k] != k:
                parent[k] = parent[parent[k]]
                k = parent[k]
            return k

        for a, b in joined.tolist():
            parent[root(a)] = root(b)
        roots = [root(k) for k in range(nbodies)]
        first = {r: g for g, r in enumerate(dict.fromkeys(roots))}
        return np.array([first[r] for r in roots], dtype=np.intp)
    from scipy.sparse.csgraph import connected_components

    graph = _sparse().coo_matrix((np.ones(len(joined)), (joined[:, 0], joined[:, 1])),
                                    shape=(nbodies, nbodies))
    _, labels = connected_components(graph, directed=False)
    return labels


#: SuperLU options for an LDL^T-form factorisation of a sparse symmetric matrix: a
#: symmetric minimum-degree ordering and diagonal pivots only, so that U's diagonal is D.
LDL_OPTIONS = {"permc_spec": "MMD_AT_PLUS_A", "diag_pivot_thresh": 0.0,
               "options": {"SymmetricMode": True}}


def negative_eigenvalues(matrix) -> int | None:
    """How many eigenvalues of the sparse symmetric ``matrix`` are negative, by
    Sylvester's law of inertia: the negative pivots of its LDL^T (a sparse LU with
    diagonal pivots only).  None when the LU could not keep to the diagonal (a pivot
    exactly zero, or SuperLU swapped rows): then nothing is claimed."""
    from scipy.sparse.linalg import splu

    try:
        lu = splu(_sparse().csc_matrix(matrix), **LDL_OPTIONS)
    except RuntimeError:  # exactly singular
        return None
    if not np.array_equal(lu.perm_r, lu.perm_c):
        return None
    return int(np.sum(lu.U.diagonal() < 0))


def _null_space(matrix, dofs: int) -> NDArray[np.float64]:
    """Orthonormal basis of the directions of a dimensionless PSD ``matrix`` that
    meet nothing (eigenvalue at most :data:`DIRECTION_TOLERANCE` of its largest)."""
    if dofs <= DENSE_GROUP_DOFS:
        dense = matrix if isinstance(matrix, np.ndarray) else matrix.toarray()
        # Most groups have no free direction: a Cholesky factor of D minus the
        # tolerance proves it (every eigenvalue above it) at a fraction of an eigh.
        bound = np.abs(dense).sum(axis=1).max(initial=0.0)  # >= the largest eigenvalue
        if bound > 0:
            try:
                np.linalg.cholesky(dense - DIRECTION_TOLERANCE * bound * np.eye(dofs))
                return np.zeros((dofs, 0))
            except np.linalg.LinAlgError:
                pass
        values, vectors = np.linalg.eigh(dense)
        return vectors[:, values <= DIRECTION_TOLERANCE * max(values[-1], 0.0)]
    from scipy.sparse.linalg import eigsh

    sparse = _sparse()
    matrix = sparse.csc_matrix(matrix)
    top = abs(matrix).sum(axis=1).max()  # bounds the largest eigenvalue
    if top == 0:
        return np.eye(dofs)
    # D minus the tolerance has as many negative eigenvalues as D has free directions.
    count = 12
    negative = negative_eigenvalues(
        matrix - DIRECTION_TOLERANCE * top * sparse.identity(dofs, format="csc"))
    if negative is not None:
        if negative == 0:
            return np.zeros((dofs, 0))
        count = negative + 1
    while True:
        count = min(count, dofs - 1)
        values, vectors = eigsh(matrix, k=count, sigma=-1e-3 * top, which="LM")
        free = values <= DIRECTION_TOLERANCE * top
        if not free.all() or count == dofs - 1:
            return scipy.linalg.orth(vectors[:, free]) if free.any() else vectors[:, :0]
        count *= 2


def rigid_motions(system: System, *, maps=None, points=None) -> RigidMotions:
    """The motions of ``system`` that meet no stiffness, group by group.

    Needs no eigen-solution of the whole model: each connected group of
    bodies takes one of its ``6 n x 6 n`` direction matrix (sparse for a large
    group) and one of the small projection on its free directions.  See the
    module's description for the two tests.

    Parameters
    ----------
    system : System
    maps, points : tuple of ndarray, optional
        :func:`~vibiso.engine.elements.element_maps` and
        :func:`~vibiso.engine.elements.element_points` of ``system``, if in hand (the
        solver plan holds them and this result: :attr:`vibiso.engine.plan.Plan.rigid`).

    Returns
    -------
    RigidMotions
    """
    ndof = system.ndof
    nbodies = len(system.bodies)
    scale = length_scale(system, points)
    if system.isolators:
        columns, local = element_maps(system) if maps is None else maps
        bodies, _ = element_points(system) if points is None else points
        roots, directions, softest = _element_roots(system, scale)
    else:
        bodies, local = np.zeros((0, 2), dtype=np.intp), np.zeros((0, 6, 12))
        columns = np.zeros((0, 12), dtype=np.intp)
        roots = directions = np.zeros((0, 6, 6))
        softest = np.zeros(0)
    labels = _groups(system, bodies)
    # The direction matrix in metres: q' = S q, so each element map becomes G_e S^-1.
    unscale = np.tile(_unscale(scale), 2)
    dimensionless = local * unscale[None, None, :]
    blocks = dimensionless.transpose(0, 2, 1) @ directions @ dimensionless  # (n, 12, 12)
    matrix = scatter(system, blocks, sparse=ndof > DENSE_GROUP_DOFS, maps=(columns, local))
    root_rows = None
    basis_parts, groups = [], []
    element_group = labels[bodies[:, 0]] if len(bodies) else np.zeros(0, dtype=np.intp)
    for g in range(labels.max() + 1 if nbodies else 0):
        members = np.flatnonzero(labels == g)
        dofs = (6 * members[:, None] + np.arange(6)).ravel()
        names = tuple(system.bodies[n].name for n in members)
        in_group = element_group == g
        grounded = bool(np.any(bodies[in_group, 1] < 0))
        if len(dofs) == ndof:  # one group of every body: the matrix is its block
            block = matrix
        elif isinstance(matrix, np.ndarray):
            block = matrix[np.ix_(dofs, dofs)]
        else:
            block = matrix[dofs][:, dofs]
        free = _null_space(block, len(dofs))
        if free.shape[1]:
            free = free * np.tile(unscale[:6], len(members))[:, None]  # back to radians
            if root_rows is None:
                root_rows = element_rows(columns, roots @ local, system.ndof)
            free = _energy_filter(system, root_rows, dofs, free, softest[in_group], members,
                                  scale)
        count = free.shape[1]
        whole = _whole_motions(system, members, free, scale) if count else 0
        groups.append(RigidGroup(bodies=names, grounded=grounded, count=count, whole=whole))
        if count:
            embedded = np.zeros((ndof, count))
            embedded[dofs] = free
            basis_parts.append(embedded)
    basis = np.hstack(basis_parts) if basis_parts else np.zeros((ndof, 0))
    return RigidMotions(basis=basis, groups=tuple(groups))


def _energy_filter(system, root_rows, dofs, free, softest, members, scale):
    """Keep the free candidates whose Rayleigh quotient is negligible on the group's
    own scale; return them M-orthonormal."""
    mass = scipy.linalg.block_diag(*(system.bodies[n].mass_matrix for n in members))
    strain = root_rows[:, dofs] @ free
    stiffness = strain.T @ strain
    modal_mass = free.T @ mass @ free
    values, vectors = scipy.linalg.eigh(stiffness, modal_mass)
    heaviest = max(max(system.bodies[n].mass, np.linalg.eigvalsh(system.bodies[n].inertia)[-1]
                       / scale**2) for n in members)
    soft = softest.min(initial=np.inf)
    if not np.isfinite(soft):  # no stiffness anywhere in the group: every candidate is free
        return free @ vectors
    rigid = values <= ENERGY_TOLERANCE * soft / heaviest
    return free @ vectors[:, rigid]


def _whole_motions(system, members, free, scale) -> int:
    """How many of the free motions the group's six rigid motions span."""
    from ..model.geometry import point_transfer

    cogs = np.array([system.bodies[n].cog for n in members])
    centre = cogs.mean(axis=0)
    # Compare in metres (rotations times the length scale), where angles mean something.
    metres = np.tile(np.r_[np.ones(3), np.full(3, scale)], len(members))
    whole = metres[:, None] * np.vstack([point_transfer(c - centre) for c in cogs])
    basis = scipy.linalg.orth(metres[:, None] * free)
    inside = basis.T @ scipy.linalg.orth(whole)
    return int(np.sum(scipy.linalg.svdvals(inside) > 1 - 1e-6))


def rigid_body_modes(system: System) -> NDArray[np.float64]:
    """``(ndof, nrigid)`` M-orthonormal basis of the rigid-body modes of ``system``.

    The motions that meet no stiffness (see :func:`rigid_motions`); no
    column for a model whose every motion strains some isolator.
    """
    return rigid_motions(system).basis


def has_rigid_body_modes(system: System) -> bool:
    """Whether some motion of ``system`` meets no stiffness (its ``K`` is singular)."""
    return len(rigid_motions(system)) > 0
