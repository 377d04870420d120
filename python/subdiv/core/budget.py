"""Budgets: how much memory a computation may allocate, and how much time and size exact
(symbolic) work may take. Every layer asks this module (refinement, matrices, the fractal
report, limit tables, surfaces, the command line and the web service); the errors are
:class:`~subdiv.core.errors.MemoryBudgetError` and
:class:`~subdiv.core.errors.SymbolicBudgetError`, both :class:`~subdiv.core.errors.BudgetError`.

Memory. :func:`check_allocation` refuses a request over the byte budget
(``memory_limit=``, ``--memory-limit MIB``; default :data:`DEFAULT_MEMORY_LIMIT`, 2 GiB or
the environment's ``SUBDIV_MEMORY_LIMIT`` in bytes, read when first used) or over what the
process can allocate now (:func:`machine_memory_bytes`: ``/proc/meminfo``, the cgroup
memory limit of a container, ``RLIMIT_AS``/``RLIMIT_DATA``), before anything is allocated.

Exact work.

Exact work on user masks can grow without bound: factorising a symbol with 256 distinct
square roots, or solving over the number field that six square roots generate, runs for
hours. Two budgets bound it:

* **time**: a command (``--symbolic-time-limit SECONDS``, default
  :data:`DEFAULT_SYMBOLIC_TIME_LIMIT`) or a web request runs its exact work under
  :func:`symbolic_time_limit`. The time spent inside :func:`symbolic` sections is counted;
  when it reaches the limit the running section is interrupted and
  :class:`~subdiv.core.errors.SymbolicBudgetError` names the limit, the section and how to
  allow more. Numeric work between sections (a joint spectral radius search, a refinement,
  a plot) has budgets of its own and is not counted.
* **size**: before an exact operation that is known to blow up with the number of distinct
  radicals (a factorisation) or with the degree of the number field the coefficients
  generate (solving in the parameters), :func:`check_symbolic_size` refuses it when the
  count is beyond what the time budget admits (:data:`RADICALS_PER_BUDGET`,
  :data:`FIELD_DEGREE_PER_BUDGET` per :data:`DEFAULT_SYMBOLIC_TIME_LIMIT` seconds, scaled
  with the limit). A refusal costs microseconds.

How the time budget stops work. sympy cannot be asked to stop, and a Python thread cannot
be killed, so the interruption is an exception raised *inside* the running thread at the
deadline: in the main thread by ``SIGALRM`` (``signal.setitimer``), in any other thread
(the web server's workers) by ``PyThreadState_SetAsyncExc`` from a timer thread. The
exception derives from :class:`BaseException`, so sympy's ``except Exception`` clauses
cannot swallow it, and it is re-raised every 50 ms until the section ends; the section
turns it into :class:`~subdiv.core.errors.SymbolicBudgetError`. Python delivers it between
two bytecodes, which in sympy's pure-Python polynomial code is within milliseconds.

Without :func:`symbolic_time_limit` (plain Python use) sections cost nothing and nothing
is interrupted; the size checks apply with the default budget.

Examples
--------
>>> import sympy
>>> from subdiv.core.budget import check_symbolic_size, symbolic, symbolic_time_limit
>>> with symbolic_time_limit(5):
...     with symbolic("adding two numbers"):
...         total = sympy.sqrt(2) + sympy.sqrt(3)
>>> check_symbolic_size([total], "factorising the sum")  # two radicals: admitted
>>> many = [sympy.sqrt(p) for p in sympy.primerange(2, 2000)]
>>> check_symbolic_size(many, "factorising the symbol")
Traceback (most recent call last):
...
subdiv.core.errors.SymbolicBudgetError: symbolic work over its 10 s budget: factorising \
the symbol needs 303 distinct radicals (at most 40 fit); run it under \
subdiv.core.budget.symbolic_time_limit(76) to allow more, or use fewer radicals
"""

from __future__ import annotations

import contextlib
import functools
import math
import numbers
import os
import signal
import sys
import threading
import time
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

from subdiv.core.errors import InvalidArgumentError, MemoryBudgetError, SymbolicBudgetError

__all__ = [
    "DEFAULT_MEMORY_LIMIT",
    "DEFAULT_SYMBOLIC_TIME_LIMIT",
    "FIELD_DEGREE_PER_BUDGET",
    "PYTHON_OPTION",
    "RADICALS_PER_BUDGET",
    "SMALL_ALLOCATION",
    "check_memory_limit",
    "check_symbolic_size",
    "check_time_limit",
    "field_degree_bound",
    "machine_memory_bytes",
    "radicals",
    "symbolic",
    "symbolic_time_limit",
]
# check_allocation is for the layers' own code (their public functions check the numbers
# they pass it), so it is not in __all__.

DEFAULT_SYMBOLIC_TIME_LIMIT = 10.0
"""Seconds of exact work a command may spend (``--symbolic-time-limit``)."""
RADICALS_PER_BUDGET = 40
"""Distinct radicals a factorisation may involve per :data:`DEFAULT_SYMBOLIC_TIME_LIMIT`
seconds of budget. sympy factorises with each radical as one more variable: 32 radicals
take 1-3 s, 64 about 11 s, 256 ran for over ten minutes."""
FIELD_DEGREE_PER_BUDGET = 32
"""Bound on the degree of the number field an exact solve may work over, per
:data:`DEFAULT_SYMBOLIC_TIME_LIMIT` seconds. The field of k square roots has degree up to
2^k: five (degree 32) take about 4 s, six ran past 20 s."""
DEFAULT_MEMORY_LIMIT: int
"""Default byte budget of one computation (2 GiB; env ``SUBDIV_MEMORY_LIMIT``, in bytes,
read when first used; an unusable value warns once and keeps 2 GiB)."""
PYTHON_OPTION = "subdiv.core.budget.symbolic_time_limit"
"""How the Python API raises the budget, named in messages outside the command line."""
_REPEAT = 0.05  # seconds between repeated interrupts while a section has not ended


class _Expired(BaseException):
    """Raised inside the running thread at the deadline (not an Exception: never swallowed)."""


@dataclass
class _Budget:
    seconds: float
    option: str | None
    noun: str
    spent: float = 0.0
    labels: list[str] = field(default_factory=list)
    armed: bool = False
    started: float = 0.0
    outermost: str = ""
    interrupt: _Interrupt | None = None


_local = threading.local()


def _current() -> _Budget | None:
    return getattr(_local, "budget", None)


def check_time_limit(seconds: Any, what: str = "the symbolic time limit") -> float:
    """A time limit in seconds: a positive finite number, else
    :class:`~subdiv.core.errors.InvalidArgumentError`.

    Examples
    --------
    >>> check_time_limit(2)
    2.0
    """
    if isinstance(seconds, bool) or not isinstance(seconds, int | float):
        raise InvalidArgumentError(f"{what} must be a number of seconds, got {seconds!r}")
    if not (math.isfinite(seconds) and seconds > 0):
        raise InvalidArgumentError(f"{what} must be a positive finite number of seconds, "
                                   f"got {seconds!r}")
    return float(seconds)


def _seconds_text(seconds: float) -> str:
    return f"{seconds:g}"


def _how_to_allow(budget: _Budget | None, seconds: float) -> str:
    """The end of a message: the option with the limit to pass, or the server's limit."""
    option = PYTHON_OPTION if budget is None else budget.option
    suggested = _seconds_text(max(math.ceil(seconds), 1))
    if option is None:
        limit = DEFAULT_SYMBOLIC_TIME_LIMIT if budget is None else budget.seconds
        return f"the server allows at most {_seconds_text(limit)} s"
    if option.startswith("-"):
        return f"pass {option} {suggested} to allow more"
    return f"run it under {option}({suggested}) to allow more"


@contextlib.contextmanager
def symbolic_time_limit(seconds: float | None = DEFAULT_SYMBOLIC_TIME_LIMIT, *,
                        option: str | None = PYTHON_OPTION,
                        noun: str = "symbolic work") -> Iterator[None]:
    """Run the :func:`symbolic` sections of the enclosed code under a time budget.

    Parameters
    ----------
    seconds : float or None
        Total seconds the sections may take together; None lifts the budget.
    option : str or None
        How a caller allows more, named in the error: a command-line flag such as
        ``"--symbolic-time-limit"``, a Python call (the default), or None for a server,
        whose message names only its limit.
    noun : str
        What the budget is called in messages (``"symbolic work"``).

    Examples
    --------
    >>> with symbolic_time_limit(1):
    ...     with symbolic("a quick sum"):
    ...         value = 1 + 1
    >>> value
    2
    """
    previous = _current()
    if previous is not None and previous.armed:  # inside a running section: it governs
        yield
        return
    budget = None if seconds is None else _Budget(check_time_limit(seconds), option, noun)
    _local.budget = budget
    try:
        yield
    except _Expired:  # escaped a section in the instant it ended: still a budget error
        raise _overrun(budget) from None
    finally:
        if budget is not None and budget.interrupt is not None:
            budget.interrupt.disarm()
        _local.budget = previous


def _overrun(budget: _Budget | None) -> SymbolicBudgetError:
    if budget is None:  # pragma: no cover - no budget, no interrupt
        return SymbolicBudgetError("symbolic work ran out of time")
    if budget.interrupt is not None:
        budget.interrupt.disarm()
    where = budget.labels[-1] if budget.labels else budget.outermost
    return SymbolicBudgetError(
        f"{budget.noun} exceeded its {_seconds_text(budget.seconds)} s budget while "
        f"{where}; {_how_to_allow(budget, 6 * budget.seconds)}",
        seconds=budget.seconds, what=where)


@contextlib.contextmanager
def symbolic(what: str) -> Iterator[None]:
    """A section of exact work, counted against the thread's :func:`symbolic_time_limit`.

    ``what`` says what the section does ("computing the symbol's factorisation"); the
    error names the innermost running section. Sections nest; only the outermost one
    arms the interrupt. Without a budget this costs almost nothing.

    Raises
    ------
    SymbolicBudgetError
        When the budget runs out while the section runs.

    Examples
    --------
    >>> with symbolic("nothing under a budget"):
    ...     pass
    """
    budget = _current()
    if budget is None:
        yield
        return
    budget.labels.append(what)
    if budget.armed:  # nested: the outer section's interrupt covers it
        try:
            yield
        except _Expired:
            raise _overrun(budget) from None
        finally:
            budget.labels.pop()
        return
    budget.outermost = what
    left = budget.seconds - budget.spent
    timer = _Interrupt(budget)
    try:
        if left <= 0:
            raise _Expired
        timer.arm(left)
        yield
    except _Expired:
        raise _overrun(budget) from None
    finally:
        timer.disarm()
        budget.labels.pop()


def _importing(frame: Any) -> bool:
    """Whether the thread stopped at ``frame`` is inside an ``import``.

    The interrupt waits until the import is done: an exception raised while a compiled
    extension (numpy's core, gmpy2) initialises leaves it half made, and Python refuses to
    load it again in that process ("cannot load module more than once per process").
    """
    while frame is not None:
        if frame.f_code.co_filename.startswith("<frozen importlib._bootstrap"):
            return True
        frame = frame.f_back
    return False


class _Interrupt:
    """Raises :class:`_Expired` in the arming thread after a delay, again every 50 ms
    (never inside an import: :func:`_importing`)."""

    def __init__(self, budget: _Budget) -> None:
        self.budget = budget
        self.lock = threading.Lock()
        self.main = threading.current_thread() is threading.main_thread()
        self.thread_id = threading.get_ident()
        self.previous: Any = None
        self.timer: threading.Timer | None = None
        self.injected = False
        self.active = False

    def arm(self, seconds: float) -> None:
        self.budget.started = time.monotonic()
        self.active = True
        self.budget.armed = True
        self.budget.interrupt = self
        if self.main:
            self.previous = signal.signal(signal.SIGALRM, self._on_alarm)
            signal.setitimer(signal.ITIMER_REAL, seconds, _REPEAT)
        else:
            self._start_timer(seconds)

    def _on_alarm(self, signum: int, frame: Any) -> None:
        if self.active and not _importing(frame):  # else the next alarm, 50 ms on
            raise _Expired

    def _start_timer(self, seconds: float) -> None:
        self.timer = threading.Timer(seconds, self._inject)
        self.timer.daemon = True
        self.timer.start()

    def _inject(self) -> None:
        import ctypes  # only a worker thread needs it: the command line starts without

        with self.lock:
            if not self.active:
                return
            if _importing(sys._current_frames().get(self.thread_id)):
                self._start_timer(_REPEAT)  # an import in progress: try again shortly
                return
            ctypes.pythonapi.PyThreadState_SetAsyncExc(ctypes.c_ulong(self.thread_id),
                                                       ctypes.py_object(_Expired))
            self.injected = True
            self._start_timer(_REPEAT)  # again, should the first be caught and dropped

    def disarm(self) -> None:
        """Stop the interrupt (idempotent); an exception still pending is withdrawn."""
        for _ in range(3):  # an interrupt delivered while disarming is absorbed here
            try:
                self._disarm()
                return
            except _Expired:
                continue

    def _disarm(self) -> None:
        if not self.active:
            return
        self.active = False
        if self.main:
            signal.setitimer(signal.ITIMER_REAL, 0)
            signal.signal(signal.SIGALRM, self.previous or signal.SIG_DFL)
        else:
            with self.lock:
                if self.timer is not None:
                    self.timer.cancel()
                if self.injected:  # withdraw one not yet delivered
                    import ctypes

                    ctypes.pythonapi.PyThreadState_SetAsyncExc(
                        ctypes.c_ulong(self.thread_id), None)
        self.budget.armed = False
        self.budget.interrupt = None
        self.budget.spent += time.monotonic() - self.budget.started


# size ---------------------------------------------------------------------------------

def _expressions(exprs: Any) -> list[Any]:
    """``exprs`` as a list of sympy expressions (numbers converted), else
    :class:`~subdiv.core.errors.InvalidArgumentError`."""
    import sympy

    if isinstance(exprs, str | bytes) or not isinstance(exprs, Iterable):
        raise InvalidArgumentError("exprs must be a sequence of sympy expressions, got "
                                   f"{type(exprs).__name__}")
    out = []
    for expr in exprs:
        if isinstance(expr, bool) or not isinstance(expr, sympy.Basic | int | Fraction):
            raise InvalidArgumentError("exprs must hold sympy expressions or exact numbers, "
                                       f"got {type(expr).__name__}")
        out.append(expr if isinstance(expr, sympy.Basic) else sympy.Rational(expr))
    return out


def radicals(exprs: Iterable[Any]) -> set[Any]:
    """The distinct radicals (powers with a fractional exponent, nested ones included) in
    sympy expressions.

    Examples
    --------
    >>> import sympy
    >>> sorted(map(str, radicals([sympy.sqrt(2 + sympy.sqrt(3)), sympy.sqrt(2) / 4])))
    ['sqrt(2)', 'sqrt(3)', 'sqrt(sqrt(3) + 2)']
    """
    import sympy

    found: set[Any] = set()
    for expr in _expressions(exprs):
        found |= {p for p in expr.atoms(sympy.Pow)
                  if p.exp.is_Rational and not p.exp.is_Integer}
    return found


def field_degree_bound(exprs: Iterable[Any], cap: int | None = None) -> int:
    """An upper bound on the degree over the rationals of the number field the
    expressions' radicals generate: the product of the radicals' root orders (a square root
    doubles it). With ``cap``, counting stops once the bound passes it.

    Examples
    --------
    >>> import sympy
    >>> field_degree_bound([sympy.sqrt(2) + sympy.sqrt(3), sympy.cbrt(5)])
    12
    """
    if cap is not None and (isinstance(cap, bool) or not isinstance(cap, int) or cap < 1):
        raise InvalidArgumentError(f"cap must be a positive integer or None, got {cap!r}")
    degree = 1
    for root in radicals(exprs):
        degree *= int(root.exp.q)
        if cap is not None and degree > cap:
            return degree
    return degree


def check_symbolic_size(exprs: Iterable[Any], what: str, *, field: bool = False) -> None:
    """Refuse, before it starts, exact work that would obviously exceed the time budget.

    Parameters
    ----------
    exprs : iterable of sympy expressions
        What the operation works on (a symbol, sub-mask sums, conditions).
    what : str
        The operation, for the message ("factorising the symbol").
    field : bool
        The operation works over the number field of the radicals (solving in the
        parameters): bound its degree (:data:`FIELD_DEGREE_PER_BUDGET`) as well as the
        number of radicals (:data:`RADICALS_PER_BUDGET`).

    Raises
    ------
    SymbolicBudgetError
        Naming the size, what the budget admits and the time limit that would admit it.

    Examples
    --------
    >>> import sympy
    >>> check_symbolic_size([sympy.sqrt(2) * sympy.Symbol("t")], "solving", field=True)
    """
    if not isinstance(what, str):
        raise InvalidArgumentError(f"what must be text, got {type(what).__name__}")
    budget = _current()
    seconds = DEFAULT_SYMBOLIC_TIME_LIMIT if budget is None else budget.seconds
    scale = seconds / DEFAULT_SYMBOLIC_TIME_LIMIT
    exprs = _expressions(exprs)
    found = radicals(exprs)
    cap = max(1, int(RADICALS_PER_BUDGET * scale))
    size, unit, per = len(found), "distinct radicals", RADICALS_PER_BUDGET
    if size <= cap and field:
        cap = max(2, int(FIELD_DEGREE_PER_BUDGET * scale))
        size = field_degree_bound(exprs)
        unit, per = "a number field of degree up to", FIELD_DEGREE_PER_BUDGET
    if size <= cap:
        return
    noun = "symbolic work" if budget is None else budget.noun
    shown = f"{size:,}" if size < 10**12 else f"about 2^{size.bit_length() - 1}"
    needed = DEFAULT_SYMBOLIC_TIME_LIMIT * size / per
    sized = (f"{shown} {unit}" if unit.startswith("distinct") else f"{unit} {shown}")
    raise SymbolicBudgetError(  # one line of at most about 200 characters
        f"{noun} over its {_seconds_text(seconds)} s budget: {what} needs {sized} (at "
        f"most {cap:,} fit); {_fewer_or_more(budget, min(needed, 1e9))}",
        seconds=seconds, what=what)


def _fewer_or_more(budget: _Budget | None, seconds: float) -> str:
    allow = _how_to_allow(budget, seconds)
    if budget is not None and budget.option is None:  # a server: only fewer helps
        return f"use fewer radicals ({allow})"
    return f"{allow}, or use fewer radicals"


# memory ---------------------------------------------------------------------------------

def _memory_limit_from_environment(default: int = 2 * 1024**3) -> int:
    """``SUBDIV_MEMORY_LIMIT`` in bytes (``2147483648`` or ``2e9``); an unusable value warns
    and gives ``default``, so a typo in the environment never stops ``import subdiv``."""
    text = os.environ.get("SUBDIV_MEMORY_LIMIT", "").strip()
    if not text:
        return default
    try:
        value = int(text) if text.isdigit() else float(text)
    except ValueError:
        value = float("nan")
    if not (value >= 1 and value < 2**63):  # also refuses nan and inf
        import warnings

        warnings.warn(f"SUBDIV_MEMORY_LIMIT={text[:40]!r} is not a positive number of bytes; "
                      f"using the default {default} (2 GiB)", RuntimeWarning, stacklevel=2)
        return default
    return int(value)


def _default_memory_limit() -> int:
    value = globals().get("DEFAULT_MEMORY_LIMIT")
    if value is None:
        value = globals()["DEFAULT_MEMORY_LIMIT"] = _memory_limit_from_environment()
    return value


def __getattr__(name: str) -> Any:
    # DEFAULT_MEMORY_LIMIT is read from the environment when first used, not at import:
    # commands that allocate nothing (``subdiv show``) never warn about an unusable value
    if name == "DEFAULT_MEMORY_LIMIT":
        return _default_memory_limit()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def check_memory_limit(limit: Any) -> int:
    """The byte budget: ``None`` gives :data:`DEFAULT_MEMORY_LIMIT`; else a positive int.

    Examples
    --------
    >>> check_memory_limit(2**20)
    1048576
    >>> check_memory_limit(None) == DEFAULT_MEMORY_LIMIT
    True
    """
    if limit is None:
        return _default_memory_limit()
    # numbers.Integral: int and numpy's integers, without importing numpy here
    if isinstance(limit, bool) or not isinstance(limit, numbers.Integral) or limit <= 0:
        raise InvalidArgumentError(
            f"memory_limit must be a positive number of bytes, got {limit!r}")
    return int(limit)


def _meminfo_bytes(*keys: str) -> int | None:
    """The sum of ``keys`` (kB lines) of ``/proc/meminfo``, or None where there is none."""
    try:
        with open("/proc/meminfo", encoding="ascii") as f:
            fields = dict(line.split(":", 1) for line in f if ":" in line)
        return sum(int(fields[k].split()[0]) * 1024 for k in keys)
    except (OSError, KeyError, ValueError, IndexError):
        return None


def _status_bytes(key: str) -> int:
    """A kB line of ``/proc/self/status`` (``VmSize``, ``VmData``) in bytes; 0 where absent."""
    try:
        with open("/proc/self/status", encoding="ascii") as f:
            for line in f:
                if line.startswith(key + ":"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    return 0


CGROUP_LIMIT_FILES = ("/sys/fs/cgroup/memory.max",  # cgroup v2
                      "/sys/fs/cgroup/memory/memory.limit_in_bytes")  # cgroup v1


@functools.lru_cache(maxsize=1)
def _physical_memory_bytes() -> int | None:
    """Memory plus swap of the machine, or the container's memory limit (cgroup) where that
    is smaller: the kernel kills a process past it instead of refusing an allocation. Read
    once: it does not change under a process."""
    physical = _meminfo_bytes("MemTotal", "SwapTotal")
    if physical is None and hasattr(os, "sysconf"):
        try:
            physical = os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
        except (OSError, ValueError):
            physical = None
    for name in CGROUP_LIMIT_FILES:
        try:
            with open(name, encoding="ascii") as f:
                text = f.read().strip()
        except OSError:
            continue
        if text.isdigit() and int(text) < 2**60:  # "max" or a huge number: no limit
            physical = min(physical, int(text)) if physical else int(text)
    return physical


SMALL_ALLOCATION = 64 * 2**20
"""Requests up to this many bytes skip :func:`machine_memory_bytes` (it reads ``/proc``):
an allocation the machine still refuses is a :class:`MemoryBudgetError` all the same."""


def machine_memory_bytes() -> int | None:
    """The most this process could allocate now, whatever ``memory_limit`` says: the
    machine's memory and swap (or the container's cgroup memory limit, if smaller), and
    what is left of the address-space and data limits (``RLIMIT_AS``, ``RLIMIT_DATA``) above
    what the process already maps. None where none of them is known.

    A refinement needing more is refused up front, on every backend, so that a huge
    ``memory_limit`` never lets a call grow until the machine refuses it part-way.

    Examples
    --------
    >>> cap = machine_memory_bytes()
    >>> cap is None or cap > 0
    True
    """
    caps = []
    physical = _physical_memory_bytes()
    if physical:
        caps.append(physical)
    try:
        import resource
    except ImportError:  # pragma: no cover - not on POSIX
        resource = None  # type: ignore[assignment]
    if resource is not None:
        for which, used in ((resource.RLIMIT_AS, "VmSize"), (resource.RLIMIT_DATA, "VmData")):
            soft = resource.getrlimit(which)[0]
            if soft != resource.RLIM_INFINITY and soft > 0:
                caps.append(max(0, soft - _status_bytes(used)))
    return min(caps) if caps else None


def check_allocation(need: int, limit: int | None, what: str,
                     hint: str = "use fewer levels or raise memory_limit",
                     detail: str = "") -> int:
    """Refuse ``need`` bytes over the budget ``limit`` (:func:`check_memory_limit`) or over
    what the machine can hold (:func:`machine_memory_bytes`), before anything is allocated;
    return the bytes left of the budget.

    Examples
    --------
    >>> check_allocation(2**20, 2**30, "a test")
    1072693248
    >>> check_allocation(2**31, 2**30, "the result")
    Traceback (most recent call last):
    ...
    subdiv.core.errors.MemoryBudgetError: the result, about 2,048 MiB, over the memory budget \
of 1,024 MiB; use fewer levels or raise memory_limit
    """
    budget = check_memory_limit(limit)
    if need > budget:
        raise MemoryBudgetError(f"{what}, about {need / 2**20:,.0f} MiB{detail}, over the "
                                f"memory budget of {budget / 2**20:,.0f} MiB; {hint}")
    machine = machine_memory_bytes() if need > SMALL_ALLOCATION else None
    if machine is not None and need > machine:
        raise MemoryBudgetError(
            f"{what}, about {need / 2**20:,.0f} MiB{detail}, more than this process can "
            f"allocate (about {machine / 2**20:,.0f} MiB: the machine's memory and the "
            "address-space limit), whatever memory_limit allows; use fewer levels")
    return min(budget, machine) - need if machine is not None else budget - need
