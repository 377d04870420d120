"""Tensor-product surfaces from any curve scheme: refinement, limit surface, meshes.

``subdiv.surface`` lifts every curve scheme of subdiv to quad nets (m, n, d): refinement
with a scheme (or a pair of schemes) in the two directions, each direction open or closed
(:func:`refine`); limit points, tangents and normals at the control points and the Hoelder
exponent of the surface (:func:`limit_surface`, :func:`surface_regularity`); and mesh files
(:func:`write_mesh`, :func:`read_net`; the ``mesh`` extra).

Examples
--------
>>> import numpy as np
>>> import subdiv.surface as surface
>>> net = surface.torus_net(8, 6)
>>> surface.refine(("wang-li-2018", "chaikin"), net, levels=1).shape  # doctest: +SKIP
"""

from __future__ import annotations

from .errors import MeshDependencyError, MeshError, NetError
from .refine import as_mask_pair, net_plans, refine, validate_net

__all__ = [
    "MeshDependencyError",
    "MeshError",
    "NetError",
    "as_mask_pair",
    "net_plans",
    "refine",
    "validate_net",
]
from .limit import LimitSurface, SurfaceRegularity, limit_surface, surface_regularity  # noqa: E402

__all__ += ["LimitSurface", "SurfaceRegularity", "limit_surface", "surface_regularity"]
