"""Files of the GQR reasoner: composition and converse tables, constraint networks (read and write).

GQR names base relations its own way (RCC-8 ``DC``…``NTPPI``, RCC-5 ``DC``/``PP``/``PPC``, Allen
``<``/``>``/``=``); everything returned here uses the catalogue symbols of
:mod:`activitykg.families` instead, so tables read from GQR compare directly with ours.

Formats (one item per line, blank lines ignored):

* composition ``A : B :: ( r1 r2 … )`` — x A y ∧ y B z ⇒ x (r1 ∨ r2 ∨ …) z;
* converse ``A :: B``;
* a set of relations (a subalgebra such as ``hornalg``) ``( r1 r2 … )``, one relation per line;
* weights of base relations ``A w``;
* networks, see :func:`read_networks`.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from pathlib import Path

from activitykg.errors import ActivityKGError
from activitykg.grounding.calculi.algebra import Calculus, CalculusError
from activitykg.grounding.calculi.network import Network


class GQRFormatError(ActivityKGError, ValueError):
    """A GQR table or network file is malformed; the message names the file, the line and what was expected."""

    def __init__(self, path: str | Path, line: int | None, problem: str) -> None:
        self.path = str(path)
        self.line = line
        where = f"{path}:{line}" if line is not None else str(path)
        super().__init__(f"{where}: {problem}")


#: GQR's names of base relations, per catalogue family, mapped to catalogue symbols.
GQR_NAMES: dict[str, dict[str, str]] = {
    "rcc8": {"DC": "dc", "EC": "ec", "PO": "po", "EQ": "eq",
             "TPP": "tpp", "NTPP": "ntpp", "TPPI": "tppi", "NTPPI": "ntppi"},
    "rcc5": {"DC": "dr", "PO": "po", "=": "eq", "PP": "pp", "PPC": "ppi"},
    "allen": {"<": "b", ">": "bi", "=": "eq", "m": "m", "mi": "mi", "o": "o", "oi": "oi",
              "s": "s", "si": "si", "d": "d", "di": "di", "f": "f", "fi": "fi"},
    "point": {"<": "<", "=": "=", ">": ">"},
}


def gqr_names(family: str) -> dict[str, str]:
    """GQR name → catalogue symbol for ``family`` ("rcc8", "rcc5", "allen", "point")."""
    try:
        return GQR_NAMES[family]
    except KeyError:
        raise CalculusError(f"GQR has no calculus for family {family!r} (known: {', '.join(GQR_NAMES)})") from None


def catalogue_to_gqr(family: str) -> dict[str, str]:
    """Catalogue symbol → GQR name for ``family`` (the inverse of :func:`gqr_names`)."""
    return {symbol: name for name, symbol in gqr_names(family).items()}


def _symbol(names: dict[str, str], token: str, path: Path, line: int, family: str) -> str:
    try:
        return names[token]
    except KeyError:
        raise GQRFormatError(
            path, line, f"{token!r} is not a base relation of GQR's {family} calculus "
            f"(expected one of {' '.join(names)})") from None


def _content_lines(path: Path) -> list[tuple[int, str]]:
    """(1-based line number, stripped text) of the non-blank lines of a file."""
    try:
        text = Path(path).read_text(encoding="ascii")
    except FileNotFoundError:
        raise GQRFormatError(path, None, "file not found") from None
    except UnicodeDecodeError as exc:
        raise GQRFormatError(path, None, f"not an ASCII text file ({exc.reason} at byte {exc.start})") from None
    return [(n, line.strip()) for n, line in enumerate(text.splitlines(), start=1) if line.strip()]


#: Tokens of a line: parentheses on their own (GQR lets them touch the names), and words.
_TOKENS = re.compile(r"[()]|[^\s()]+")


def _relation_set(tokens: list[str], names: dict[str, str], path: Path, line: int, family: str) -> frozenset[str]:
    """Parse the tokens of ``( r1 r2 … )`` into catalogue symbols."""
    if len(tokens) < 2 or tokens[0] != "(" or tokens[-1] != ")":
        raise GQRFormatError(path, line, f"expected a relation '( r1 r2 ... )', found {' '.join(tokens)!r}")
    return frozenset(_symbol(names, t, path, line, family) for t in tokens[1:-1])


def read_composition(path: Path, family: str) -> dict[tuple[str, str], frozenset[str]]:
    """Read a GQR composition table: ``(a, b) → {c, …}`` with x a y ∧ y b z ⇒ x (∨ c) z, catalogue symbols.

    Every pair of base relations must appear exactly once; a missing or repeated pair, an unknown
    relation name or a malformed line raises :class:`GQRFormatError` naming the file and line.
    """
    path = Path(path)
    names = gqr_names(family)
    table: dict[tuple[str, str], frozenset[str]] = {}
    for number, text in _content_lines(path):
        head, sep, tail = text.partition("::")
        left = head.split(":")
        if not sep or len(left) != 2:
            raise GQRFormatError(path, number, f"expected 'A : B :: ( r1 r2 ... )', found {text!r}")
        a, b = (_symbol(names, t.strip(), path, number, family) for t in left)
        if (a, b) in table:
            raise GQRFormatError(path, number, f"composition {left[0].strip()} : {left[1].strip()} given twice")
        table[a, b] = _relation_set(_TOKENS.findall(tail), names, path, number, family)
    missing = [f"{a} : {b}" for a in names.values() for b in names.values() if (a, b) not in table]
    if missing:
        raise GQRFormatError(path, None, f"composition table lacks {len(missing)} pair(s), e.g. {missing[0]} "
                             f"(catalogue symbols; expected all {len(names) ** 2})")
    return table


def read_converse(path: Path, family: str) -> dict[str, str]:
    """Read a GQR converse table ``A :: B`` into ``{a: converse(a)}`` (catalogue symbols), one per base relation."""
    path = Path(path)
    names = gqr_names(family)
    table: dict[str, str] = {}
    for number, text in _content_lines(path):
        parts = text.split("::")
        if len(parts) != 2 or not parts[0].strip() or not parts[1].strip():
            raise GQRFormatError(path, number, f"expected 'A :: B', found {text!r}")
        a, b = (_symbol(names, t.strip(), path, number, family) for t in parts)
        if a in table:
            raise GQRFormatError(path, number, f"converse of {parts[0].strip()} given twice")
        table[a] = b
    missing = sorted(set(names.values()) - set(table))
    if missing:
        raise GQRFormatError(path, None, f"converse table lacks {', '.join(missing)} (catalogue symbols)")
    return table


def read_relations(path: Path, family: str) -> set[frozenset[str]]:
    """Read a GQR set of relations (``hornalg``, ``allalg``…): one ``( r1 r2 … )`` per line, catalogue symbols.

    ``#`` starts a comment line. A malformed line or unknown name raises :class:`GQRFormatError`.
    """
    path = Path(path)
    names = gqr_names(family)
    return {_relation_set(_TOKENS.findall(text), names, path, number, family)
            for number, text in _content_lines(path) if not text.startswith("#")}


def read_weights(path: Path, family: str) -> dict[str, int]:
    """Read GQR's weights of base relations (``A w`` per line) into ``{symbol: w}``, one per base relation."""
    path = Path(path)
    names = gqr_names(family)
    weights: dict[str, int] = {}
    for number, text in _content_lines(path):
        parts = text.split()
        if len(parts) != 2 or not parts[1].isdigit():
            raise GQRFormatError(path, number, f"expected 'A weight' (a whole number), found {text!r}")
        weights[_symbol(names, parts[0], path, number, family)] = int(parts[1])
    missing = sorted(set(names.values()) - set(weights))
    if missing:
        raise GQRFormatError(path, None, f"weights lack {', '.join(missing)} (catalogue symbols)")
    return weights


# --- networks ---------------------------------------------------------------------------------------
#
# A file holds networks one after the other: a header line ``<max node index> [#comment]``, one
# line ``i j ( R1 R2 … )`` per constraint (``i R j``), and ``.``.


def _network_header(path: Path, number: int, text: str) -> tuple[int, str]:
    size_text, _, comment = text.partition(" ")
    if not size_text.isdigit():
        raise GQRFormatError(path, number, f"expected a network header '<max node index> #comment', found {text!r}")
    return int(size_text) + 1, comment.strip()


def read_networks(path: Path, calculus: Calculus) -> list[Network]:
    """Every network of a GQR file, in file order; nodes are the integers ``0 … max``.

    Each constraint's ``origin`` is ``"FILE:LINE"``, so conflicts name the lines they come from;
    ``Network.name`` is the header after the node count (its ``#`` comment).
    """
    path = Path(path)
    names = gqr_names(calculus.family)
    networks: list[Network] = []
    network: Network | None = None
    opened = 0
    for number, text in _content_lines(path):
        if network is None:
            size, comment = _network_header(path, number, text.replace("\t", " "))
            network = Network(calculus, range(size), name=comment)
            opened = number
        elif text == ".":
            networks.append(network)
            network = None
        else:
            tokens = _TOKENS.findall(text)
            if len(tokens) < 3 or not tokens[0].isdigit() or not tokens[1].isdigit():
                raise GQRFormatError(path, number, f"expected a constraint 'i j ( R1 R2 ... )' or '.', found {text!r}")
            i, j = int(tokens[0]), int(tokens[1])
            if max(i, j) >= len(network):
                raise GQRFormatError(path, number, f"node {max(i, j)} is beyond the header's maximum "
                                     f"node index {len(network) - 1} (line {opened})")
            symbols = _relation_set(tokens[2:], names, path, number, calculus.family)
            network.add(i, j, calculus.relation(symbols), origin=f"{path}:{number}")
    if network is not None:
        raise GQRFormatError(path, opened, "network is not closed by a line '.' before the end of the file")
    if not networks:
        raise GQRFormatError(path, None, "holds no network (expected a header line '<max node index> #comment', "
                             "lines 'i j ( R1 R2 ... )' and a line '.')")
    return networks


def format_network(network: Network) -> str:
    """One network in GQR's format: nodes by position, one line per constraint, in order."""
    to_gqr = catalogue_to_gqr(network.calculus.family)
    lines = [f"{len(network) - 1} {network.name}".rstrip()]
    for c in network.constraints:
        relation = " ".join(to_gqr[s] for s in network.calculus.symbols_of(c.relation))
        lines.append(f"{network.index(c.source)} {network.index(c.target)} ( {relation} )")
    return "\n".join([*lines, "."]) + "\n"


def write_networks(networks: Iterable[Network], path: Path) -> None:
    """Write networks to a GQR file, blank lines between them (see :func:`format_network`)."""
    Path(path).write_text("\n".join(format_network(n) for n in networks), encoding="ascii")
