"""doc/tutorial.md as a user would follow it: every ```sh command, in order, in a scratch folder
that holds the repository's build/, inputs/ and tools/ (as links) and the files the page asks
the user to save (```granula file=NAME blocks). Each command must exit 0, and the files the
page names must exist afterwards.

    GRANULA_BINARY=build/granula /usr/bin/python3 -m unittest tests/tools/test_tutorial.py
"""
import os
import re
import shutil
import subprocess
import tempfile
import unittest

SOURCE = os.environ.get("GRANULA_SOURCE_DIR",
                        os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
BINARY = os.environ.get("GRANULA_BINARY", os.path.join(SOURCE, "build", "granula"))
PAGE = os.path.join(SOURCE, "doc", "tutorial.md")


def blocks(text):
    """(kind, option, body) of each fenced block, in page order."""
    return [(m.group(1), m.group(2).strip(), m.group(3))
            for m in re.finditer(r"```(\w+)([^\n]*)\n(.*?)```", text, re.S)]


class Tutorial(unittest.TestCase):
    def test_every_command_of_the_page_runs(self):
        text = open(PAGE).read()
        found = blocks(text)
        commands = [b for k, _, b in found if k == "sh"]
        self.assertGreaterEqual(len(commands), 6, "the tutorial lost its commands")
        scratch = tempfile.mkdtemp(prefix="granula-tutorial-")
        try:
            os.symlink(os.path.dirname(os.path.abspath(BINARY)), os.path.join(scratch, "build"))
            for d in ("inputs", "tools"):
                os.symlink(os.path.join(SOURCE, d), os.path.join(scratch, d))
            for kind, option, body in found:
                if kind == "granula":
                    m = re.match(r"file=(\S+)", option)
                    self.assertIsNotNone(m, f"a granula block without file=: {body[:40]}")
                    with open(os.path.join(scratch, m.group(1)), "w") as f:
                        f.write(body)
                    continue
                if kind != "sh":
                    continue
                for line in body.strip().splitlines():
                    p = subprocess.run(["bash", "-c", line], cwd=scratch, capture_output=True,
                                       text=True, timeout=600, stdin=subprocess.DEVNULL)
                    self.assertEqual(p.returncode, 0,
                                     f"`{line}` failed:\n{p.stdout[-3000:]}\n{p.stderr[-3000:]}")
            # what the page says the commands leave behind
            for path in ["first/vis_grains.pvd", "first/vis_contacts.pvd", "first/settled.data",
                         "my-study/clump_0.3_dense_1_N100/series.txt",
                         "my-study/clump_0.3_dense_1_N100/isotropic.restart",
                         "my-study/clump_0.3_dense_1_N100/sample.png",
                         "campaigns/tiny/analysis/samples.csv",
                         "campaigns/tiny/analysis/groups.md"]:
                self.assertTrue(os.path.exists(os.path.join(scratch, path)), path)
                self.assertIn(path.split("/")[0], text)
        finally:
            shutil.rmtree(scratch, ignore_errors=True)


if __name__ == "__main__":
    unittest.main()
