#!/usr/bin/env python3
"""Tests of scripts/check_function_length.py (issue 31): the limit is 100 body lines, a
101-line function fails and a 100-line one passes, in a .cpp and in headers (inline free
functions, templates, class-inline members), and the default paths cover all the repository's
C++ folders.

Plain unittest, so that any python3 runs it (`python3 tests/scripts/test_function_length.py`,
as ctest's test `function_length_checker` does) and pytest collects it too.
"""

import os
import subprocess
import sys
import tempfile
import unittest

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CHECKER = os.path.join(REPO, "scripts", "check_function_length.py")


def body(lines):
    """`lines` statement lines, one per line (the body between the braces)."""
    return "".join(f"  x += {k};\n" for k in range(lines))


def free_function(name, lines):
    return f"int {name}(int x) {{\n{body(lines)}  return x;\n}}\n"  # `return` is one more line


def run(*args):
    done = subprocess.run([sys.executable, CHECKER, *args], capture_output=True, text=True)
    return done.returncode, done.stdout, done.stderr


class FunctionLengthTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = self.tmp.name

    def tearDown(self):
        self.tmp.cleanup()

    def write(self, name, text):
        path = os.path.join(self.dir, name)
        with open(path, "w", encoding="utf-8") as f:
            f.write(text)
        return path

    def test_a_100_line_function_passes_at_the_default_limit(self):
        path = self.write("ok.cpp", "#include <cstdio>\n" + free_function("hundred", 99))
        self.assertEqual(run(path), (0, "", ""))

    def test_a_101_line_function_fails_at_the_default_limit(self):
        path = self.write("long.cpp", "#include <cstdio>\n\n" + free_function("hundredAndOne", 100))
        code, out, err = run(path)
        self.assertEqual(code, 1)
        self.assertEqual(out, f"{path}:3 hundredAndOne 101 lines\n")
        self.assertEqual(err, "1 function(s) over 100 lines\n")

    def test_max_still_sets_the_limit(self):
        path = self.write("long.cpp", free_function("f", 100))
        self.assertEqual(run("--max", "101", path)[0], 0)
        self.assertEqual(run("--max", "100", path)[0], 1)

    def test_a_101_line_inline_function_in_a_header_fails(self):
        header = "#pragma once\nnamespace a::b {{\ninline {}}}  // namespace a::b\n"
        self.write("ok.hpp", header.format(free_function("g", 99)))
        self.assertEqual(run(self.dir)[0], 0)
        self.write("long.hpp", header.format(free_function("g", 100)))
        code, out, _ = run(self.dir)
        self.assertEqual(code, 1)
        self.assertEqual(out, f"{os.path.join(self.dir, 'long.hpp')}:3 g 101 lines\n")

    def test_class_inline_members_and_templates_in_headers_count(self):
        path = self.write(
            "members.h",
            "#pragma once\n"
            "template <class T>\n"
            "struct Box : Base<T> {\n"
            "  Box() : x_{0} {\n" + body(101) + "  }\n"
            "  int get(int x) const {\n" + body(100) + "    return x;\n  }\n"
            "  int x_;\n"
            "};\n"
            "template <typename T>\n"
            "T twice(T x) {\n" + body(102) + "  return x;\n}\n")
        code, out, _ = run(path)
        self.assertEqual(code, 1)
        self.assertEqual(out.splitlines(), [
            f"{path}:213 twice 103 lines",
            f"{path}:4 Box 101 lines",
            f"{path}:107 get 101 lines",
        ])

    def test_bad_arguments_exit_2(self):
        self.assertEqual(run("--max", "many")[0], 2)
        self.assertEqual(run("--max", "-1")[0], 2)
        self.assertEqual(run(os.path.join(self.dir, "no-such-folder"))[0], 2)

    def test_the_default_paths_cover_every_cpp_folder_and_their_headers(self):
        code, out, _ = run("--all")
        self.assertIn(code, (0, 1))
        shown = [line.split(":", 1)[0] for line in out.splitlines()]
        for folder in ["src/", "include/", "apps/", "python/src/", "bench/", "examples/", "fuzz/"]:
            self.assertTrue(any(f.startswith(folder) for f in shown), folder)
        for folder in ["include/", "src/", "fuzz/"]:
            self.assertTrue(any(f.startswith(folder) and f.endswith(".hpp") for f in shown), folder)
        self.assertFalse(any(f.startswith("tests/") for f in shown))


if __name__ == "__main__":
    unittest.main()
