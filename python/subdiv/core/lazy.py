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
"""

from __future__ import annotations

import importlib
import importlib.util
from collections.abc import Callable, Mapping
from typing import Any

# Internal: the packages of subdiv call it for their own namespaces.
__all__: list[str] = []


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
