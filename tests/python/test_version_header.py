#!/usr/bin/python3
"""cmake/WriteVersion.cmake, which every build runs: the generated header names the source tree's commit
(`git describe --always --dirty --abbrev=12`), follows a new commit and the dirty flag, is not rewritten
when nothing changed (so nothing recompiles), and says "unknown" outside a git checkout."""
import os
import re
import shutil
import subprocess
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(ROOT, "cmake", "WriteVersion.cmake")
TEMPLATE = os.path.join(ROOT, "cmake", "version.hpp.in")
GIT = shutil.which("git")


def git(repo, *args):
    return subprocess.run([GIT, "-c", "user.name=t", "-c", "user.email=t@t", "-c", "commit.gpgsign=false", *args],
                          cwd=repo, check=True, capture_output=True, text=True).stdout.strip()


class VersionHeader(unittest.TestCase):
    def setUp(self):
        self.d = tempfile.mkdtemp(prefix="creepkit-version-")
        self.addCleanup(shutil.rmtree, self.d)
        self.repo = os.path.join(self.d, "src")
        os.mkdir(self.repo)
        self.out = os.path.join(self.d, "gen", "creepkit", "version.hpp")

    def write(self, source_dir=None):
        subprocess.run(["cmake", f"-DSOURCE_DIR={source_dir or self.repo}", f"-DGIT_EXECUTABLE={GIT or ''}",
                        "-DPROJECT_VERSION=9.8.7", f"-DINPUT={TEMPLATE}", f"-DOUTPUT={self.out}", "-P", SCRIPT],
                       check=True, capture_output=True)
        with open(self.out) as fh:
            text = fh.read()
        self.assertIn('kVersion = "9.8.7"', text)
        return re.search(r'kGitCommit = "([^"]*)"', text).group(1)

    def test_HeaderFollowsTheCommitAndTheDirtyFlagAndIsNotRewrittenWhenUnchanged(self):
        self.assertIsNotNone(GIT, "git is needed to build from a checkout")
        git(self.repo, "init", "-q")
        with open(os.path.join(self.repo, "a.txt"), "w") as fh:
            fh.write("1\n")
        git(self.repo, "add", "a.txt")
        git(self.repo, "commit", "-q", "-m", "one")
        first = git(self.repo, "rev-parse", "HEAD")[:12]
        self.assertEqual(self.write(), first)
        os.utime(self.out, (1_000_000_000, 1_000_000_000))
        self.assertEqual(self.write(), first)
        self.assertEqual(os.stat(self.out).st_mtime, 1_000_000_000)  # same content: left alone
        with open(os.path.join(self.repo, "a.txt"), "w") as fh:
            fh.write("2\n")
        self.assertEqual(self.write(), first + "-dirty")
        git(self.repo, "commit", "-q", "-am", "two")
        second = git(self.repo, "rev-parse", "HEAD")[:12]
        self.assertNotEqual(second, first)
        self.assertEqual(self.write(), second)

    def test_OutsideAGitCheckoutTheCommitIsUnknown(self):
        self.assertEqual(self.write(), "unknown")


if __name__ == "__main__":
    unittest.main()
