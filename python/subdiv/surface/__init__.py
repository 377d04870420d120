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
>>> from subdiv import scheme as subdiv_scheme
>>> net = surface.torus_net(8, 6)
>>> surface.refine((subdiv_scheme("wang-li-2018", t="1/2"), "chaikin"), net, levels=2).shape
(32, 24, 3)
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
from .limit import LimitSurface, SurfaceRegularity, limit_surface, surface_regularity

__all__ += ["LimitSurface", "SurfaceRegularity", "limit_surface", "surface_regularity"]
from .mesh import MESH_FORMATS, grid_faces, vertex_normals, write_mesh  # noqa: E402
from .nets import read_net, torus_net, write_net  # noqa: E402

__all__ += ["MESH_FORMATS", "grid_faces", "read_net", "torus_net", "vertex_normals",
            "write_mesh", "write_net"]
