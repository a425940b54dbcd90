r"""The mutation operators over the solutions' C++ and GLSL (tools/mutants/README.md).

A source file is tokenized well enough to skip comments, string and character literals and
preprocessor lines (#include, #version, #pragma: never mutated). Each operator looks at the
tokens of one line and proposes replacements of a span of that line; a mutant is the file with
exactly one such replacement. Everything is deterministic: files in name order, lines in order,
operators in OPERATORS' order, and within an operator the spans left to right.

Public: mutants_of_file(path_text, lang) -> [Mutant], functions_of(text) -> [(name, first, last)].
"""
import math
import re
from dataclasses import dataclass, field

# ---------------------------------------------------------------- tokens

TOKEN = re.compile(r"""
    (?P<ws>[ \t\r]+)
  | (?P<nl>\n)
  | (?P<lcomment>//[^\n]*)
  | (?P<bcomment>/\*.*?\*/)
  | (?P<string>"(?:\\.|[^"\\\n])*")
  | (?P<char>'(?:\\.|[^'\\\n])*')
  | (?P<number>(?:\d+\.\d*|\.\d+|\d+)(?:[eE][+-]?\d+)?[fFuUlL]*)
  | (?P<ident>[A-Za-z_]\w*)
  | (?P<op><<=|>>=|->|::|\+\+|--|<=|>=|==|!=|&&|\|\||\+=|-=|\*=|/=|%=|&=|\|=|\^=|<<|>>|[-+*/%<>=!&|^~?:;,.(){}\[\]])
  | (?P<other>.)
""", re.VERBOSE | re.DOTALL)


@dataclass
class Tok:
    kind: str   # number, ident, op, other
    text: str
    line: int   # 1-based
    col: int    # offset in its line
    end: int    # offset just past it in its line


def tokenize(text):
    """The code tokens of a file: no comments, strings, chars or preprocessor lines."""
    toks, line, line_start, at_line_start, skip_line = [], 1, 0, True, False
    for m in TOKEN.finditer(text):
        kind = m.lastgroup
        if kind == "nl":
            line, line_start, at_line_start, skip_line = line + 1, m.end(), True, False
            continue
        if kind == "ws":
            continue
        if at_line_start and m.group() == "#":
            skip_line = True  # a preprocessor line: #include, #version, #pragma, #define
        at_line_start = False
        if kind == "bcomment":
            nls = m.group().count("\n")
            if nls:
                line += nls
                line_start = m.start() + m.group().rfind("\n") + 1
            continue
        if skip_line or kind in ("lcomment", "string", "char"):
            continue
        toks.append(Tok(kind, m.group(), line, m.start() - line_start, m.end() - line_start))
    return toks


def matching(toks, k):
    """Index of the bracket closing toks[k] ((, [ or {), or None."""
    pairs = {"(": ")", "[": "]", "{": "}"}
    want, depth = pairs[toks[k].text], 0
    for j in range(k, len(toks)):
        t = toks[j].text
        if t == toks[k].text:
            depth += 1
        elif t == want:
            depth -= 1
            if depth == 0:
                return j
    return None


KEYWORDS = {"if", "for", "while", "switch", "return", "sizeof", "static_cast", "catch", "do", "else"}


def functions_of(text):
    """(name, first line, last line) of every named function definition: an identifier, its
    parenthesized parameters, perhaps const/noexcept, then a body in braces. Lambdas
    ([..](..) {..}) have no name and count as part of their function."""
    toks, out, k = tokenize(text), [], 0
    while k < len(toks):
        t = toks[k]
        if t.kind == "ident" and t.text not in KEYWORDS and k + 1 < len(toks) and toks[k + 1].text == "(":
            close = matching(toks, k + 1)
            j = close + 1 if close is not None else len(toks)
            while j < len(toks) and toks[j].text in ("const", "noexcept", "override"):
                j += 1
            if j < len(toks) and toks[j].text == "{":
                end = matching(toks, j)
                if end is not None:
                    out.append((t.text, t.line, toks[end].line))
                    k = end + 1
                    continue
        k += 1
    return out


# ---------------------------------------------------------------- mutants

@dataclass
class Mutant:
    line: int        # 1-based
    operator: str
    col: int
    end: int
    replacement: str
    original: str = ""  # the whole line, filled in by mutants_of_file
    mutated: str = ""
    index: int = 0      # this operator's ordinal on this line
    extra: dict = field(default_factory=dict)


def line_tokens(toks):
    by_line = {}
    for k, t in enumerate(toks):
        by_line.setdefault(t.line, []).append(k)
    return by_line


UNARY_BEFORE = {"(", "[", ",", "=", "+=", "-=", "*=", "/=", "return", "{", "?", ":", "<", ">", "<=",
                ">=", "==", "!=", "&&", "||", "+", "-", "*", "/", "!", "case"}


def is_unary(toks, k):
    return k == 0 or toks[k - 1].text in UNARY_BEFORE


def is_template_angle(toks, k):
    """`<` opening a template argument list: std::array<bumplab::Image, 6>, static_cast<T>."""
    if k == 0 or toks[k - 1].kind != "ident":
        return False
    for j in range(k + 1, len(toks)):
        t = toks[j]
        if t.line != toks[k].line:
            return False
        if t.text == ">":
            return j > k + 1
        if not (t.kind in ("ident", "number") or t.text in ("::", ",", "*", "&")):
            return False
    return False


def is_template_close(toks, k):
    for j in range(k - 1, -1, -1):
        t = toks[j]
        if t.line != toks[k].line:
            return False
        if t.text == "<":
            return is_template_angle(toks, j)
        if not (t.kind in ("ident", "number") or t.text in ("::", ",", "*", "&")):
            return False
    return False


def expr_end(toks, k, stops=(";", ",", ")", "]", "}", "?", ":")):
    """The index just past the expression starting at toks[k] (same line), up to a stop at depth 0."""
    depth, j = 0, k
    while j < len(toks) and toks[j].line == toks[k].line:
        t = toks[j].text
        if t in ("(", "[", "{"):
            depth += 1
        elif t in (")", "]", "}"):
            if depth == 0:
                return j
            depth -= 1
        elif depth == 0 and t in stops:
            return j
        j += 1
    return j


def call_args(toks, open_k):
    """[(first, last) token indices of each top-level argument] of the call opening at open_k,
    when the whole call is on one line; else None."""
    close = matching(toks, open_k)
    if close is None or toks[close].line != toks[open_k].line or close == open_k + 1:
        return None
    args, start, depth = [], open_k + 1, 0
    for j in range(open_k + 1, close):
        t = toks[j].text
        if t in ("(", "[", "{"):
            depth += 1
        elif t in (")", "]", "}"):
            depth -= 1
        elif t == "," and depth == 0:
            args.append((start, j - 1))
            start = j + 1
    args.append((start, close - 1))
    return args


def simple_operand_before(toks, k):
    """Start index of a simple operand ending just before toks[k]: a name (a.b, a::b), a number or
    a call/paren group; None when there is none."""
    j = k - 1
    if j < 0:
        return None
    if toks[j].text == ")":
        depth = 0
        while j >= 0:
            if toks[j].text == ")":
                depth += 1
            elif toks[j].text == "(":
                depth -= 1
                if depth == 0:
                    break
            j -= 1
        if j < 0:
            return None
        if j > 0 and toks[j - 1].kind == "ident":
            j -= 1
    elif toks[j].kind not in ("ident", "number"):
        return None
    while j >= 2 and toks[j - 1].text in (".", "::") and toks[j - 2].kind == "ident":
        j -= 2
    return j


def simple_operand_after(toks, k):
    """End index (inclusive) of a simple operand starting just after toks[k]."""
    j = k + 1
    if j >= len(toks):
        return None
    if toks[j].kind not in ("ident", "number") and toks[j].text != "(":
        return None
    while j + 2 < len(toks) and toks[j + 1].text in (".", "::") and toks[j + 2].kind == "ident":
        j += 2
    if j + 1 < len(toks) and toks[j + 1].text == "(" and toks[j].kind == "ident":
        j = matching(toks, j + 1)
    elif toks[j].text == "(":
        j = matching(toks, j)
    if j is None:
        return None
    # a trailing member access after a call: f(x).y
    while j + 2 < len(toks) and toks[j + 1].text == "." and toks[j + 2].kind == "ident":
        j += 2
    return j


def span_text(line_text, toks, a, b):
    return line_text[toks[a].col:toks[b].end]


# The numbers: literals and how a neighbour keeps the literal's form.
def number_value(text):
    core = text.rstrip("fFuUlL")
    try:
        return float(core)
    except ValueError:
        return None


def format_like(value, text):
    """value written as the literal `text` is: int stays int, 0.5f keeps its f."""
    suffix = text[len(text.rstrip("fFuUlL")):]
    core = text[:len(text) - len(suffix)]
    if re.fullmatch(r"\d+", core):
        return str(int(value)) + suffix
    out = repr(float(value))
    if "e" in out or "E" in out:
        out = "%.9g" % value
        if "." not in out and "e" not in out:
            out += ".0"
    return out + suffix


PI_LIKE = [math.pi / 2, math.pi, 2 * math.pi]


def neighbours(text):
    """The documented neighbours of a numeric literal (README.md, CONST)."""
    v = number_value(text)
    if v is None:
        return []
    is_int = re.fullmatch(r"\d+[uUlL]*", text) is not None
    for p in PI_LIKE:
        if abs(v - p) < 1e-3 and v != round(v):
            # pi-like: the same value to 3 significant digits, and pi <-> 2 pi (pi/2 -> pi)
            short = float("%.3g" % v)
            other = 2 * v if p != 2 * math.pi else v / 2
            return [format_like(short, text), format_like(other, text)]
    if v == 0:
        return [format_like(1, text)]
    if v == round(v):
        return [format_like(v - 1, text), format_like(v + 1, text)]
    if is_int:
        return []
    return [format_like(v / 2, text), format_like(v * 2, text)]


ARITH = {"+": "-", "-": "+", "*": "/", "/": "*", "+=": "-=", "-=": "+=", "*=": "/=", "/=": "*="}
RELATIONAL = {"<": "<=", "<=": "<", ">": ">=", ">=": ">", "==": "!=", "!=": "=="}
# Argument order matters for these; min and max are commutative, so SWAP exchanges the two
# functions instead (min <-> max).
SWAP_CALLS = {"cross", "mix", "pow", "atan2", "atan", "step", "reflect", "mat3"}
MIN_MAX = {"min": "max", "max": "min"}
REMOVE_CALLS = {"normalize", "max", "min", "clamp", "abs", "floor", "transpose", "degrees", "pow",
                "fract", "sqrt"}
VECTORS = {"vec2", "vec3", "vec4", "u8vec3", "ivec2", "ivec3", "dvec3"}
SWIZZLE = re.compile(r"[xyzw]{1,4}|[rgba]{1,4}")
NEXT_COMPONENT = {"x": "y", "y": "z", "z": "x", "w": "z", "r": "g", "g": "b", "b": "r", "a": "b"}


def bare_name(toks, k):
    """toks[k]'s name without a std:: or glm:: in front, and the index the qualified name starts at."""
    start = k
    while start >= 2 and toks[start - 1].text == "::" and toks[start - 2].kind == "ident":
        start -= 2
    return toks[k].text, start


def op_arith(toks, k, line):
    t = toks[k]
    if t.text not in ARITH:
        return []
    if t.text in ("+", "-") and is_unary(toks, k):
        return []
    if t.text in ("*",) and (k + 1 < len(toks) and toks[k + 1].text in (")", ",", ">")):
        return []  # a pointer type: std::uint8_t* px
    if t.text == "*" and k > 0 and toks[k - 1].kind == "ident" and k + 1 < len(toks) and \
            toks[k + 1].kind == "ident" and k + 2 < len(toks) and toks[k + 2].text == "=" and \
            (k < 2 or toks[k - 2].text in (";", "{", "}", "::", "(")):
        return []  # a declaration: T* p = ...
    return [Mutant(t.line, "AOR", t.col, t.end, ARITH[t.text])]


def op_unary(toks, k, line):
    """UOI: a unary minus dropped, or the right-hand side of an assignment / return negated."""
    t = toks[k]
    out = []
    if t.text == "-" and is_unary(toks, k) and k + 1 < len(toks) and toks[k + 1].line == t.line:
        out.append(Mutant(t.line, "UOI", t.col, toks[k + 1].col, ""))
    if t.text in ("=", "return") and k + 1 < len(toks) and toks[k + 1].line == t.line and \
            toks[k + 1].text not in ("-", "{", ";"):
        end = expr_end(toks, k + 1, stops=(";", ","))
        if end < len(toks) and toks[end].text in (";", ",") and end > k + 1:
            a, b = k + 1, end - 1
            rhs = toks[a:end]
            depth, boolean = 0, rhs[0].text == "!"
            for x in rhs:
                depth += x.text in ("(", "[", "{")
                depth -= x.text in (")", "]", "}")
                boolean |= depth == 0 and x.text in ("&&", "||", "<", ">", "<=", ">=", "==", "!=") and \
                    not (x.text in ("<", ">") and (is_template_angle(toks, toks.index(x)) or
                                                   is_template_close(toks, toks.index(x))))
            # Not a lone name or literal (-(0), -(result): a literal is CONST's, a struct does not
            # negate), not a braced value, not a truth value (-(true) is still true).
            simple = all(x.kind == "ident" or x.text in (".", "::") for x in rhs) or \
                (len(rhs) == 1 and rhs[0].kind == "number")
            if simple or boolean or any(x.text == "{" for x in rhs) or \
                    any(toks[j].text == "for" for j in range(max(0, k - 6), k)):
                return out
            out.append(Mutant(t.line, "UOI", toks[a].col, toks[b].end,
                              "-(" + line[toks[a].col:toks[b].end] + ")"))
    return out


def op_relational(toks, k, line):
    t = toks[k]
    if t.text not in RELATIONAL:
        return []
    if t.text == "<" and is_template_angle(toks, k):
        return []
    if t.text == ">" and is_template_close(toks, k):
        return []
    return [Mutant(t.line, "ROR", t.col, t.end, RELATIONAL[t.text])]


def op_const(toks, k, line):
    t = toks[k]
    if t.kind != "number":
        return []
    # Array sizes and switch labels change types, not values: "std::array<T, 6>", "case 0:".
    if k >= 1 and toks[k - 1].text in (",",) and is_template_close(toks, k + 1) if k + 1 < len(toks) else False:
        return []
    return [Mutant(t.line, "CONST", t.col, t.end, n) for n in neighbours(t.text) if n != t.text]


def op_bound(toks, k, line):
    """BND: an index +-1: a[e] -> a[e + 1], a[e - 1]."""
    t = toks[k]
    if t.text != "[" or k == 0 or toks[k - 1].kind != "ident" and toks[k - 1].text not in (")", "]"):
        return []
    close = matching(toks, k)
    if close is None or toks[close].line != t.line or close == k + 1:
        return []
    if k >= 1 and toks[k - 1].kind == "ident" and k >= 2 and toks[k - 2].kind == "ident":
        return []  # a declaration: const std::uint32_t i[3]
    if close == k + 2 and toks[k + 1].kind == "number":
        return []  # a literal index: CONST gives its neighbours
    inner = line[toks[k + 1].col:toks[close - 1].end]
    return [Mutant(t.line, "BND", toks[k + 1].col, toks[close - 1].end, inner + " + 1"),
            Mutant(t.line, "BND", toks[k + 1].col, toks[close - 1].end, inner + " - 1")]


def op_loop(toks, k, line):
    """LOOP: a for loop's `i < n` as `i < n - 1` (one short) and `i <= n` (one long); `i <= n` as
    `i < n` and `i <= n + 1`."""
    t = toks[k]
    if t.text != "for" or k + 1 >= len(toks) or toks[k + 1].text != "(":
        return []
    close = matching(toks, k + 1)
    if close is None:
        return []
    semis = [j for j in range(k + 2, close) if toks[j].text == ";"]
    if len(semis) != 2:
        return []
    cond = range(semis[0] + 1, semis[1])
    rel = [j for j in cond if toks[j].text in ("<", "<=") and not is_template_angle(toks, j)]
    if len(rel) != 1:
        return []
    j = rel[0]
    a, b = j + 1, semis[1] - 1
    bound = line[toks[a].col:toks[b].end]
    if toks[j].text == "<":
        return [Mutant(t.line, "LOOP", toks[a].col, toks[b].end, bound + " - 1"),
                Mutant(t.line, "LOOP", toks[j].col, toks[j].end, "<=")]
    return [Mutant(t.line, "LOOP", toks[j].col, toks[j].end, "<"),
            Mutant(t.line, "LOOP", toks[a].col, toks[b].end, bound + " + 1")]


def swap_first_two(toks, open_at, line, line_no, out):
    """The first two arguments of the call or braces opening at toks[open_at], exchanged (SWAP)."""
    args = call_args(toks, open_at)
    if args and len(args) >= 2:
        (a0, a1), (b0, b1) = args[0], args[1]
        ta, tb = line[toks[a0].col:toks[a1].end], line[toks[b0].col:toks[b1].end]
        if ta != tb:
            out.append(Mutant(line_no, "SWAP", toks[a0].col, toks[b1].end,
                              tb + line[toks[a1].end:toks[b0].col] + ta))


def op_swap(toks, k, line):
    """SWAP: the first two arguments of cross, mix, pow, atan2, min, max, ... exchanged; the
    first two components of a vector constructor or a braced {a, b, c}; the operands of a
    binary - or / between simple operands."""
    t = toks[k]
    out = []
    if t.kind == "ident" and k + 1 < len(toks) and toks[k + 1].text == "(" and \
            (t.text in SWAP_CALLS or t.text in VECTORS):
        swap_first_two(toks, k + 1, line, t.line, out)
    if t.text in MIN_MAX and k + 1 < len(toks) and toks[k + 1].text == "(" and \
            not (k >= 1 and toks[k - 1].text == "."):
        out.append(Mutant(t.line, "SWAP", t.col, t.end, MIN_MAX[t.text]))
    if t.text == "{" and k >= 1 and toks[k - 1].text in ("=", "return", "(", ","):
        swap_first_two(toks, k, line, t.line, out)
    if t.text in ("-", "/") and not is_unary(toks, k):
        a = simple_operand_before(toks, k)
        b = simple_operand_after(toks, k)
        if a is not None and b is not None and toks[a].line == t.line and toks[b].line == t.line:
            before = toks[a - 1].text if a >= 1 else ""
            after = toks[b + 1].text if b + 1 < len(toks) else ""
            # only where the operands are whole: not x * a - b, not a - b * x
            if before not in ("*", "/", "-", ".") and after not in ("*", "/", "(", "[", "."):
                ta, tb = line[toks[a].col:toks[a].end if a == k - 1 else toks[k - 1].end], \
                    line[toks[k + 1].col:toks[b].end]
                ta = line[toks[a].col:toks[k - 1].end]
                if ta != tb:
                    out.append(Mutant(t.line, "SWAP", toks[a].col, toks[b].end,
                                      tb + line[toks[k - 1].end:toks[k + 1].col] + ta))
    return out


def op_swizzle(toks, k, line):
    t = toks[k]
    if t.text != "." or k + 1 >= len(toks) or toks[k + 1].kind != "ident":
        return []
    name = toks[k + 1]
    if not SWIZZLE.fullmatch(name.text) or (k + 2 < len(toks) and toks[k + 2].text == "("):
        return []
    if len(name.text) == 1:
        new = NEXT_COMPONENT[name.text]
    else:
        new = name.text[::-1]
        if new == name.text:
            return []
    return [Mutant(t.line, "SWZ", name.col, name.end, new)]


def op_call(toks, k, line):
    """CALL: f(x, ...) -> x for the calls in REMOVE_CALLS (std::, glm:: included)."""
    t = toks[k]
    if t.kind != "ident" or t.text not in REMOVE_CALLS or k + 1 >= len(toks) or toks[k + 1].text != "(":
        return []
    if k >= 1 and toks[k - 1].text == ".":
        return []
    _, start = bare_name(toks, k)
    args = call_args(toks, k + 1)
    if not args:
        return []
    close = matching(toks, k + 1)
    a0, a1 = args[0]
    inner = line[toks[a0].col:toks[a1].end]
    # keep the operand grouped where it is more than one token
    if a1 > a0:
        inner = "(" + inner + ")"
    return [Mutant(t.line, "CALL", toks[start].col, toks[close].end, inner)]


def statement_lines(toks):
    """{line: [first, last]} of lines holding exactly one whole statement ending in ';' at depth 0
    of the line's brackets."""
    out = {}
    for line, idx in line_tokens(toks).items():
        ts = [toks[k] for k in idx]
        if ts[-1].text != ";" or sum(1 for x in ts if x.text == ";") != 1:
            continue
        depth = 0
        ok = True
        for x in ts:
            if x.text in "([{":
                depth += 1
            elif x.text in ")]}":
                depth -= 1
                if depth < 0:
                    ok = False
        if ok and depth == 0:
            out[line] = (idx[0], idx[-1])
    return out


DECL_START = {"const", "constexpr", "auto", "static", "float", "int", "double", "bool", "vec2", "vec3",
              "vec4", "mat3", "mat4", "unsigned"}


def op_statement(toks, by_line, stmts):
    """STMT: a line that is one whole statement (not a declaration, not a return) deleted; RET: a
    return that is governed by an if, a case or an else (an early return) replaced by `;`."""
    out = []
    for line, (a, b) in stmts.items():
        first = toks[a]
        if first.text in ("return", "break", "continue", "case", "default", "for", "while", "else"):
            continue
        if first.text == "if" and any(toks[j].text == "return" for j in range(a, b + 1)):
            continue  # RET drops its return
        if first.text in DECL_START:
            continue
        if first.kind == "ident" and a + 1 <= b and toks[a + 1].kind == "ident":
            continue  # T name ...;
        if first.kind == "ident" and toks[a + 1].text == "::":
            # std::vector<...> name; or glm::vec3 name = ...
            j = a
            while j + 2 <= b and toks[j + 1].text == "::":
                j += 2
            if j + 1 <= b and (toks[j + 1].kind == "ident" or toks[j + 1].text == "<"):
                continue
        if first.text in ("(",) and toks[a + 1].text == "void":
            continue  # (void)x; does nothing
        out.append(Mutant(line, "STMT", first.col, toks[b].end, ""))
    for k, t in enumerate(toks):
        if t.text != "return" or k == 0:
            continue
        prev = toks[k - 1].text
        if prev not in (")", ":", "else"):
            continue
        end = expr_end(toks, k + 1, stops=(";",))
        if end >= len(toks) or toks[end].text != ";":
            continue
        out.append(Mutant(t.line, "RET", t.col, toks[end].end, ";"))
    return out


OPERATORS = ["AOR", "UOI", "ROR", "BND", "LOOP", "CONST", "SWAP", "SWZ", "CALL", "STMT", "RET"]
PER_TOKEN = {"AOR": op_arith, "UOI": op_unary, "ROR": op_relational, "BND": op_bound, "LOOP": op_loop,
             "CONST": op_const, "SWAP": op_swap, "SWZ": op_swizzle, "CALL": op_call}


def mutants_of_file(text):
    """Every mutant of one source file, in a fixed order, with its original and mutated line."""
    toks = tokenize(text)
    lines = text.split("\n")
    by_line = line_tokens(toks)
    stmts = statement_lines(toks)
    found = []
    for k, t in enumerate(toks):
        line = lines[t.line - 1]
        for op in OPERATORS:
            if op in PER_TOKEN:
                found += PER_TOKEN[op](toks, k, line)
    found += op_statement(toks, by_line, stmts)
    order = {op: n for n, op in enumerate(OPERATORS)}
    found.sort(key=lambda m: (m.line, order[m.operator], m.col, m.end, m.replacement))
    out, seen, counts = [], set(), {}
    for m in found:
        line = lines[m.line - 1]
        m.original = line
        m.mutated = line[:m.col] + m.replacement + line[m.end:]
        if m.operator == "STMT":
            m.mutated = ""  # the line deleted
        key = (m.line, m.mutated)
        if m.mutated == m.original or key in seen:
            continue
        seen.add(key)
        m.index = counts.get((m.line, m.operator), 0)
        counts[(m.line, m.operator)] = m.index + 1
        out.append(m)
    return out


def apply(text, m):
    """The file's text with mutant m applied."""
    lines = text.split("\n")
    if m.operator == "STMT":
        del lines[m.line - 1]
    else:
        lines[m.line - 1] = m.mutated
    return "\n".join(lines)
