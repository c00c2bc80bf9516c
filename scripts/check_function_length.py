#!/usr/bin/env python3
"""Reports C++ functions whose bodies are longer than a limit (default 100 lines).

Scans every .cpp, .hpp and .h file under the given paths; by default the repository's own C++:
src/ (libraries, with their private headers), include/ (public headers), apps/, python/src/
(bindings), bench/, examples/ and fuzz/ (the harnesses). Tests are not scanned. In headers the
inline functions, templates and class-inline member functions count like any other.

A brace-matching scan, not a C++ parser: comments, string and character literals (raw strings
included) and preprocessor lines are blanked first; then every `{` met at global, namespace or
class scope is classified by the text before it (since the last `;`, `{` or `}` at that scope):
`namespace …` and `extern "C"` are entered, `class`/`struct`/`union` bodies are entered (their
inline member functions count), initialisers (`= {…}`), enums and anything without a parameter
list are skipped, and the rest are function bodies. Lambdas and local classes inside a function
count as part of the function. A function's length is its body lines: the lines strictly
between its opening and closing braces.

Usage: scripts/check_function_length.py [--max N] [--all] [paths...]
Prints `file:line name N lines` for each function over the limit, longest first; exit code 1
when there is one, 0 when there is none, 2 on bad arguments (a path that does not exist
included). Run by ctest as the test `function_length` (tests/CMakeLists.txt), with the defaults.
"""

import argparse
import os
import re
import sys

IDENT = re.compile(r"[A-Za-z_~][A-Za-z_0-9]*")


def blank(text):
    """Returns `text` with comments, literals and preprocessor lines replaced by spaces (newlines
    kept, so that offsets map to the same lines)."""
    out = []
    i, n = 0, len(text)
    line_start = True
    while i < n:
        c = text[i]
        if line_start and c in " \t":
            out.append(c)
            i += 1
            continue
        if line_start and c == "#":
            # Preprocessor line, with backslash continuations.
            while i < n and text[i] != "\n":
                if text[i] == "\\" and i + 1 < n and text[i + 1] == "\n":
                    out.append(" \n")
                    i += 2
                    continue
                out.append(" ")
                i += 1
            continue
        line_start = False
        if c == "\n":
            out.append(c)
            line_start = True
            i += 1
        elif text.startswith("//", i):
            while i < n and text[i] != "\n":
                out.append(" ")
                i += 1
        elif text.startswith("/*", i):
            end = text.find("*/", i + 2)
            end = n if end < 0 else end + 2
            out.append(re.sub(r"[^\n]", " ", text[i:end]))
            i = end
        elif c == "R" and text.startswith('"', i + 1) and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")
                                                             or text[i - 1] in "uUL8"):
            m = re.match(r'R"([^()\\ \n]{0,16})\(', text[i:])
            if not m:
                out.append(c)
                i += 1
                continue
            close = ")" + m.group(1) + '"'
            end = text.find(close, i + m.end())
            end = n if end < 0 else end + len(close)
            out.append('""' + re.sub(r"[^\n]", " ", text[i + 2:end]))
            i = end
        elif c in "\"'":
            if c == "'" and i > 0 and text[i - 1].isalnum() and text[i - 1] not in "uUL8":
                # A digit separator (1'000'000), not a character literal.
                out.append(" ")
                i += 1
                continue
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            j = min(j + 1, n)
            out.append(c + re.sub(r"[^\n]", " ", text[i + 1:j - 1]) + c)
            i = j
        else:
            out.append(c)
            i += 1
    return "".join(out)


def matching(code, i):
    """Index of the `}` matching the `{` at i (len(code) when unbalanced)."""
    depth = 0
    for j in range(i, len(code)):
        if code[j] == "{":
            depth += 1
        elif code[j] == "}":
            depth -= 1
            if depth == 0:
                return j
    return len(code)


def top_level_has(header, ch):
    """Whether `ch` occurs in `header` outside parentheses and angle brackets."""
    depth = 0
    for k, c in enumerate(header):
        if c in "([":
            depth += 1
        elif c in ")]":
            depth -= 1
        elif c == ch and depth == 0:
            if ch == "=" and (header[k + 1:k + 2] == "=" or header[k - 1:k] in "=!<>+-*/%^&|"):
                continue  # ==, !=, <=, >=, +=, … (an operator, not an initialiser)
            if ch == "=" and re.search(r"\boperator\s*$", header[:k]):
                continue
            return True
    return False


def function_name(header):
    """The declarator name before the parameter list of a function header."""
    m = re.search(r"((?:[A-Za-z_][A-Za-z_0-9]*\s*::\s*)*operator\s*(?:\(\)|\[\]|[^\sA-Za-z_0-9(]+|"
                  r"[A-Za-z_][A-Za-z_0-9:<> ]*?))\s*\(", header)
    if m:
        return re.sub(r"\s+", "", m.group(1))
    depth = 0
    for k, c in enumerate(header):
        if c == "<":
            depth += 1
        elif c == ">" and depth > 0:
            depth -= 1
        elif c == "(" and depth == 0:
            before = header[:k].rstrip()
            m = re.search(r"((?:[A-Za-z_~][A-Za-z_0-9]*\s*(?:<[^()]*>)?\s*::\s*)*[A-Za-z_~][A-Za-z_0-9]*)$", before)
            if m:
                return re.sub(r"\s+", "", m.group(1))
    return None


def classify(header):
    """'enter' (namespace, extern "C", class body), 'function', or 'skip'."""
    h = " ".join(header.split())
    if re.search(r"\bnamespace\b", h) and "(" not in h:
        return "enter"
    if re.match(r'^extern\s*""$', h):
        return "enter"
    if top_level_has(h, "="):
        return "skip"  # an initialiser: `T x = {…}`, `auto f = [](…) {…}`
    if re.search(r"\benum\b", h):
        return "skip"
    if re.search(r"\b(class|struct|union)\b", h) and "(" not in h:
        return "enter"
    if ")" in h and function_name(h) is not None:
        return "function"
    return "skip"


def scan(code, begin, end, found):
    """Scans code[begin:end] (one scope's inside) for function definitions."""
    header_start = begin
    i = begin
    while i < end:
        c = code[i]
        if c in ";}":
            header_start = i + 1
            i += 1
        elif c == "{":
            header = code[header_start:i]
            kind = classify(header)
            # A constructor's member initialiser with braces (`: a_{x}`) is not the body.
            h = header.rstrip()
            init_list = re.search(r"\)\s*(?:noexcept\s*)?:(?!:)", header) is not None
            if kind == "function" and init_list and (h and (h[-1].isalnum() or h[-1] in "_>")):
                i = matching(code, i) + 1
                continue
            close = matching(code, i)
            if kind == "enter":
                scan(code, i + 1, close, found)
            elif kind == "function":
                name = function_name(" ".join(header.split()))
                start_line = code.count("\n", 0, i) + 1
                end_line = code.count("\n", 0, close) + 1
                found.append((start_line, name, max(0, end_line - start_line - 1)))
            header_start = close + 1
            i = close + 1
        else:
            i += 1


def functions(path):
    with open(path, encoding="utf-8", errors="replace") as f:
        code = blank(f.read())
    found = []
    scan(code, 0, len(code), found)
    return found


# What is scanned by default, relative to the repository, and which files in it.
DEFAULT_FOLDERS = ["src", "include", "apps", "python/src", "bench", "examples", "fuzz"]
EXTENSIONS = (".cpp", ".hpp", ".h")
DEFAULT_MAX = 100


def cpp_files(paths):
    """The C++ files named by `paths`: a file as given, a folder's EXTENSIONS files in order."""
    for p in paths:
        if os.path.isfile(p):
            yield p
            continue
        for root, dirs, files in os.walk(p):
            dirs.sort()
            for name in sorted(files):
                if name.endswith(EXTENSIONS):
                    yield os.path.join(root, name)


def main():
    parser = argparse.ArgumentParser(description="Report functions longer than --max body lines.")
    parser.add_argument("--max", type=int, default=DEFAULT_MAX,
                        help=f"most body lines allowed (default {DEFAULT_MAX})")
    parser.add_argument("--all", action="store_true", help="list every function, longest first")
    folders = ", ".join(DEFAULT_FOLDERS)
    parser.add_argument("paths", nargs="*", help=f"files or folders (default: {folders})")
    args = parser.parse_args()
    if args.max < 0:
        parser.error("--max must be at least 0")
    repo = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    paths = args.paths or [os.path.join(repo, d) for d in DEFAULT_FOLDERS]
    missing = [p for p in paths if not os.path.exists(p)]
    if missing:
        parser.error("no such file or folder: " + ", ".join(missing))  # exit code 2
    rows = []
    for path in cpp_files(paths):
        shown = os.path.relpath(path, repo) if path.startswith(repo) else path
        for line, name, length in functions(path):
            rows.append((length, shown, line, name))
    rows.sort(key=lambda r: (-r[0], r[1], r[2]))
    offenders = [r for r in rows if r[0] > args.max]
    for length, shown, line, name in (rows if args.all else offenders):
        print(f"{shown}:{line} {name} {length} lines")
    if offenders:
        print(f"{len(offenders)} function(s) over {args.max} lines", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
