"""Batch helpers shared by the vectorised solvers: blocks of poses, structure-of-arrays, NaN fill.

The batch solvers of :mod:`dhlab.ik` work on blocks of :data:`BLOCK` poses (their working arrays
then stay in cache) in structure-of-arrays form: ``values[k, j]`` is the contiguous (N,) row of
joint j in branch k, and the result handed to the pipeline is its transposed view (N, k, j).

>>> import numpy as np
>>> R, p = split_pose(np.stack([np.eye(4)] * 2))
>>> R.shape, p.shape
((3, 3, 2), (3, 2))
"""

from __future__ import annotations

import numpy as np

__all__ = ["BLOCK", "split_pose", "nan_where_invalid", "in_blocks", "redo_scalar"]

BLOCK = 4096  # poses per block: the working arrays of a block stay in cache


def split_pose(T):
    """T (N, 4, 4) as structure-of-arrays: R (3, 3, N) with ``R[i, j]`` the contiguous (N,) array of
    :math:`r_{i+1, j+1}`, and p (3, N). Every batch step then works on whole contiguous rows.

    >>> import numpy as np
    >>> from dhlab.transforms import pose
    >>> T = np.stack([pose([1.0, 2.0, 3.0]), pose([4.0, 5.0, 6.0], rpy=[0.0, 0.0, 0.5])])
    >>> R, p = split_pose(T)
    >>> R.shape, p.tolist(), bool(np.array_equal(R[:, :, 1], T[1, :3, :3]))
    ((3, 3, 2), [[1.0, 4.0], [2.0, 5.0], [3.0, 6.0]], True)
    """
    T = np.asarray(T, dtype=float)
    return (np.ascontiguousarray(T[:, :3, :3].transpose(1, 2, 0)), np.ascontiguousarray(T[:, :3, 3].T))


def nan_where_invalid(values, valid):
    """Set NaN in the branches that do not exist: values (m, n, N) structure-of-arrays, valid (m, N).

    >>> import numpy as np
    >>> values = np.zeros((2, 3, 4))                      # 2 branches, 3 joints, 4 poses
    >>> valid = np.array([[True, True, False, True], [False, True, True, True]])
    >>> int(np.isnan(nan_where_invalid(values, valid)).sum()), bool(np.isnan(values[0, :, 2]).all())
    (6, True)
    """
    for k in range(values.shape[0]):
        values[k][:, np.flatnonzero(~valid[k])] = np.nan
    return values


def in_blocks(block_solver, consts, T, block=BLOCK):
    """Run a batch solver on blocks of poses so its working arrays stay in cache; same result.

    The block solver returns ``(values, valid, branches)`` or, for ``solve_batch_marked``,
    ``(values, valid, branches, marked)``; every part but the shared ``branches`` is joined.

    The planar 2R's batch solver on 5 poses in blocks of 2: the same result as in one go.

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> from dhlab.ik.planar import Planar2R
    >>> arm = dhlab.load_robot("planar_2r")
    >>> consts = Planar2R.prepare(chain_from_robot(arm))
    >>> T = np.stack([arm.fk([0.1 * k, 0.3]) for k in range(5)])
    >>> values, valid, branches = in_blocks(Planar2R.solve_batch, consts, T, block=2)
    >>> values.shape, bool(np.array_equal(values, Planar2R.solve_batch(consts, T)[0], equal_nan=True))
    ((5, 2, 2), True)
    """
    T = np.asarray(T, dtype=float)
    if T.shape[0] <= block:
        return block_solver(consts, T)
    parts = [block_solver(consts, T[i : i + block]) for i in range(0, T.shape[0], block)]
    # (values, valid, branches) or (values, valid, branches, marked): branches are shared by all blocks
    return tuple(parts[0][k] if k == 2 else np.concatenate([p[k] for p in parts]) for k in range(len(parts[0])))


def redo_scalar(solve, consts, T, values, valid, redo, labels, coincide=1e-6):
    """Solve the poses ``redo`` (N,) of a batch with the scalar ``solve`` instead, in place, and
    return the (N,) mask of those the pipeline must take from :func:`dhlab.ik.solve` itself.

    values (N, m, n) and valid (N, m) are the batch result; each scalar candidate goes into the slot
    of its branch labels (``labels``, the class's ``branches``), the first one where twins share a
    label. A pose is marked when a candidate is flagged singular, has no free slot of its label, or
    two candidates are within ``coincide`` rad in every joint (modulo 2 pi): there the scalar
    pipeline flags or merges solutions, which the batch pipeline does not.

    A toy scalar solver with one branch and a flagged candidate for the second pose:

    >>> import numpy as np
    >>> def solve(consts, T):
    ...     return [([float(T[0, 3])], {"b": "1"}, "singular" if T[0, 3] > 1 else None)], None
    >>> T = np.stack([np.eye(4), np.eye(4)]); T[1, 0, 3] = 2.0
    >>> values, valid = np.full((2, 1, 1), np.nan), np.zeros((2, 1), dtype=bool)
    >>> redo_scalar(solve, None, T, values, valid, np.array([True, True]), [{"b": "1"}]).tolist()
    [False, True]
    >>> values[:, 0, 0].tolist(), valid[:, 0].tolist()
    ([0.0, 2.0], [True, True])
    """
    slot = {tuple(sorted(b.items())): i for i, b in enumerate(labels)}
    marked = np.zeros(len(T), dtype=bool)
    for n in np.flatnonzero(redo).tolist():
        values[n], valid[n] = np.nan, False
        cands = solve(consts, T[n])[0]
        for q, branch, sing in cands:
            i = slot.get(tuple(sorted(branch.items())))
            marked[n] |= sing is not None or i is None or bool(valid[n, i])
            if i is not None and not valid[n, i]:
                values[n, i] = q
                valid[n, i] = True
        if len(cands) > 1:
            v = np.array([c[0] for c in cands])
            gap = np.abs(np.remainder(v[:, None, :] - v[None, :, :] + np.pi, 2 * np.pi) - np.pi).max(axis=2)
            marked[n] |= bool((gap[np.triu_indices(len(v), 1)] < coincide).any())
    return marked
