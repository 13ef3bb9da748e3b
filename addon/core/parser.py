"""Equation syntax of the SURFER/jsurf gallery (docs/interface.md, "Equation syntax").

Parses text into a small AST without ever evaluating user text as Python. Work is bounded
before it is done: source length, nesting depth and node count while parsing, then the total
degree (``MAX_DEGREE``) and an expansion cost estimate in :mod:`.polynomial`.
"""

import math
import re
from dataclasses import dataclass
from fractions import Fraction

MAX_DEGREE = 24
MAX_SOURCE_LENGTH = 65536
MAX_NESTING = 64
MAX_NODES = 20000
MAX_EXPONENT = 4096

VARIABLES = ("x", "y", "z")
CONSTANTS = {"pi": math.pi, "e": math.e}
FUNCTIONS = {
    "sqrt": math.sqrt,
    "sin": math.sin,
    "cos": math.cos,
    "tan": math.tan,
    "exp": math.exp,
    "log": math.log,
}


class EquationError(ValueError):
    """Bad input, with the 1-based column where it was found (0 when it concerns the whole)."""

    def __init__(self, message, column=0):
        self.message = message
        self.column = column
        super().__init__(f"column {column}: {message}" if column else message)


@dataclass(frozen=True)
class Num:
    value: Fraction
    col: int


@dataclass(frozen=True)
class Name:
    """A variable (x, y, z), a constant (pi, e) or a parameter."""

    name: str
    col: int


@dataclass(frozen=True)
class Unary:
    op: str
    arg: object
    col: int


@dataclass(frozen=True)
class Binary:
    op: str
    left: object
    right: object
    col: int


@dataclass(frozen=True)
class Call:
    func: str
    arg: object
    col: int


_TOKEN = re.compile(
    r"\s*(?:(?P<num>(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)|(?P<name>[A-Za-z_][A-Za-z0-9_]*)"
    r"|(?P<op>\*\*|[-+*/^()]))"
)


def tokenize(text):
    tokens, pos = [], 0
    while pos < len(text):
        if text[pos:].strip() == "":
            break
        m = _TOKEN.match(text, pos)
        if not m:
            col = pos + len(text[pos:]) - len(text[pos:].lstrip()) + 1
            raise EquationError(f"unexpected character {text[col - 1]!r}", col)
        kind = m.lastgroup
        col = m.start(kind) + 1
        tokens.append((kind, m.group(kind), col))
        pos = m.end()
    tokens.append(("end", "", len(text) + 1))
    return tokens


class _Parser:
    def __init__(self, text):
        self.tokens = tokenize(text)
        self.i = 0
        self.depth = 0
        self.nodes = 0

    def peek(self):
        return self.tokens[self.i]

    def take(self):
        tok = self.tokens[self.i]
        self.i += 1
        return tok

    def node(self, cls, *args):
        self.nodes += 1
        if self.nodes > MAX_NODES:
            raise EquationError(f"equation too long (more than {MAX_NODES} terms and operators)")
        return cls(*args)

    def enter(self, col):
        self.depth += 1
        if self.depth > MAX_NESTING:
            raise EquationError(f"nesting deeper than {MAX_NESTING} levels", col)

    def expect(self, value):
        kind, text, col = self.take()
        if text != value:
            found = "end of equation" if kind == "end" else repr(text)
            raise EquationError(f"expected {value!r}, found {found}", col)

    def expr(self):
        left = self.term()
        while self.peek()[1] in ("+", "-"):
            _, op, col = self.take()
            left = self.node(Binary, op, left, self.term(), col)
        return left

    def term(self):
        left = self.unary()
        while self.peek()[1] in ("*", "/"):
            _, op, col = self.take()
            left = self.node(Binary, op, left, self.unary(), col)
        return left

    def unary(self):
        kind, text, col = self.peek()
        if kind == "op" and text in ("+", "-"):
            self.take()
            self.enter(col)
            arg = self.unary()
            self.depth -= 1
            return self.node(Unary, text, arg, col)
        return self.power()

    def power(self):
        base = self.atom()
        kind, text, col = self.peek()
        if kind == "op" and text in ("^", "**"):
            self.take()
            self.enter(col)
            exponent = self.unary()
            self.depth -= 1
            return self.node(Binary, "^", base, exponent, col)
        return base

    def atom(self):
        kind, text, col = self.take()
        if kind == "num":
            return self.node(Num, Fraction(text), col)
        if kind == "name":
            if text in FUNCTIONS:
                self.expect("(")
                self.enter(col)
                arg = self.expr()
                self.depth -= 1
                self.expect(")")
                return self.node(Call, text, arg, col)
            if self.peek()[1] == "(":
                raise EquationError(f"unknown function {text!r}", col)
            return self.node(Name, text, col)
        if text == "(":
            self.enter(col)
            inner = self.expr()
            self.depth -= 1
            self.expect(")")
            return inner
        found = "end of equation" if kind == "end" else repr(text)
        raise EquationError(f"expected a number, a name or '(', found {found}", col)


def parse(text):
    """Parse equation text into an AST. Raises EquationError for bad input."""
    if not isinstance(text, str):
        raise EquationError("equation must be text")
    if len(text) > MAX_SOURCE_LENGTH:
        raise EquationError(f"equation longer than {MAX_SOURCE_LENGTH} characters")
    if not text.strip():
        raise EquationError("equation is empty")
    parser = _Parser(text)
    tree = parser.expr()
    kind, tok, col = parser.peek()
    if kind != "end":
        raise EquationError(f"unexpected {tok!r}", col)
    return tree


def names_in(tree):
    """All names in the tree except x, y, z, pi and e: the equation's parameters."""
    found, stack = set(), [tree]
    while stack:
        node = stack.pop()
        if isinstance(node, Name):
            if node.name not in VARIABLES and node.name not in CONSTANTS:
                found.add(node.name)
        elif isinstance(node, Unary):
            stack.append(node.arg)
        elif isinstance(node, Call):
            stack.append(node.arg)
        elif isinstance(node, Binary):
            stack.extend((node.left, node.right))
    return found
