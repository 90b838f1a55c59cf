#!/usr/bin/env python3
"""Check that the library's folders include one another in layer order (docs/architecture.md,
"The layers"): a source or header of lib/src/<folder>/ or lib/include/flextrack/<folder>/ may
include headers of its own folder and of the folders before it in FLEXTRACK_SOURCE_FOLDERS
(CMakeLists.txt), never of a folder after it. Usage:
  layer_order.py ROOT
Prints 'file:line: folder includes later-folder/header' for each include against the order and
exits 1 if there is one; with --table, prints each folder's direct includes of other folders (the
table's last column)."""
import os, re, sys


def folders(root):
    text = open(os.path.join(root, "CMakeLists.txt")).read()
    m = re.search(r"set\(FLEXTRACK_SOURCE_FOLDERS([^)]*)\)", text)
    if not m:
        sys.exit("layer_order.py: no set(FLEXTRACK_SOURCE_FOLDERS ...) in %s/CMakeLists.txt" % root)
    return m.group(1).split()


def includes(root, order):
    """(folder, file, line number, included folder, include text) for every include of a folder."""
    known = set(order)
    pattern = re.compile(r'\s*#\s*include\s+["<](?:flextrack/)?([a-z_]+)/')
    for base in ("lib/src", "lib/include/flextrack"):
        for folder in order:
            d = os.path.join(root, base, folder)
            if not os.path.isdir(d):
                continue
            for name in sorted(os.listdir(d)):
                path = os.path.join(d, name)
                with open(path) as f:
                    for number, line in enumerate(f, 1):
                        m = pattern.match(line)
                        if m and m.group(1) in known:
                            yield folder, os.path.join(base, folder, name), number, m.group(1), line.strip()


def main(argv):
    table = "--table" in argv
    args = [a for a in argv if a != "--table"]
    if len(args) != 1:
        sys.exit(__doc__)
    root = args[0]
    order = folders(root)
    rank = {f: i for i, f in enumerate(order)}
    bad, uses = [], {f: set() for f in order}
    for folder, path, number, other, text in includes(root, order):
        if other != folder:
            uses[folder].add(other)
        if rank[other] > rank[folder]:
            bad.append("%s:%d: %s includes %s (%s)" % (path, number, folder, other, text))
    if table:
        for f in order:
            print("%s: %s" % (f, ", ".join(sorted(uses[f], key=rank.get)) or "(none)"))
    for b in bad:
        print(b)
    print("layer_order: %d folders, %d includes against the order" % (len(order), len(bad)))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
