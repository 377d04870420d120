"""Packages whose public names load on first use (PEP 562), so that importing a package
costs nothing until a name is used: ``subdiv --help`` must not import sympy or numpy.

Examples
--------
>>> namespace = {}
>>> getattr_, dir_ = lazy_exports("demo", namespace, {"sqrt": ("math", "sqrt")})
>>> getattr_("sqrt")(9.0), "sqrt" in namespace, dir_()
(3.0, True, ['sqrt'])
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping
from typing import Any

# Internal: the packages of subdiv call it for their own namespaces.
__all__: list[str] = []


def lazy_exports(package: str, namespace: dict[str, Any],
                 public: Mapping[str, tuple[str, str | None]]
                 ) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """A package's ``__getattr__`` and ``__dir__`` for ``public``: name -> (module, attribute),
    attribute None for the module itself. A loaded name is stored in ``namespace`` (the
    package's ``globals()``), so later look-ups do not come back here.
    """

    def attribute_of_package(name: str) -> Any:
        try:
            module_name, attribute = public[name]
        except KeyError:
            raise AttributeError(f"module {package!r} has no attribute {name!r}") from None
        module = importlib.import_module(module_name)
        value = module if attribute is None else getattr(module, attribute)
        namespace[name] = value
        return value

    def names_of_package() -> list[str]:
        return sorted(set(namespace) | set(public))

    return attribute_of_package, names_of_package
