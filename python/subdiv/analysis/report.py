"""One report of what ``subdiv analyze`` prints: symbol, certificate, regularity, reproduction.

:meth:`subdiv.Scheme.analyze` returns it. Each part is the result of its own module, so
the report adds nothing to the mathematics; it puts the parts side by side, prints them as
the command line does and shows them as tables in a notebook.

Examples
--------
>>> from subdiv.core.catalog import scheme
>>> r = analyze(scheme("chaikin"))
>>> r.certificate.smoothness, r.regularity.alpha, r.reproduction.generation_degree
(1, 2.0, 2)
"""

from __future__ import annotations

import html
from dataclasses import dataclass

from subdiv.analysis.norms import Certificate, certify, check_lmax
from subdiv.analysis.regularity import Regularity, hoelder_regularity
from subdiv.analysis.reproduction import ReproductionReport, reproduction_report
from subdiv.analysis.symbols import SymbolAnalysis, analyse_symbol
from subdiv.core.convert import SchemeLike, as_scheme
from subdiv.core.display import Display, float_text

__all__ = ["SchemeReport", "analyze"]


@dataclass(frozen=True, repr=False)
class SchemeReport(Display):
    """The analyses of one scheme; a part is None where it does not apply.

    Attributes
    ----------
    label : str
        The scheme.
    symbol : SymbolAnalysis
        Sum rules, factor multiplicity, difference masks.
    certificate : Certificate or None
        The norm criterion (None while parameters are free).
    regularity : Regularity or None
        The Hoelder exponent (None while parameters are free or the sum rules fail).
    reproduction : ReproductionReport or None
        Generation and reproduction degrees (None when the sum rules fail).
    note : str
        Why a part is missing.
    """

    label: str
    symbol: SymbolAnalysis
    certificate: Certificate | None
    regularity: Regularity | None
    reproduction: ReproductionReport | None
    note: str = ""

    def _parts(self) -> list[Display | None]:
        return [self.symbol, self.certificate, self.regularity, self.reproduction]

    def __str__(self) -> str:
        lines = [self.label, str(self.symbol)]
        if self.certificate is not None:
            lines.append(str(self.certificate))
        if self.regularity is not None:
            lines.append(f"true smoothness: {self.regularity}")
        if self.note:
            lines.append(self.note)
        if self.reproduction is not None:
            lines.append(str(self.reproduction))
        return "\n".join(lines)

    def _display_summary(self) -> str:
        if not self.symbol.sum_rules_hold:
            return f"{self.label}: sum rules fail (not convergent)"
        bits = [f"{self.symbol.multiplicity} sum-rule factor(s)"]
        if self.certificate is not None and self.certificate.smoothness is not None:
            bits.append(f"certified C^{self.certificate.smoothness}")
        if self.regularity is not None and self.regularity.alpha is not None:
            bits.append(f"alpha={float_text(self.regularity.alpha, 6)}")
        return f"{self.label}: " + ", ".join(bits)

    def _display_title(self) -> str:
        return self.label

    def _display_body(self) -> str:
        body = [part._repr_html_() for part in self._parts() if part is not None]
        if self.note:
            body.append(f"<div>{html.escape(self.note)}</div>")
        return "".join(body)


def analyze(scheme: SchemeLike, lmax: int | None = None) -> SchemeReport:
    """Symbol analysis, norm certificate (L <= lmax), Hoelder regularity and reproduction.

    The same analyses, in the same order, as ``subdiv analyze``.

    Examples
    --------
    >>> r = analyze("four-point")
    >>> r.certificate is None, r.reproduction.reproduction_degree
    (True, 1)
    """
    s = as_scheme(scheme)
    lmax = check_lmax(lmax, s.arity)
    info = analyse_symbol(s.mask)
    cert = reg = None
    note = ""
    if s.parameters:
        note = (f"certificate and alpha: free parameter(s) {', '.join(s.parameters)}; bind "
                "them, or use one_parameter_ranges / regularity_sweep")
    elif info.sum_rules_hold:
        cert = certify(s.mask, lmax)
        reg = hoelder_regularity(s)
    rep = reproduction_report(s) if info.sum_rules_hold else None
    return SchemeReport(s.label, info, cert, reg, rep, note)
