#!/usr/bin/env python3
"""List the functions of C++ sources longer than a limit (lines from the signature's line to the
closing brace). A brace-matching reader: comments, strings and character literals are skipped;
a function body is a '{' at namespace or class scope that follows ')' (optionally with
qualifiers, an initializer list or a trailing return type). Usage:
  function_lengths.py [--limit N] [--fail-over M] FILE|DIR ...
Prints 'LINES file:line name' for each function over N lines (default 80), longest first; exits 1
when one is over M lines (--fail-over). The ctest function_lengths runs it on lib/ with
--fail-over 100 (tests/cmake/function_lengths.cmake)."""
import os, re, sys

def strip(text):
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i)); i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2); j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j])); i = j
        elif text.startswith('R"', i):
            m = re.match(r'R"([^(]*)\(', text[i:])
            end = ")" + m.group(1) + '"'
            j = text.find(end, i); j = n if j < 0 else j + len(end)
            out.append(re.sub(r"[^\n]", " ", text[i:j])); i = j
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            out.append(" " * (j + 1 - i)); i = j + 1
        else:
            out.append(c); i += 1
    return "".join(out)

def functions(path):
    t = strip(open(path, encoding="utf-8", errors="replace").read())
    res, stack, i = [], [], 0
    # stack entries: ("fn", start_line, name) or ("scope",) or ("block",)
    for m in re.finditer(r"[{}]", t):
        pos = m.start()
        if t[pos] == "{":
            in_fn = any(e[0] == "fn" for e in stack)
            if in_fn:
                stack.append(("block",)); continue
            head = t[max(0, pos - 600):pos]
            stmt = re.split(r"[;{}]", head)[-1]
            if re.search(r"\b(namespace|class|struct|union|enum)\b[^()]*$", stmt) or "=" in stmt.split(")")[-1] and ")" not in stmt:
                stack.append(("scope",)); continue
            if ")" in stmt and re.search(r"\)\s*(const|noexcept|override|final|mutable|->[^{]*|:[^{]*|\s)*$", stmt, re.S):
                nm = re.search(r"([~\w:<>]+)\s*\([^()]*(\([^()]*\)[^()]*)*\)\s*(const|noexcept|override|final|mutable|->[^{]*|:[^{]*|\s)*$", stmt, re.S)
                name = nm.group(1) if nm else "?"
                first = stmt.lstrip()
                start = t.count("\n", 0, pos - len(stmt) + (len(stmt) - len(first))) + 1
                if name in ("if", "for", "while", "switch", "catch"):
                    stack.append(("block",)); continue
                stack.append(("fn", start, name))
            else:
                stack.append(("scope",))
        else:
            if not stack:
                continue
            e = stack.pop()
            if e[0] == "fn":
                end = t.count("\n", 0, pos) + 1
                res.append((end - e[1] + 1, e[1], e[2]))
    return res

def main(argv):
    limit, fail_over, paths = 80, None, []
    it = iter(argv)
    for a in it:
        if a == "--limit": limit = int(next(it))
        elif a == "--fail-over": fail_over = int(next(it))
        else: paths.append(a)
    files = []
    for p in paths:
        if os.path.isdir(p):
            for d, _, fs in os.walk(p):
                files += [os.path.join(d, f) for f in fs if f.endswith((".cpp", ".hpp", ".h", ".cc"))]
        else:
            files.append(p)
    rows = []
    for f in sorted(files):
        rows += [(n, f, l, nm) for n, l, nm in functions(f) if n > limit]
    rows.sort(reverse=True)
    for n, f, l, nm in rows:
        print(f"{n:5d} {f}:{l} {nm}")
    if fail_over is not None and any(n > fail_over for n, *_ in rows):
        return 1
    return 0

if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
