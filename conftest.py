"""The documentation's code blocks run under pytest: `make test` collects README.md and docs/*.md.

The runner is Sybil (https://sybil.readthedocs.io): every fenced ```python block of those
pages is one example.  A block that starts with ``>>>`` is a doctest, so every value it
shows is checked (ELLIPSIS and NORMALIZE_WHITESPACE are on: ``...`` stands for the
digits or the part of a repr that a page does not promise); any other block is run as
code.  The blocks of one page share one namespace and run in order, so a page reads as
one session.  A block that cannot run here (a cluster, a user's own files) is preceded by
``<!-- skip: next "the reason" -->``, which pytest reports as skipped with the reason.

Each page runs in a scratch directory of its own that holds links to the repository's
``data`` and ``tests`` folders, so the pages read OpenCV's sample pairs as
``data/opencv-samples/...`` and what they write (``stereo.yml``, ``arm.npz``) lands
there, not in the checkout; numpy prints as it does by default, and MuJoCo renders
headless (``MUJOCO_GL=egl``).
"""
import os
import shutil
import tempfile
from doctest import ELLIPSIS, NORMALIZE_WHITESPACE
from pathlib import Path

from sybil import Sybil
from sybil.parsers.markdown import ClearNamespaceParser, PythonCodeBlockParser, SkipParser

ROOT = Path(__file__).resolve().parent


def _setup(namespace):
    import numpy as np

    scratch = Path(tempfile.mkdtemp(prefix="cgakin-docs-"))
    for name in ("data", "tests"):
        (scratch / name).symlink_to(ROOT / name)
    namespace["_docs_state"] = (os.getcwd(), scratch, np.get_printoptions())
    os.environ.setdefault("MUJOCO_GL", "egl")
    os.chdir(scratch)


def _teardown(namespace):
    import numpy as np

    cwd, scratch, printoptions = namespace["_docs_state"]
    os.chdir(cwd)
    np.set_printoptions(**printoptions)
    shutil.rmtree(scratch, ignore_errors=True)


pytest_collect_file = Sybil(
    parsers=[
        PythonCodeBlockParser(doctest_optionflags=ELLIPSIS | NORMALIZE_WHITESPACE),
        SkipParser(),
        ClearNamespaceParser(),
    ],
    patterns=["README.md", "docs/*.md"],
    setup=_setup,
    teardown=_teardown,
).pytest()
