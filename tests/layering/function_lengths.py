#!/usr/bin/env python3
"""Lists the longest functions of core/, ui/ and app/ and fails when one is over the limit.

    function_lengths.py ROOT [--limit 100] [--top 10]

A function's length is the number of lines from the line of its opening brace to the line
of its closing brace, both included (a lambda counts inside the function that holds it).
The C++ is read with a small scanner, not a compiler: comments, string and character
literals (raw strings too) are blanked, then every brace at namespace or class level whose
head (the text since the last ';', '{' or '}') ends in a parameter list -- optionally
followed by qualifiers, a trailing return type or a constructor's initialiser list -- opens
a function. Heads that are classes, enums, namespaces, initialisers ('=') or control
statements are not functions.
"""
import argparse
import os
import re
import sys

DIRS = ("core", "ui", "app")
EXTS = (".cpp", ".h", ".hpp", ".cc")
NOT_FUNCTION = re.compile(r"^\s*(template\s*<.*>\s*)?(class|struct|union|enum|namespace|extern\s+\"C\")\b")


def blank(text):
    """Comments and literals replaced by spaces (newlines kept, so line numbers hold)."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c == "R" and i + 1 < n and text[i + 1] == '"' and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            m = re.match(r'R"([^(\s]*)\(', text[i:])
            if not m:
                out.append(c)
                i += 1
                continue
            end = ")" + m.group(1) + '"'
            j = text.find(end, i + m.end())
            j = n if j < 0 else j + len(end)
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c in "\"'":
            if c == "'" and i > 0 and (text[i - 1].isalnum()) and i + 1 < n and text[i + 1].isalnum():
                out.append(" ")  # a digit separator: 1'000'000
                i += 1
                continue
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            j = min(j + 1, n)
            out.append(" " * (j - i))
            i = j
        elif c == "#" and (i == 0 or text[i - 1] == "\n" or text[:i].rstrip(" \t").endswith("\n")):
            # A preprocessor line (with its continuations) is not code for this purpose.
            j = i
            while True:
                k = text.find("\n", j)
                if k < 0:
                    k = n
                    break
                if text[k - 1] != "\\":
                    break
                j = k + 1
            out.append(re.sub(r"[^\n]", " ", text[i:k]))
            i = k
        else:
            out.append(c)
            i += 1
    return "".join(out)


def is_function_head(head):
    h = " ".join(head.split())
    if not h or NOT_FUNCTION.match(h) or "=" in h.split("(")[0]:
        return False
    if re.match(r"^(if|for|while|switch|catch|do|else|try|return)\b", h):
        return False
    if h.endswith(")") or re.search(r"\)\s*(const|noexcept|override|final|mutable|&|&&|\s)*(->\s*[\w:<>,\s*&]+)?$", h):
        return "(" in h
    # A constructor's initialiser list: ") : member_(...), other_{...}".
    return bool(re.search(r"\)\s*(noexcept\s*)?:\s*[\w:]+\s*[({]", h))


def functions(path):
    text = blank(open(path, encoding="utf-8", errors="replace").read())
    found, stack, head_start = [], [], 0
    line = 1
    for i, c in enumerate(text):
        if c == "\n":
            line += 1
        elif c == "{":
            head = text[head_start:i]
            in_function = any(kind == "fn" for kind, _, _ in stack)
            if not in_function and is_function_head(head):
                name = re.findall(r"([~\w:]+)\s*\(", head)
                stack.append(("fn", line, name[0] if name else "?"))
            else:
                stack.append(("block", line, ""))
            head_start = i + 1
        elif c == "}":
            if stack:
                kind, start, name = stack.pop()
                if kind == "fn":
                    found.append((line - start + 1, name, start))
            head_start = i + 1
        elif c == ";":
            if not any(kind == "fn" for kind, _, _ in stack):
                head_start = i + 1
    return found


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("root")
    ap.add_argument("--limit", type=int, default=100)
    ap.add_argument("--top", type=int, default=10)
    args = ap.parse_args()
    rows = []
    for d in DIRS:
        for dirpath, _, files in os.walk(os.path.join(args.root, d)):
            for f in files:
                if f.endswith(EXTS):
                    p = os.path.join(dirpath, f)
                    rel = os.path.relpath(p, args.root)
                    rows += [(n, rel, start, name) for n, name, start in functions(p)]
    rows.sort(key=lambda r: (-r[0], r[1], r[2]))
    print(f"{len(rows)} functions in {', '.join(DIRS)}; the {args.top} longest (lines, brace to brace):")
    for n, rel, start, name in rows[: args.top]:
        print(f"  {n:4d}  {rel}:{start}  {name}")
    over = [r for r in rows if r[0] > args.limit]
    for n, rel, start, name in over:
        print(f"{rel}:{start}: {name} is {n} lines, over the limit of {args.limit}", file=sys.stderr)
    return 1 if over else 0


if __name__ == "__main__":
    sys.exit(main())
