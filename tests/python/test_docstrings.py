"""Every public name has a docstring: in Python (the cgakin package and the compiled
cgakin._core) and in the C++ headers (a doc comment before each public declaration).

The test fails for any public name without one (there is no list of exceptions).  The
checkers are tested on probes whose undocumented names are known, so that a checker
that finds nothing cannot pass for a documented tree.  List what is missing with
``PYTHONPATH=build/dev/python python tests/python/test_docstrings.py``.
"""
import importlib
import inspect
import re
import sys
import types
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
# Layer modules first: a name re-exported by the top level is reported once, where it lives.
MODULES = ["cgakin.geometry", "cgakin.kinematics", "cgakin.ik", "cgakin.vision", "cgakin.control",
           "cgakin.manipulation", "cgakin.sim", "cgakin.experiments", "cgakin"]
CORE = ["cgakin._core", "cgakin._core.vision", "cgakin._core.control", "cgakin._core.manipulation"]

# pybind11 writes the signature(s) as the docstring of an undocumented function.
_SIGNATURE = re.compile(r"^(Overloaded function\.|\d+\. )?\s*\(?[\w.]+\(.*\)( -> .+)?$")


def has_doc(obj):
    doc = inspect.getdoc(obj) if not isinstance(obj, property) else (obj.__doc__ or "")
    if not doc:
        return False
    lines = [ln for ln in doc.splitlines() if ln.strip() and not _SIGNATURE.match(ln.strip())]
    return bool(lines)


def public_names(mod):
    if hasattr(mod, "__all__"):
        return list(mod.__all__)
    return [n for n in dir(mod) if not n.startswith("_") and not inspect.ismodule(getattr(mod, n))]


def python_missing(modules=None):
    missing, seen = set(), set()
    for name in modules or MODULES + CORE:
        mod = importlib.import_module(name)
        if not has_doc(mod):
            missing.add(f"py {name}")
        for n in public_names(mod):
            obj = getattr(mod, n)
            if not (inspect.isclass(obj) or callable(obj)) or id(obj) in seen:
                continue  # constants (e1, OK, ...) are documented by their module; re-exports once
            seen.add(id(obj))
            owner = getattr(obj, "__module__", name) or name
            if owner.startswith("cgakin") and not has_doc(obj):
                missing.add(f"py {name}.{n}")
            if inspect.isclass(obj):
                for m, v in vars(obj).items():
                    if m.startswith("_") or not (callable(v) or isinstance(v, (property, staticmethod, classmethod))):
                        continue
                    target = v.__func__ if isinstance(v, (staticmethod, classmethod)) else v
                    if not has_doc(target):
                        missing.add(f"py {name}.{n}.{m}")
    return missing


# ---------------------------------------------------------------- C++ headers
_DECL = re.compile(
    r"^\s*(template\s*<.*>\s*)?(\[\[nodiscard\]\]\s*)?"
    r"((struct|class|enum class|enum|union)\s+\w+[^;]*$|using\s+\w+\s*=|"
    r"((inline|static|constexpr|virtual|explicit|extern|const|friend)\s+)*[\w:<>,*&\s]+?[\s*&]~?\w+\s*\(|"
    r"(inline\s+)?(static\s+)?(constexpr|const)\s+[\w:<>]+\s+\w+\s*=)")
_SKIP = re.compile(r"^\s*(static_assert|return|if|for|while|switch|case|else|do|delete|throw|namespace|CGAKIN_LAYER|#|public:|"
                   r"private:|protected:|\}|//)")


def header_missing(path):
    """Public declarations of one header without a doc comment before them (or ///< after).

    A line-based reading: brace depth, class access sections (private/protected are
    skipped), function bodies and detail namespaces skipped.  A run of declarations on
    consecutive lines under one comment (accessors, overloads) counts as documented.
    """
    try:
        name = path.relative_to(ROOT / "cpp" / "include")
    except ValueError:
        name = path.name
    missing = []
    depth, body_until, hidden = 0, None, []  # hidden: depths where private/detail began
    documented_prev = False
    in_decl = False
    lines = path.read_text().splitlines()
    for i, line in enumerate(lines):
        s = line.strip()
        opens, closes = line.count("{"), line.count("}")
        if body_until is None and not hidden and not in_decl and s and not _SKIP.match(s) and _DECL.match(line):
            prev = lines[i - 1].strip() if i else ""
            ok = "///<" in line or prev.startswith("//") or prev.endswith("*/") or (documented_prev and prev)
            if not ok and "operator" not in line and "= default" not in line and "= delete" not in line:
                missing.append(f"cpp {name}:{i + 1}: {s[:70]}")
            documented_prev = ok
            function = "(" in line and not re.match(r"^\s*(struct|class|enum|union)\b", line)
            if function and opens > closes:
                body_until = depth  # skip the inline body
            in_decl = not re.search(r"[;{}]\s*(//.*)?$", line)
        elif not s:
            documented_prev = False
        elif in_decl and re.search(r"[;{]\s*(//.*)?$", line):
            in_decl = False
            if body_until is None and opens > closes and ")" in line:
                body_until = depth
        if re.match(r"^\s*namespace\s+\w*detail\w*\s*\{", line) and not hidden:
            hidden.append(depth)
        if re.match(r"^\s*(private|protected):", line) and not hidden:
            hidden.append(depth - 1)
        elif re.match(r"^\s*public:", line) and hidden and hidden[-1] == depth - 1:
            hidden.pop()
        depth += opens - closes
        if body_until is not None and depth <= body_until:
            body_until = None
        while hidden and depth <= hidden[-1]:
            hidden.pop()
    return missing


def cpp_missing():
    out = set()
    for h in sorted((ROOT / "cpp" / "include" / "cgakin").rglob("*.hpp")):
        if "generated" in h.parts:
            continue
        out.update(re.sub(r":\d+:", ":", m) for m in header_missing(h))  # line numbers move: not in the key
    return out


def test_checker_finds_an_undocumented_declaration(tmp_path):
    h = tmp_path / "probe.hpp"
    h.write_text("#pragma once\nnamespace cgakin {\n/// documented\nint f(int x);\nint g(int y);\n\n"
                     "struct S {\n  /// ok\n  void a();\n\n  void b();\n  int c() const { return 1; }\n private:\n"
                 "  void hidden();\n};\n}\n")
    found = [m.split(": ", 1)[1] for m in header_missing(h)]
    # g shares f's comment (a run of declarations); S, b and c (after b) have none; hidden is private.
    assert found == ["struct S {", "void b();", "int c() const { return 1; }"], found


def test_checker_finds_an_undocumented_python_name(monkeypatch):
    mod = types.ModuleType("cgakin_probe", "A documented probe module.")

    def documented():
        """Documented."""

    def bare():
        pass

    def signature_only():
        pass

    signature_only.__doc__ = "signature_only(x: float) -> float\n"  # what pybind11 writes without a doc

    class Probe:
        """Documented."""

        def method(self):
            pass

        value = property(lambda self: 1)
        named = property(lambda self: 1, doc="documented")

    for f in (documented, bare, signature_only, Probe):
        f.__module__ = "cgakin_probe"
        setattr(mod, f.__name__, f)
    monkeypatch.setitem(sys.modules, "cgakin_probe", mod)
    found = python_missing(["cgakin_probe"])
    assert found == {"py cgakin_probe.bare", "py cgakin_probe.signature_only", "py cgakin_probe.Probe.method",
                     "py cgakin_probe.Probe.value"}, found


def test_every_public_name_has_a_docstring():
    missing = sorted(python_missing() | cpp_missing())
    assert not missing, "undocumented public names (add a docstring / doc comment):\n" + "\n".join(missing)


if __name__ == "__main__":
    print("\n".join(sorted(python_missing() | cpp_missing())) or "every public name is documented")
