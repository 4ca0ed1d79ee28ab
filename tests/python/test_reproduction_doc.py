#!/usr/bin/python3
"""docs/reproduction.md quotes the committed results, not a copy of them that can go stale: its verdict tables
are what scripts/reproduction_side_by_side.py makes of the committed checks files, under the labels the doc
gives them, and its per-run table is what scripts/paper_runs_table.py makes of results/paper-dc0.05 (as is
the table of results/paper-dc0.05/README.md). The checks files of results/paper-dc0.05 are in turn what
scripts/reproduction_checks.py makes of that directory's tables and stamps, so every verdict at D_c = 0.05
can be rebuilt from the repository alone.

Run: /usr/bin/python3 -W ignore tests/python/test_reproduction_doc.py   (unittest)
"""
import importlib.util
import json
import os
import subprocess
import unittest

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))


def load(path, name):
    spec = importlib.util.spec_from_file_location(name, os.path.join(ROOT, path))
    m = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(m)
    return m


side = load("scripts/reproduction_side_by_side.py", "reproduction_side_by_side")
rc = load("scripts/reproduction_checks.py", "reproduction_checks")


def read(path):
    with open(os.path.join(ROOT, path), encoding="utf-8") as f:
        return f.read()


def checks(path):
    return json.loads(read(path))


def header_labels(doc, start):
    """The two column labels of the doc's table whose header row starts with `start`."""
    line = next((l for l in doc.splitlines() if l.startswith(start)), None)
    if line is None:
        raise AssertionError(f"docs/reproduction.md has no table starting {start!r}")
    cells = [c.strip() for c in line.strip("|").split(" | ")]
    return cells[2], cells[3]


class ReproductionDoc(unittest.TestCase):
    def setUp(self):
        self.doc = read("docs/reproduction.md")

    def test_the_verdicts_of_both_studies_are_the_committed_ones(self):
        la, lb = header_labels(self.doc, "| # | result | D_c = 0.01")
        want = side.table(checks("results/paper/checks.json"), la, checks("results/paper-dc0.05/checks.json"), lb)
        self.assertIn(want, self.doc + "\n")

    def test_the_verdicts_at_both_pressures_are_the_committed_ones(self):
        # results 1-7 only: result 8 is one comparison between the pressures, judged in the first table
        la, lb = header_labels(self.doc, "| # | result | P = 1e")
        full = side.table(checks("results/paper-dc0.05/checks.json"), la,
                          checks("results/paper-dc0.05/checks_p2e-5.json"), lb)
        want = "\n".join(full.splitlines()[:9]) + "\n"
        self.assertIn(want, self.doc + "\n")

    def test_the_runs_table_is_made_from_the_committed_runs(self):
        out = subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "scripts/paper_runs_table.py"),
                              os.path.join(ROOT, "results/paper-dc0.05")],
                             check=True, capture_output=True, text=True).stdout
        self.assertGreater(len(out.splitlines()), 2)
        self.assertIn(out, self.doc + "\n")
        self.assertIn(out, read("results/paper-dc0.05/README.md") + "\n")


class CommittedChecks(unittest.TestCase):
    def setUp(self):
        self.cwd = os.getcwd()
        os.chdir(ROOT)  # the files name their directory as the command line gave it: results/paper-dc0.05

    def tearDown(self):
        os.chdir(self.cwd)

    def test_the_checks_files_are_what_the_committed_tables_give(self):
        for name, args in (("checks.json", ("p1e-4", "p2e-5", 4e-7)), ("checks_p2e-5.json", ("p2e-5", "p1e-4", 8e-8))):
            with self.subTest(name):
                rep = rc.finite_or_none(rc.Checks("results/paper-dc0.05", *args).run_all())
                got = json.loads(json.dumps(rep, allow_nan=False))
                self.assertEqual(got, checks(os.path.join("results/paper-dc0.05", name)))


if __name__ == "__main__":
    unittest.main()
