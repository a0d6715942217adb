"""docs/paper-errata.md cites only tests that exist.

Every GoogleTest name `Suite.Name` (or `Suite.*`, `Suite.Name/{...}` for a
parametrized suite) and every pytest name `test_x` (or the prefix `test_x_*`)
that the errata names must be defined in tests/cpp or tests/python, so that an
erratum cannot claim a check that is not there.
"""
from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
ERRATA = ROOT / "docs/paper-errata.md"

GTEST_CITED = re.compile(r"(?<![\w./])([A-Z][A-Za-z0-9]+)\.([A-Z][A-Za-z0-9_]*|\*(?!\*))")
PYTEST_CITED = re.compile(r"(?<![\w/])(test_[a-z0-9_]+\*?)(?![\w*]|\.(?:py|cpp|hpp)\b)")
GTEST_DEFINED = re.compile(r"^\s*TEST(?:_F|_P)?\(\s*(\w+)\s*,\s*(\w+)\s*\)", re.M)
PYTEST_DEFINED = re.compile(r"^\s*(?:async\s+)?def (test_\w+)\s*\(", re.M)


def _cited():
    text = ERRATA.read_text()
    gtests = sorted(set(GTEST_CITED.findall(text)))
    pytests = sorted(set(PYTEST_CITED.findall(text)))
    return gtests, pytests


def _defined():
    gtests = set()
    for f in (ROOT / "tests/cpp").glob("*.cpp"):
        gtests |= set(GTEST_DEFINED.findall(f.read_text()))
    pytests = set()
    for f in (ROOT / "tests/python").rglob("*.py"):
        pytests |= set(PYTEST_DEFINED.findall(f.read_text()))
    return gtests, pytests


def test_errata_cite_many_tests():
    """The extraction finds the citations (a broken pattern would make the next test vacuous)."""
    gtests, pytests = _cited()
    assert len(gtests) >= 50, gtests
    assert len(pytests) >= 20, pytests
    assert ("IkArm5", "RoundTrip100kPoses") in gtests
    assert "test_translator_sign_eq53" in pytests


def test_every_test_named_in_the_errata_exists():
    cited_g, cited_p = _cited()
    defined_g, defined_p = _defined()
    suites = {s for s, _ in defined_g}
    missing = []
    for suite, name in cited_g:
        ok = suite in suites if name == "*" else (suite, name) in defined_g
        if not ok:
            missing.append(f"{suite}.{name}")
    for name in cited_p:
        ok = any(d.startswith(name[:-1]) for d in defined_p) if name.endswith("*") else name in defined_p
        if not ok:
            missing.append(name)
    assert not missing, "docs/paper-errata.md names tests that do not exist: " + ", ".join(missing)


def test_the_errata_fragments_are_merged():
    assert not (ROOT / "docs/errata").exists(), "docs/errata/*.md belong in docs/paper-errata.md"
    text = ERRATA.read_text()
    for section in ("## IK by spheres", "## Control", "## Manipulation and grasping"):
        assert section in text
