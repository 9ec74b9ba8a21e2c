"""How much memory a ``.pomdp`` file may make the reader allocate, estimated before allocating it.

A tiny file can ask for a huge model: ``states: 100000000`` is 18 bytes, and ``T: * uniform``
over 10^5 states is 10^10 entries.  So the reader prices every allocation that a declaration or
a wildcard line implies *before* making it, and refuses the file (a
:class:`~hybridsa.io.cassandra_tokens.CassandraFormatError` naming the line, the estimate and the
limit) when the estimate exceeds ``max_bytes``.

The limit is a fixed, documented number, :data:`MAX_BYTES` = 4 GiB, not a fraction of this
machine's memory: a file then reads (or is refused) the same way everywhere.  Pass
``max_bytes=`` to :func:`hybridsa.io.read_pomdp` to raise or lower it.

The prices are peak bytes measured with ``tracemalloc`` on this reader (parse, resolve and the
SparsePOMDP it builds), rounded up; the estimate only has to be right within a factor of ~2.
"""

from __future__ import annotations

MAX_BYTES = 4 * 2**30  #: default limit of the reader's estimated peak memory (4 GiB)

PER_NAME = 120  # one state/action/observation: its name string, list slot and index dict entry
PER_ROW = 100  # one (state, action) row: wipe table, sums, R, permutation, CSR and list indptrs
PER_ENTRY = 180  # one T/O assignment: parser arrays, resolve's sorted copies, the final CSR
DENSE_PER_T = 40  # one entry of a dense (X, A, X) T: the array, validation and sampler copies
DENSE_PER_O = 16  # one entry of a dense (A, X, Z) O
DENSE_PER_OUTCOME = 160  # one prebuilt (s', x', r, done, o) outcome tuple of TabularPOMDP


def gib(n: float) -> str:
    """``n`` bytes as a short human string (for messages)."""
    return f"{n / 2**30:.3g} GiB" if n >= 2**27 else f"{n / 2**20:.3g} MiB"


def model_bytes(S: int, A: int, Z: int, entries: int = 0) -> int:
    """Estimated peak bytes of reading a file with S states, A actions, Z observations.

    Args:
        entries: the T and O assignments made so far; a valid file has at least one per T row
            and one per O row, so at least ``2 * S * A`` are charged however few are given.
    """
    return PER_NAME * (S + A + Z) + PER_ROW * S * A + PER_ENTRY * max(entries, 2 * S * A)


def dense_bytes(X: int, A: int, Z: int, outcomes: int) -> int:
    """Estimated bytes of a dense TabularPOMDP with ``outcomes`` non-zero (x', o) results over all rows."""
    return DENSE_PER_T * X * X * A + DENSE_PER_O * A * X * Z + DENSE_PER_OUTCOME * outcomes


def over(what: str, estimate: int, max_bytes: int, hint: str = "") -> str | None:
    """The refusal message if ``estimate`` exceeds ``max_bytes``, else None."""
    if estimate <= max_bytes:
        return None
    return (
        f"{what} would need about {gib(estimate)}, over the reader's limit of {gib(max_bytes)} "
        f"(max_bytes){'; ' + hint if hint else ''}"
    )
