"""Write the API reference pages (``docs/api/generated``) from :mod:`public`.

One page per public module: its docstring, an autosummary table of the names documented
there, links to the names it re-exports, and its submodules. One page per public name,
under its canonical path, rendered by autodoc and numpydoc (signature, parameters, returns,
raises, examples). Constants get their attribute docstring (the string literal after the
assignment) from the module that defines them. ``docs/conf.py`` calls
:func:`write_api_pages` before Sphinx reads the sources.
"""

from __future__ import annotations

import ast
import importlib
import importlib.util
import inspect
import itertools
import pkgutil
import sys
from pathlib import Path
from typing import Any

from public import Entry, Module, collect
from subdiv_docs import plain_text_docstring

DIRECTIVE = {"function": "autofunction", "class": "autoclass", "exception": "autoexception"}
MAX_VALUE_CHARS = 300


def module_page(name: str) -> str:
    """File stem of a module's page (object pages use the bare dotted name, and a module
    may share its name with a function: ``subdiv.fit.interpolate``)."""
    return f"module.{name}"


def _title(text: str, char: str = "=") -> str:
    return f"{text}\n{char * len(text)}\n"


def module_attribute_docs(module_name: str) -> dict[str, str]:
    """``name -> docstring`` of a module's attributes: the string literal that follows a
    module-level assignment (what Sphinx calls an attribute docstring). Stdlib only, so the
    documentation test runs without the ``docs`` extra."""
    spec = importlib.util.find_spec(module_name)
    if spec is None or not spec.origin or not spec.origin.endswith(".py"):
        return {}
    tree = ast.parse(Path(spec.origin).read_text(encoding="utf-8"))
    docs: dict[str, str] = {}
    body = tree.body
    for statement, following in itertools.pairwise(body):
        if not (isinstance(following, ast.Expr) and isinstance(following.value, ast.Constant)
                and isinstance(following.value.value, str)):
            continue
        if isinstance(statement, ast.Assign):
            targets = [t.id for t in statement.targets if isinstance(t, ast.Name)]
        elif isinstance(statement, ast.AnnAssign) and isinstance(statement.target, ast.Name):
            targets = [statement.target.id]
        else:
            continue
        for target in targets:
            docs[target] = inspect.cleandoc(following.value.value)
    return docs


def attribute_doc(entry: Entry) -> str:
    """The attribute docstring of a public constant, from the module that defines it."""
    import subdiv

    local = entry.name.rsplit(".", 1)[1]
    candidates = list(entry.exported_by)
    for info in pkgutil.walk_packages(subdiv.__path__, prefix="subdiv."):
        candidates.append(info.name)
    for module_name in candidates:
        module = sys.modules.get(module_name)
        if module is None or getattr(module, local, None) is not entry.obj:
            continue
        doc = module_attribute_docs(module.__name__).get(local)
        if doc:
            return doc
    return ""


def _value_text(obj: Any) -> str:
    text = repr(obj)
    if len(text) > MAX_VALUE_CHARS:
        text = f"<{type(obj).__name__} of {len(obj)} items>" if hasattr(obj, "__len__") \
            else text[:MAX_VALUE_CHARS] + " ..."
    return text.replace("\n", " ")


def object_page(entry: Entry) -> str:
    """The reST of one public name's page."""
    module, local = entry.name.rsplit(".", 1)
    out = [_title(entry.name), f".. currentmodule:: {module}\n"]
    if entry.kind == "data":
        doc_lines = attribute_doc(entry).splitlines()
        plain_text_docstring(doc_lines)
        doc = "\n".join(doc_lines)
        out.append(f".. py:data:: {local}\n   :value: {_value_text(entry.obj)}\n")
        if doc:
            out.append("\n".join("   " + line if line else "" for line in doc.splitlines()))
            out.append("")
    else:
        out.append(f".. {DIRECTIVE[entry.kind]}:: {local}")
        if entry.kind in ("class", "exception"):
            out.append("   :members:\n   :show-inheritance:")
        out.append("")
    others = [m for m in entry.exported_by if m != module]
    if others:
        links = ", ".join(f":doc:`{m} <{module_page(m)}>`" for m in others)
        out.append(f"Also exported by {links}.\n")
    return "\n".join(out) + "\n"


def module_text(page: Module, entries: dict[str, Entry], pages: set[str]) -> str:
    """The reST of one public module's page."""
    out = [_title(page.name)]
    index = "" if page.name not in entries else "   :no-index:\n"
    out.append(f".. automodule:: {page.name}\n   :no-members:\n{index}")
    out.append(f".. currentmodule:: {page.name}\n")
    code = [name for name in page.own if entries[name].kind != "data"]
    data = [name for name in page.own if entries[name].kind == "data"]
    if code:
        out.append(_title("Documented here", "-"))
        out.append(".. autosummary::\n   :nosignatures:\n")
        out.extend(f"   {name.rsplit('.', 1)[1]}" for name in code)
        out.append("")
    if data:  # autosummary would show the docstring of the value's type (int, tuple)
        out.append(_title("Constants", "-"))
        for name in data:
            lines = attribute_doc(entries[name]).split("\n\n")[0].splitlines()
            plain_text_docstring(lines)
            summary = " ".join(line.strip() for line in lines) or "(undocumented)"
            out.append(f"* :doc:`{name.rsplit('.', 1)[1]} <{name}>`: {summary}")
        out.append("")
    if page.own:
        out.append("\n.. toctree::\n   :hidden:\n")
        out.extend(f"   {name}" for name in page.own)
        out.append("")
    if page.links:
        out.append(_title("Also exported here", "-"))
        out.append("Names defined elsewhere that this module exports too:\n")
        for local, canonical in page.links:
            out.append(f"* :doc:`{local} <{canonical}>` (documented as ``{canonical}``)")
        out.append("")
    subs = [m for m in page.modules if module_page(m) in pages]
    if subs:
        out.append(_title("Modules", "-"))
        for sub in subs:
            first = (sys.modules[sub].__doc__ or "").strip().split("\n\n")[0]
            first = " ".join(first.split())
            out.append(f"* :doc:`{sub} <{module_page(sub)}>`: {first}")
        out.append("")
    return "\n".join(out) + "\n"


def _write(path: Path, text: str) -> None:
    """Write ``text`` unless the file already holds it (Sphinx rereads changed files)."""
    if not path.is_file() or path.read_text(encoding="utf-8") != text:
        path.write_text(text, encoding="utf-8")


def write_api_pages(folder: Path) -> tuple[dict[str, Module], dict[str, Entry]]:
    """Write every page into ``folder`` and ``folder/toc.inc``, the toctree of the module
    pages that ``docs/api/index.rst`` includes. Pages of names that are no longer public
    are removed; unchanged pages are left as they are, so a rebuild is incremental."""
    modules, entries = collect()
    folder.mkdir(parents=True, exist_ok=True)
    pages = {module_page(m) for m in modules}
    wanted: dict[str, str] = {}
    for page in modules.values():
        wanted[f"{module_page(page.name)}.rst"] = module_text(page, entries, pages)
    for entry in entries.values():
        wanted[f"{entry.name}.rst"] = object_page(entry)
    toc = [".. toctree::", "   :maxdepth: 1", ""]
    toc += [f"   generated/{module_page(m)}" for m in modules]
    wanted["toc.inc"] = "\n".join(toc) + "\n"
    for stale in folder.iterdir():
        if stale.is_file() and stale.suffix in (".rst", ".inc") and stale.name not in wanted:
            stale.unlink()
    for name, text in wanted.items():
        _write(folder / name, text)
    return modules, entries


if __name__ == "__main__":  # pragma: no cover
    importlib.import_module("subdiv")
    write_api_pages(Path(__file__).resolve().parent / "generated")
