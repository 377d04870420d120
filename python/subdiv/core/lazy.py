"""Packages whose public names load on first use (PEP 562), so that importing a package
costs nothing until a name is used: ``subdiv --help`` must not import sympy or numpy.

A package's submodules are attributes too, imported when first touched: after
``import subdiv``, ``subdiv.io.read_points`` works without ``import subdiv.io``. ``dir()``
of such a package lists its public names and submodules, not its helpers (``Any``,
``annotations``).

Examples
--------
>>> namespace = {}
>>> getattr_, dir_ = lazy_exports("demo", namespace, {"sqrt": ("math", "sqrt")})
>>> getattr_("sqrt")(9.0), "sqrt" in namespace, dir_()
(3.0, True, ['sqrt'])
>>> import subdiv
>>> "analysis" in dir(subdiv) and "annotations" not in dir(subdiv)
True

The names each package loads on first use are one table, :data:`EXPORTS`: the package's
``__getattr__``, ``__dir__`` and ``__all__`` come from it (:func:`package_exports`,
:func:`public_names`), ``docs/api/public.py`` and ``tests/test_docs_imports.py`` read it.
It is data (module paths as text), so the core imports nothing of the layers it names.

>>> EXPORTS["subdiv"]["refine"]
('subdiv.refinement.refine', 'refine')
>>> "read_points" in public_names("subdiv.io")
True
"""

from __future__ import annotations

import importlib
import importlib.util
from collections.abc import Callable, Mapping
from typing import Any

# Internal: the packages of subdiv call it for their own namespaces.
__all__: list[str] = []


def _from(module: str, *names: str) -> dict[str, tuple[str, str | None]]:
    return {name: (module, name) for name in names}


EXPORTS: dict[str, dict[str, tuple[str, str | None]]] = {
    "subdiv": {
        "plotting": ("subdiv.plotting", None),
        "fractal": ("subdiv.analysis.fractal", None),
        "shape": ("subdiv.analysis.shape", None),
        "surface": ("subdiv.surface", None),
        "data": ("subdiv.data", None),
        "catalogue_entries": ("subdiv.core.catalog", "entries"),
        "scheme_names": ("subdiv.core.catalog", "names"),
        **_from("subdiv.core.catalog", "scheme"),
        **_from("subdiv.core.mask", "Mask"),
        **_from("subdiv.core.scheme", "Scheme"),
        **_from("subdiv.data", "data_path"),
        **_from("subdiv.refinement.matrix", "subdivision_matrix"),
        **_from("subdiv.refinement.modes", "BOUNDARY_MODES"),
        **_from("subdiv.core.budget", "DEFAULT_MEMORY_LIMIT"),
        **_from("subdiv.refinement.refine", "refine", "rust_available"),
        **_from("subdiv.refinement.stencil", "StencilTable", "refinement_table"),
        **_from("subdiv.analysis.jsr", "JSRBudget", "JSRResult", "joint_spectral_radius"),
        **_from("subdiv.analysis.regularity", "hoelder_regularity", "regularity_grid",
                "regularity_ranges", "regularity_sweep"),
        **_from("subdiv.analysis.reproduction", "reproduction_report"),
        **_from("subdiv.checker", "verify"),
        **_from("subdiv.core.parse", "parse_assignment", "parse_expression", "parse_mask",
                "parse_rules"),
        **_from("subdiv.analysis.limit", "LimitError", "basic_limit_function", "limit_points",
                "limit_stencil", "limit_table", "project_to_limit"),
        **_from("subdiv.core.errors", "BoundaryError", "InvalidArgumentError",
                "InvalidPointsError", "MaskError", "MemoryBudgetError", "OutputBufferError",
                "ParameterError", "ParseError", "PointsFileError", "SchemeError",
                "SubdivError", "SubdivWarning", "UnknownSchemeError"),
    },
    "subdiv.analysis": {
        **_from("subdiv.analysis.errors", "AnalysisError", "LmaxError", "NotConvergentError",
                "RangeError"),
        **_from("subdiv.analysis.lmax", "DEFAULT_LMAX", "LMAX_CAP"),
        **_from("subdiv.analysis.norms", "Certificate", "Witness", "certify", "lstep_norm"),
        **_from("subdiv.analysis.ranges", "BRACKET", "BracketedInterval", "OneParameterRanges",
                "OrderRange", "one_parameter_ranges", "restrict_to_line"),
        **_from("subdiv.analysis.ranges_exact", "ExactInterval", "exact_l1_set"),
        **_from("subdiv.analysis.ranges_regions", "Polygon", "TwoParameterRegions",
                "two_parameter_regions"),
        **_from("subdiv.analysis.symbols", "SpecialValue", "SymbolAnalysis", "analyse_symbol",
                "difference_mask"),
    },
    "subdiv.io": {
        **_from("subdiv.io.formats", "FORMATS", "READ_FORMATS"),
        **_from("subdiv.io.points", "WRITE_OVERHEAD_BYTES", "column_names", "detect_format",
                "read_points", "read_polygon", "write_points"),
        **_from("subdiv.io.svg", "render_svg"),
    },
}
"""Package -> public name -> (module, attribute; None for the module itself): every name a
package loads on first use. A package not listed loads only its submodules lazily."""


def public_names(package: str) -> list[str]:
    """The names :data:`EXPORTS` gives ``package``, sorted (its ``__all__``, less any
    names the package defines itself)."""
    return sorted(EXPORTS.get(package, {}))


def package_exports(package: str, namespace: dict[str, Any]
                    ) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """:func:`lazy_exports` for ``package`` with its row of :data:`EXPORTS`."""
    return lazy_exports(package, namespace, EXPORTS.get(package, {}))


def lazy_exports(package: str, namespace: dict[str, Any],
                 public: Mapping[str, tuple[str, str | None]]
                 ) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """A package's ``__getattr__`` and ``__dir__`` for ``public``: name -> (module, attribute),
    attribute None for the module itself. Any other name that is a submodule of the package
    is imported. A loaded name is stored in ``namespace`` (the package's ``globals()``), so
    later look-ups do not come back here.

    ``__dir__`` gives the names in ``public``, in the package's ``__all__``, its submodules
    whose names do not start with ``_``, and the module's own ``__dunder__`` attributes.
    """

    def attribute_of_package(name: str) -> Any:
        if name in public:
            module_name, attribute = public[name]
            module = importlib.import_module(module_name)
            value = module if attribute is None else getattr(module, attribute)
        elif not name.startswith("__") and importlib.util.find_spec(f"{package}.{name}"):
            value = importlib.import_module(f"{package}.{name}")
        else:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        namespace[name] = value
        return value

    def names_of_package() -> list[str]:
        import pkgutil  # here: only dir() needs it, not every start

        found = set(public) | set(namespace.get("__all__", ()))
        found |= {n for n in namespace if n.startswith("__") and n.endswith("__")}
        for info in pkgutil.iter_modules(namespace.get("__path__", ())):
            if not info.name.startswith("_"):
                found.add(info.name)
        return sorted(found)

    return attribute_of_package, names_of_package
