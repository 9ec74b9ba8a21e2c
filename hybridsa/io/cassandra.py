"""Read Cassandra ``.pomdp`` files into hybridsa models (and find the project's bundled files).

A standard POMDP has a hidden state, an action and an observation.  In hybridsa's terms
(:mod:`hybridsa.models.pomdp`) that is a model with **one observable state** ``s = 0``, hidden
``x`` = the file's state and observation ``o`` = the file's observation:
``T[0, x, a, 0, x'] = T(x' | x, a)``, ``O[a, 0, x', o] = O(o | a, x')``, ``R[0, x, a] = R(x, a)``.

Two storage forms:

* :class:`~hybridsa.models.pomdp.TabularPOMDP` (dense), which the exact solvers and every dense
  code path understand; chosen by ``form="auto"`` while ``X * X * A <= 2**20`` (8 MB of T) and
  the joint (x', o) outcomes it prebuilds as Python tuples number at most 2**20 too (a uniform T
  and O over 512 states and observations would be 5 * 10^8 tuples);
* :class:`~hybridsa.models.sparse_pomdp.SparsePOMDP` (CSR) beyond that: the dense form's memory
  and construction time grow as X^2: a dense Tag (870 states) holds 3.8M T entries, while the
  842-state flat Tag of hybridsa.domains.tag has 10,359 non-zeros.

Memory is bounded before it is spent (:mod:`hybridsa.io.cassandra_limits`): the declared counts,
every wildcard / ``identity`` / ``uniform`` line (built as entries, never as a dense (S, S)
array) and an explicit ``form="dense"`` are priced first, and a file whose estimated peak
exceeds ``max_bytes`` (default :data:`~hybridsa.io.cassandra_limits.MAX_BYTES` = 4 GiB, a fixed
number so that a file reads the same on every machine) is refused with the line, the estimate
and the limit.  A 10^5-state file with a few entries per row stays well under it (~0.5 GiB).

Numbers must be finite (``nan``, ``-nan``, ``+inf``, ``1e400`` are refused with their line), and a
leading UTF-8 byte-order mark is ignored.

Example::

    pf = read_pomdp(bundled("tiger.pomdp"))
    pf.model, pf.prior(), pf.start
"""

from __future__ import annotations

from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np

from hybridsa.io.cassandra_limits import MAX_BYTES, dense_bytes, over
from hybridsa.io.cassandra_parser import parse_pomdp_text
from hybridsa.io.cassandra_resolve import DEFAULT_TOLERANCE, ResolvedPOMDP, resolve
from hybridsa.io.cassandra_tokens import CassandraFormatError
from hybridsa.types import Problem

DENSE_LIMIT = 2**20  # X * X * A entries of a dense T (and its outcome tuples); beyond, "auto" builds SparsePOMDP
FORMS = ("auto", "dense", "sparse")


@dataclass
class PomdpFile:
    """What a ``.pomdp`` file defines.

    Attributes:
        model: a TabularPOMDP (one observable state) or a SparsePOMDP.
        start: shape (X,), the initial distribution over hidden states.
        names: "hidden", "actions", "observations" label lists.
        values: "reward" or "cost" as declared (costs are already negated into rewards).
        arrays: the resolved sparse arrays (T (X*A, X), O (A*X, Z), R (X, A)).
    """

    model: object
    start: np.ndarray
    names: dict
    values: str
    arrays: ResolvedPOMDP

    def prior(self):
        """The start distribution as a belief bound to ``model`` (dense or sparse categorical)."""
        from hybridsa.models.sparse_pomdp import SparsePOMDP

        if isinstance(self.model, SparsePOMDP):
            from hybridsa.beliefs.sparse_categorical import SparseCategoricalBelief

            return SparseCategoricalBelief.from_probs(self.start, self.model)
        from hybridsa.beliefs.categorical import CategoricalBelief

        return CategoricalBelief(self.start, self.model)


def _outcomes(res: ResolvedPOMDP) -> int:
    """Non-zero (x', o) step results over all (x, a) rows: the tuples TabularPOMDP prebuilds."""
    X, A = res.R.shape
    return int(np.diff(res.O.indptr)[(res.T.tocoo().row % A) * X + res.T.indices].sum())


def _check_dense(res: ResolvedPOMDP, outcomes: int, max_bytes: int, source: str) -> None:
    """Refuse ``form="dense"`` when the dense TabularPOMDP would exceed ``max_bytes``."""
    X, A = res.R.shape
    Z = res.O.shape[1]
    msg = over(
        f"form='dense' ({X} states, {A} actions, {Z} observations: T has {X * X * A} cells)",
        dense_bytes(X, A, Z, outcomes),
        max_bytes,
        "use form='sparse' (or 'auto')",
    )
    if msg:
        raise CassandraFormatError(msg, source=source)


def build_model(
    res: ResolvedPOMDP, form: str = "auto", terminal_states=None, max_bytes: int = MAX_BYTES, source: str = ""
):
    """A model from resolved arrays.

    Args:
        res: the resolved file.
        form: "auto", "dense" (TabularPOMDP) or "sparse" (SparsePOMDP).
        terminal_states: optional state names or indices that end an episode (sparse form only;
            the file format itself has no terminal states).
        max_bytes: the memory limit an explicit ``form="dense"`` is checked against ("auto" goes
            dense only below :data:`DENSE_LIMIT`).

    Raises:
        CassandraFormatError: ``form="dense"`` would need more than ``max_bytes``.
    """
    from hybridsa.models.pomdp import TabularPOMDP
    from hybridsa.models.sparse_pomdp import SparsePOMDP

    if form not in FORMS:
        raise ValueError(f"form must be one of {FORMS}, got {form!r}")
    X, A = res.R.shape
    Z = res.O.shape[1]
    term = None
    if terminal_states is not None:
        term = np.zeros(X, dtype=bool)
        index = {n: j for j, n in enumerate(res.names["hidden"])}
        for t in terminal_states:
            j = index.get(t, t) if isinstance(t, str) else int(t)
            if not isinstance(j, int) or not 0 <= j < X:
                raise ValueError(f"terminal state {t!r} is not a state of this file")
            term[j] = True
    outcomes = _outcomes(res) if form != "sparse" else 0
    if form == "auto":
        form = "dense" if X * X * A <= DENSE_LIMIT and outcomes <= DENSE_LIMIT and term is None else "sparse"
    if form == "dense":
        if term is not None:
            raise ValueError("terminal_states needs form='sparse' (TabularPOMDP ends episodes on observable states)")
        _check_dense(res, outcomes, max_bytes, source)
        T = res.T.toarray().reshape(1, X, A, 1, X)
        O = res.O.toarray().reshape(A, 1, X, Z)
        return TabularPOMDP(T, res.R.reshape(1, X, A), O, discount=res.discount, names=res.names)
    return SparsePOMDP(res.T, res.R, res.O, discount=res.discount, terminal_hidden=term, names=res.names)


def parse_pomdp(
    text: str,
    tolerance: float = DEFAULT_TOLERANCE,
    form: str = "auto",
    source: str = "",
    terminal_states=None,
    max_bytes: int = MAX_BYTES,
) -> PomdpFile:
    """Parse ``.pomdp`` text.

    Args:
        text: the file contents.
        tolerance: rows within this of 1 are renormalised with a warning (pomdp-solve's 1e-5 by
            default); rows further off raise.
        form: "auto", "dense" or "sparse" (see the module docstring).
        source: a label for messages.
        terminal_states: see :func:`build_model`.
        max_bytes: the limit of the reader's estimated peak memory (see the module docstring).

    Raises:
        CassandraFormatError: naming the line (and quoting it) of the first problem.
    """
    res = resolve(parse_pomdp_text(text, source, max_bytes), tolerance)
    model = build_model(res, form, terminal_states, max_bytes, source)
    return PomdpFile(model, res.start, res.names, res.values, res)


def read_pomdp(
    path, tolerance: float = DEFAULT_TOLERANCE, form: str = "auto", terminal_states=None, max_bytes: int = MAX_BYTES
) -> PomdpFile:
    """Read a ``.pomdp`` file as UTF-8 (see :func:`parse_pomdp`)."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as err:
        raise CassandraFormatError(f"not a UTF-8 text file ({err})", source=str(path)) from err
    return parse_pomdp(text, tolerance, form, str(path), terminal_states, max_bytes)


def bundled(name: str) -> Path:
    """Path of a ``.pomdp`` file shipped in ``hybridsa/domains/data`` (e.g. "tiger.pomdp")."""
    p = Path(str(resources.files("hybridsa.domains") / "data" / name))
    if not p.is_file():
        raise FileNotFoundError(f"no bundled POMDP file {name!r} in {p.parent}")
    return p


def _file_path(path: str) -> Path:
    """A ``make_file_problem`` path: ``"bundled:NAME"`` is a file of hybridsa/domains/data, anything else a path."""
    return bundled(path.split(":", 1)[1]) if str(path).startswith("bundled:") else Path(path)


def check_file_inputs(path, form: str = "auto", tolerance: float = DEFAULT_TOLERANCE, **_) -> tuple[str, str] | None:
    """``make_file_problem``'s inputs checked before a run: ``("path", why)`` when the file is missing, unreadable or
    malformed (the reader's message names the file and the line), else None.

    The file is read in full (a few seconds for the largest published files), so that a malformed one is refused
    before any run directory is written.
    """
    try:
        p = _file_path(str(path))
    except FileNotFoundError as err:
        return "path", str(err)
    if not p.is_file():
        full = "" if p.is_absolute() else f" ({p.resolve()})"  # a relative path is read from the working directory
        return "path", f"no such .pomdp file: {path}{full}"
    try:
        read_pomdp(p, tolerance, form)
    except (OSError, ValueError) as err:  # CassandraFormatError and ModelError are ValueErrors
        return "path", str(err)
    return None


def make_file_problem(
    path: str,
    max_steps: int = 100,
    form: str = "auto",
    tolerance: float = DEFAULT_TOLERANCE,
    finite_horizon: bool = False,
) -> Problem:
    """A Problem from a ``.pomdp`` file: the start distribution is the prior and draws the true state.

    Args:
        path: a file path, or ``"bundled:NAME"`` for a file in hybridsa/domains/data.
        max_steps: episode cut-off (file POMDPs are continuing; reaching it is no failure).
    """
    p = _file_path(path)
    pf = read_pomdp(p, tolerance, form)
    cum = np.cumsum(pf.start)
    cum[-1] = 1.0
    return Problem(
        name=p.stem,
        model=pf.model,
        prior=pf.prior(),
        initial_state=0,
        sample_hidden=lambda rng: int(np.searchsorted(cum, rng.random(), side="right")),
        max_steps=max_steps,
        timeout_is_failure=False,
        finite_horizon=finite_horizon,
        info={"file": str(p), "states": len(pf.start)},
    )


make_file_problem.check_inputs = check_file_inputs  # hybridsa.runs.validate.check_domain calls it before a run
