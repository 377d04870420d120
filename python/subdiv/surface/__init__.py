"""Tensor-product surfaces from any curve scheme: refinement, limit surface, meshes.

``subdiv.surface`` lifts every curve scheme of subdiv to quad nets (m, n, d): refinement
with a scheme (or a pair of schemes) in the two directions, each direction open or closed
(:func:`refine`); limit points, tangents and normals at the control points and the Hoelder
exponent of the surface (:func:`limit_surface`, :func:`surface_regularity`); mesh files
(:func:`write_mesh`; the ``mesh`` extra) and control-net files (:func:`read_net`,
:func:`write_net`). 3-D plots are in :mod:`subdiv.plotting.surface`; the theory and the
measurements in ``docs/surface.md``.

Examples
--------
>>> import subdiv.surface as surface
>>> from subdiv import scheme
>>> net = surface.torus_net(8, 6)
>>> surface.refine((scheme("wang-li-2018", t="1/2"), "chaikin"), net, levels=2).shape
(32, 24, 3)
>>> surface.surface_regularity((scheme("wang-li-2018", t="1/2"), "chaikin")).alpha
2.0
"""

from __future__ import annotations

from subdiv.core.lazy import lazy_exports
from subdiv.surface.errors import MeshDependencyError, MeshError, NetError
from subdiv.surface.limit import (
    LimitSurface,
    SurfaceRegularity,
    limit_surface,
    surface_regularity,
)
from subdiv.surface.mesh import MESH_FORMATS, grid_faces, vertex_normals, write_mesh
from subdiv.surface.nets import read_net, torus_net, write_net
from subdiv.surface.refine import as_mask_pair, net_plans, refine, validate_net

__all__ = [
    "MESH_FORMATS",
    "LimitSurface",
    "MeshDependencyError",
    "MeshError",
    "NetError",
    "SurfaceRegularity",
    "as_mask_pair",
    "grid_faces",
    "limit_surface",
    "net_plans",
    "read_net",
    "refine",
    "surface_regularity",
    "torus_net",
    "validate_net",
    "vertex_normals",
    "write_mesh",
    "write_net",
]

# submodules load on first use: `subdiv.surface.<module>` works without importing it
__getattr__, __dir__ = lazy_exports(__name__, globals(), {})
