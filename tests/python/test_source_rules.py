"""Rules of the source tree that a reviewer would otherwise check by eye.

* Every public header states its layer with CGAKIN_LAYER (cgakin/algebra/layer.hpp),
  so that a new header cannot skip the layer check (docs/design.md section 1).
* No tracked source file (C++, Python) is over 600 lines; no function body is over
  80 lines (C++ in cpp/src and cpp/include by a brace-matching scanner, Python in
  python/cgakin by `ast`).  Generated kernels and the generated stubs are exempt.
* ViSP is an oracle of the tests and benchmarks: no library source includes it and no
  library target links it.

The scanner is tested on snippets whose functions and lengths are known, so that a
scanner that finds nothing cannot pass for a clean tree.
"""
from __future__ import annotations

import ast
import re
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
INCLUDE = ROOT / "cpp/include/cgakin"
GENERATED = "cpp/include/cgakin/algebra/generated/"
MAX_FILE_LINES = 600
MAX_FUNCTION_LINES = 80


# ------------------------------------------------------------------ layer lines
def _layer_levels() -> dict[str, int]:
    text = (INCLUDE / "algebra/layer.hpp").read_text()
    levels = {m[1].lower(): int(m[2]) for m in re.finditer(r"#define CGAKIN_LEVEL_(\w+) (\d+)", text)}
    assert levels, "no CGAKIN_LEVEL_* in layer.hpp"
    return levels


LAYER_LINE = re.compile(r"^CGAKIN_LAYER\((\d+), (\w+)\);", re.M)
# Headers whose level is not their folder's: the shared constants are numeric's
# (level 0) so that every layer may include them.
LAYER_EXCEPTIONS = {"algebra/constants.hpp": "numeric"}


def _public_headers() -> list[Path]:
    headers = sorted(p for p in INCLUDE.rglob("*.hpp") if p.name != "layer.hpp")
    assert len(headers) > 40
    return headers


@pytest.mark.parametrize("header", _public_headers(), ids=lambda p: str(p.relative_to(INCLUDE)))
def test_public_header_states_its_layer(header):
    rel = str(header.relative_to(INCLUDE))
    levels = _layer_levels()
    layer = LAYER_EXCEPTIONS.get(rel, rel.split("/")[0])
    text = header.read_text()
    found = LAYER_LINE.findall(text)
    assert found, f"{rel} has no CGAKIN_LAYER(level, name) line (cgakin/algebra/layer.hpp)"
    assert found == [(str(levels[layer]), layer)], f"{rel} states layer {found}, expected ({levels[layer]}, {layer})"
    assert '#include "cgakin/algebra/layer.hpp"' in text, f"{rel} uses CGAKIN_LAYER without including layer.hpp"


# ------------------------------------------------------------------ tracked files
def _tracked(*suffixes: str) -> list[str]:
    out = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True, check=True).stdout
    files = [f for f in out.splitlines() if f.endswith(suffixes) and not f.startswith(GENERATED)]
    assert files, "git ls-files found no sources (is this a git checkout?)"
    return files


def test_no_source_file_over_600_lines():
    long = {}
    for f in _tracked(".cpp", ".hpp", ".h", ".py"):
        n = len((ROOT / f).read_text(errors="replace").splitlines())
        if n > MAX_FILE_LINES:
            long[f] = n
    assert not long, f"files over {MAX_FILE_LINES} lines: {long}"


# ------------------------------------------------------------------ C++ scanner
_RAW_STRING = re.compile(r'R"([^(\s]*)\((.*?)\)\1"', re.S)
_TOKENS = re.compile(r'//[^\n]*|/\*.*?\*/|"(?:\\.|[^"\\\n])*"|\'(?:\\.|[^\'\\\n])*\'', re.S)
_TYPE_SCOPE = re.compile(r"\b(namespace|class|struct|union|enum|extern)\b")
_TEMPLATE = re.compile(r"template\s*<(?:[^<>]|<[^<>]*>)*>")
_INIT_LIST = re.compile(r"\)\s*(?:noexcept\s*)?:(?!:)")
_SPECIFIERS = {"const", "noexcept", "override", "final", "mutable", "try"}


def _blank(m: re.Match) -> str:
    """Replace a comment or literal by spaces, keeping its newlines (line numbers)."""
    s = m.group(0)
    if s.startswith(("//", "/*")):
        return re.sub(r"[^\n]", " ", s)
    return s[0] + re.sub(r"[^\n]", " ", s[1:-1]) + s[-1]


def _strip(src: str) -> str:
    src = _RAW_STRING.sub(lambda m: '"' + re.sub(r"[^\n]", " ", m.group(0)[2:-1]) + '"', src)
    src = _TOKENS.sub(_blank, src)
    # preprocessor lines (with continuations) carry no braces of functions
    return re.sub(r"^[ \t]*#(?:[^\n]*\\\n)*[^\n]*", lambda m: re.sub(r"[^\n]", " ", m.group(0)), src, flags=re.M)


def _match(src: str, i: int) -> int:
    """Index of the brace closing the one at i."""
    depth = 0
    for j in range(i, len(src)):
        if src[j] == "{":
            depth += 1
        elif src[j] == "}":
            depth -= 1
            if depth == 0:
                return j
    raise ValueError("unbalanced braces")


def cpp_functions(src: str) -> list[tuple[str, int, int]]:
    """(name, first line, number of lines) of every function body outside other functions.

    A brace opens a function body when the text before it (since the last `;`, `{` or
    `}` of its scope) has a parenthesis and names no namespace, class or enum; brace
    initialisers of members in a constructor's initialiser list and `= {...}`
    initialisers are skipped.  Lambdas and local classes count towards the function
    that holds them.
    """
    src = _strip(src)
    out: list[tuple[str, int, int]] = []

    def scan(lo: int, hi: int) -> None:
        start = lo  # start of the current declaration's text
        i = lo
        while i < hi:
            c = src[i]
            if c in ";}":
                start = i + 1
            elif c == "{":
                head = src[start:i]
                end = _match(src, i)
                before = head.rstrip()
                last = re.search(r"[\w>]+$", before)
                if _TYPE_SCOPE.search(_TEMPLATE.sub(" ", head).split("(")[0]):
                    scan(i + 1, end)
                    start = end + 1
                elif "(" in head and not (
                    _INIT_LIST.search(head) and last and last.group(0) not in _SPECIFIERS and not head.rstrip().endswith(")")
                ):
                    name = re.findall(r"([~\w:]+)\s*\(", head)
                    first = src.count("\n", 0, i) + 1
                    out.append((name[0] if name else "?", first, src.count("\n", i, end) + 1))
                    start = end + 1
                # else: a brace initialiser inside a declaration; the declaration goes on
                i = end
            i += 1

    scan(0, len(src))
    return out


def test_cpp_scanner_on_known_snippets():
    src = """
namespace a { namespace detail {
// a comment with a brace {
inline int f(int x) noexcept {
  auto g = [](int y) { return y; };
  const char* s = "}";
  return g(x);
}
}  // namespace detail
struct S {
  S(int a) : x_{a}, y_(a) {
    x_ += 1;
  }
  int x_{0}, y_;
  int get() const { return x_; }
};
constexpr int table[3] = {1, 2, 3};
#define M(x) { x }
template <class T, class U = std::vector<T>>
void h()
{
  if (true) {
  }
}
}  // namespace a
"""
    assert cpp_functions(src) == [("f", 4, 5), ("S", 11, 3), ("get", 15, 1), ("h", 21, 4)]


def _cpp_sources() -> list[str]:
    return [f for f in _tracked(".cpp", ".hpp") if f.startswith(("cpp/src/", "cpp/include/"))]


# Known offenders, in files that other work was changing when this check was
# written: to be split there.  An entry that is no longer over the limit fails
# too, so that the list only shrinks.
KNOWN_LONG_CPP = {
    ("cpp/src/geometry/decompose.cpp", "read_direct"),
    ("cpp/src/kinematics/urdf.cpp", "build"),
}


def test_no_cpp_function_over_80_lines():
    long, known = [], set()
    for f in _cpp_sources():
        for name, line, n in cpp_functions((ROOT / f).read_text()):
            if n > MAX_FUNCTION_LINES:
                if (f, name) in KNOWN_LONG_CPP:
                    known.add((f, name))
                else:
                    long.append(f"{f}:{line} {name} ({n} lines)")
    assert not long, f"C++ functions over {MAX_FUNCTION_LINES} lines:\n" + "\n".join(long)
    stale = KNOWN_LONG_CPP - known
    assert not stale, f"no longer over {MAX_FUNCTION_LINES} lines, remove from KNOWN_LONG_CPP: {sorted(stale)}"


# ------------------------------------------------------------------ Python
def python_functions(src: str) -> list[tuple[str, int, int]]:
    """(qualified name, first line, number of lines) of every def in src, nested ones too."""
    out = []

    def visit(node: ast.AST, prefix: str) -> None:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef)):
                out.append((prefix + child.name, child.lineno, child.end_lineno - child.lineno + 1))
                visit(child, prefix + child.name + ".")
            elif isinstance(child, ast.ClassDef):
                visit(child, prefix + child.name + ".")
            else:
                visit(child, prefix)

    visit(ast.parse(src), "")
    return out


def test_python_scanner_on_known_snippet():
    src = "class A:\n    def f(self):\n        def g():\n            pass\n        return 1\n\ndef h():\n    pass\n"
    assert python_functions(src) == [("A.f", 2, 4), ("A.f.g", 3, 2), ("h", 7, 2)]


def test_no_python_function_over_80_lines():
    long = []
    for f in _tracked(".py"):
        if not f.startswith("python/cgakin/"):
            continue
        for name, line, n in python_functions((ROOT / f).read_text()):
            if n > MAX_FUNCTION_LINES:
                long.append(f"{f}:{line} {name} ({n} lines)")
    assert not long, f"Python functions over {MAX_FUNCTION_LINES} lines:\n" + "\n".join(long)


def test_no_measurements_in_doc_comments():
    """Measurements go to the documentation's tables (docs/) and the tests, not into doc comments."""
    hits = []
    for f in _tracked(".cpp", ".hpp", ".py"):
        if f.startswith(("cpp/include/", "cpp/src/", "python/src/", "python/cgakin/")):
            for k, line in enumerate((ROOT / f).read_text().splitlines(), 1):
                if re.search(r"\bMeasured\b", line):
                    hits.append(f"{f}:{k}: {line.strip()}")
    assert not hits, "\n".join(hits)


# ------------------------------------------------------------------ ViSP stays an oracle
# ViSP (tests/visp, cpp/bench/bench_visual_servo.cpp) checks the library; the library never
# uses it: no library, binding or package source includes it, and no library target links it
# (cmake/ViSPOracle.cmake's cgakin_assert_no_visp also stops the configure if one does).
LIBRARY_TARGET = re.compile(r"^(cgakin|cgakin_(options|numeric|algebra|geometry|kinematics|ik|vision|control|cli)|_core)$")


def visp_links(cmake: str) -> list[str]:
    """The library targets (cgakin, cgakin_<layer>, _core, the tool) that a CMake text links to ViSP."""
    out = []
    for m in re.finditer(r"target_link_libraries\(\s*([\w${}]+)([^)]*)\)", cmake):
        if LIBRARY_TARGET.match(m[1]) and re.search(r"visp", m[2], re.I):
            out.append(m[1])
    return out


def test_visp_link_scanner_on_known_snippets():
    assert visp_links("target_link_libraries(cgakin_vision PUBLIC visp_oracle)") == ["cgakin_vision"]
    assert visp_links("target_link_libraries(_core PRIVATE cgakin\n  ${VISP_vs_LIBRARY})") == ["_core"]
    assert visp_links("target_link_libraries(cgakin_visp_tests PRIVATE cgakin visp_oracle)") == []
    assert visp_links("target_link_libraries(bench_visual_servo PRIVATE visp_oracle)") == []
    assert visp_links("target_link_libraries(cgakin_control PUBLIC cgakin_vision)") == []


def test_no_library_target_links_visp():
    texts = {f: (ROOT / f).read_text() for f in ["CMakeLists.txt"] + _tracked(".cmake")}
    bad = {f: visp_links(t) for f, t in texts.items() if visp_links(t)}
    assert not bad, f"library targets linking ViSP: {bad}"
    assert re.search(r"^cgakin_assert_no_visp\(\)\s*$", texts["CMakeLists.txt"], re.M), \
        "CMakeLists.txt no longer calls cgakin_assert_no_visp()"


def test_no_library_source_includes_visp():
    hits = []
    for f in _tracked(".cpp", ".hpp", ".h", ".py"):
        if f.startswith(("cpp/include/", "cpp/src/", "python/src/", "python/cgakin/")):
            for k, line in enumerate((ROOT / f).read_text().splitlines(), 1):
                if re.search(r"#\s*include\s*[<\"]visp3?/|import\s+visp", line):
                    hits.append(f"{f}:{k}: {line.strip()}")
    assert not hits, "ViSP is an oracle of the tests and benchmarks only:\n" + "\n".join(hits)
