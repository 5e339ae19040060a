"""Every repository path that the README, CHANGELOG, CONTRIBUTING and docs/ cite exists:
file paths in the text (src/…, bench/…, docs/…, tests/…) and relative Markdown links.

    python3 tests/docs/test_doc_paths.py REPO_ROOT

A path with a placeholder (an upper-case word such as MACHINE or STUDY_DIR) names no
file and is skipped; a glob or a brace list (`d-*.csv`, `S-{1,2}-quick.csv`) must match
at least one file for each alternative. Run folders (runs/…) and build outputs (build/…),
which a checkout does not hold, are not cited as repository paths.
"""
import glob
import os
import re
import sys
import unittest

ROOT = os.path.abspath(sys.argv.pop(1) if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", ".."))
PAGES = ["README.md", "CHANGELOG.md", "CONTRIBUTING.md"] + sorted(
    os.path.relpath(p, ROOT) for p in glob.glob(os.path.join(ROOT, "docs", "*.md")))
TOP = r"(?:src|apps|bench|tests|docs|scripts|presets|examples|python|fuzz|cmake|\.ci)"
PATH = re.compile(r"(?<![\w./$~-])(" + TOP + r"/[A-Za-z0-9_./+-]*[A-Za-z0-9_/])")
PATTERN = re.compile(r"(?<![\w./$~-])(" + TOP + r"/[A-Za-z0-9_./+*{},-]*[A-Za-z0-9_/*}])")


def braces(p):
    """The alternatives of a path's first brace list, expanded recursively."""
    m = re.search(r"\{([^{}]*)\}", p)
    if not m:
        return [p]
    return [q for alt in m.group(1).split(",") for q in braces(p[:m.start()] + alt + p[m.end():])]
LINK = re.compile(r"\]\(([^)#\s]+)(?:#[^)]*)?\)")


def placeholder(p):
    return any(c in p for c in "*{<") or re.search(r"(^|[/_-])[A-Z][A-Z0-9]{2,}([._/-]|$)", p) is not None


def cited(page):
    with open(os.path.join(ROOT, page)) as f:
        text = f.read()
    here = os.path.dirname(page)
    for m in PATH.finditer(text):
        p = m.group(1).rstrip(".")
        # A path that goes on with a brace list or a glob is a pattern.
        rest = text[m.end():m.end() + 2]
        if not placeholder(p) and not any(c in rest for c in "{*<["):
            yield p, os.path.join(ROOT, p)
    for m in PATTERN.finditer(text):
        p = m.group(1)
        if ("*" in p or "{" in p) and not re.search(r"(^|[/_-])[A-Z][A-Z0-9]{2,}([._/-]|$)", p):
            for alt in braces(p):
                yield alt, os.path.join(ROOT, alt)
    for m in LINK.finditer(text):
        p = m.group(1)
        if "://" in p or p.startswith("mailto:") or placeholder(p):
            continue
        yield p, os.path.normpath(os.path.join(ROOT, here, p))


class DocPaths(unittest.TestCase):
    def test_every_cited_path_exists(self):
        missing = []
        for page in PAGES:
            for shown, path in cited(page):
                if not (glob.glob(path) if "*" in path else os.path.exists(path)):
                    missing.append(f"{page}: {shown}")
        self.assertEqual(missing, [], "paths the docs cite that do not exist:\n" + "\n".join(sorted(set(missing))))

    def test_the_check_sees_a_missing_path(self):
        # The pattern finds a path the way the pages write it, and a placeholder is skipped.
        self.assertEqual([m.group(1) for m in PATH.finditer("see `bench/perf/ab.sh` and src/core/x.hpp.")],
                         ["bench/perf/ab.sh", "src/core/x.hpp"])
        self.assertTrue(placeholder("docs/data/perf/MACHINE/compare_lammps.csv"))
        self.assertFalse(os.path.exists(os.path.join(ROOT, "src/core/x.hpp")))


if __name__ == "__main__":
    unittest.main()
