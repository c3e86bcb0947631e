#!/usr/bin/env python3
"""List the functions longer than a limit (default 80 lines) in segflow's sources.

A brace counter, not a parser: a definition is a line at brace depth 0 or inside a namespace
that opens a block and looks like a signature (has '(' before the '{'); its length runs to
the matching '}'. Comments and string/char literals are skipped when counting braces.
Usage: .ci/long_functions.py [--limit N] [paths...]   (default paths: src models)
Exit status 0; the list is informational (numerical kernels may legitimately be long).
"""
import argparse
import pathlib
import re
import sys


def strip_code(text):
    """The text with comments, string and char literals blanked (newlines kept)."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i)); i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j])); i = j
        elif text.startswith('R"', i):
            m = re.match(r'R"([^(\s]*)\(', text[i:])
            if m:
                end = text.find(")" + m.group(1) + '"', i)
                end = n if end < 0 else end + len(m.group(1)) + 2
                out.append(re.sub(r"[^\n]", " ", text[i:end])); i = end
            else:
                out.append(c); i += 1
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            out.append(" " * (j + 1 - i)); i = j + 1
        else:
            out.append(c); i += 1
    return "".join(out)


def functions(path):
    code = strip_code(path.read_text(errors="replace")).split("\n")
    scopes = []  # per open brace: ("ns"|"fn"|"other", start line, name)
    found = []
    pending = ""  # the text since the last ';', '{' or '}' (the signature candidate)
    for lineno, line in enumerate(code, 1):
        for ch in line:
            if ch == "{":
                sig = pending.strip()
                in_fn = any(s[0] == "fn" for s in scopes)
                if re.match(r"^(inline\s+)?namespace\b", sig) or sig.startswith('extern "C"'):
                    kind = "ns"
                elif (not in_fn and "(" in sig and not re.search(r"\b(if|for|while|switch|catch)\s*\(", sig.split("(")[0] + "(")
                      and not sig.endswith("=") and not re.search(r"=\s*\[", sig)):
                    kind = "fn"
                else:
                    kind = "other"
                name = re.sub(r"\s+", " ", sig.split("(")[0]).split(" ")[-1] if kind == "fn" else ""
                scopes.append((kind, lineno, name))
                pending = ""
            elif ch == "}":
                if scopes:
                    kind, start, name = scopes.pop()
                    if kind == "fn":
                        found.append((lineno - start + 1, start, name))
                pending = ""
            elif ch == ";":
                pending = ""
            else:
                pending += ch
        pending += " "
    return found


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--limit", type=int, default=80)
    ap.add_argument("paths", nargs="*", default=["src", "models"])
    a = ap.parse_args()
    rows = []
    for p in a.paths:
        for f in sorted(pathlib.Path(p).rglob("*")):
            if f.suffix in (".cpp", ".hpp") and f.is_file():
                for length, start, name in functions(f):
                    if length > a.limit:
                        rows.append((length, f"{f}:{start}", name))
    for length, where, name in sorted(rows, reverse=True):
        print(f"{length:5d}  {where}  {name}")
    print(f"{len(rows)} function(s) over {a.limit} lines", file=sys.stderr)


if __name__ == "__main__":
    main()
