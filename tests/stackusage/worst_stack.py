#!/usr/bin/env python3
"""Worst-case stack of every public gentrack call, from GCC's call graph.

Build the library with -fcallgraph-info=su (the Cortex-M7 cross file does):
GCC writes one .ci file per object, with each function's frame size and its
direct calls. This walks the graph from every function the public header
declares and prints the deepest path. Indirect calls (the appearance and
clock callbacks) are the caller's own stack and are not in the graph; a
recursive function would be reported as such (there is none).

usage: worst_stack.py HEADER BUDGET DIR...   exit 1 when a call exceeds BUDGET
"""
import glob
import os
import re
import sys


def load(dirs):
    """Frames by node title ("path.c:name" for every definition) and calls;
    a call to a function of another file names it plainly, resolved here."""
    frames, calls, dynamic, defined = {}, {}, set(), {}
    for d in dirs:
        for path in glob.glob(os.path.join(d, '**', '*.ci'), recursive=True):
            text = open(path, encoding='utf-8', errors='replace').read()
            for m in re.finditer(r'node: \{ title: "([^"]+)" label: "([^"]*)"', text):
                size = re.search(r'\\n(\d+) bytes \((\w+)', m.group(2))
                if size:  # a definition (declarations carry no size)
                    title = m.group(1)
                    frames[title] = int(size.group(1))
                    if size.group(2) != 'static':
                        dynamic.add(title)
                    defined.setdefault(title.split(':')[-1], []).append(title)
            for m in re.finditer(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"', text):
                calls.setdefault(m.group(1), set()).add(m.group(2))
    # a plain name is the one external definition of that name (statics of
    # the same name in other files are different functions)
    external = {name: titles[0] for name, titles in defined.items() if len(titles) == 1}
    resolved = {src: {t if t in frames else external.get(t, t) for t in dst} for src, dst in calls.items()}
    return frames, resolved, dynamic, defined


def short(title):
    return title.split(':')[-1]


def worst(title, frames, calls, memo, path=()):
    if title in path:
        raise SystemExit('recursion: ' + ' > '.join(short(t) for t in path + (title,)))
    if title not in memo:
        best = (0, [])
        for callee in sorted(calls.get(title, ())):
            w = worst(callee, frames, calls, memo, path + (title,))
            if w[0] > best[0]:
                best = w
        memo[title] = (frames.get(title, 0) + best[0], ['%s %d' % (short(title), frames.get(title, 0))] + best[1])
    return memo[title]


def main():
    if len(sys.argv) < 4:
        raise SystemExit(__doc__)
    header, budget, dirs = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
    public = sorted(set(re.findall(r'\b(gentrack_[a-z0-9_]+)\s*\(', open(header, encoding='utf-8').read())))
    frames, calls, dynamic, defined = load(dirs)
    if not frames:
        raise SystemExit('no .ci files under %s (build with -fcallgraph-info=su)' % ' '.join(dirs))
    memo, over, rows = {}, 0, []
    for fn in public:
        for title in defined.get(fn, []):
            rows.append(worst(title, frames, calls, memo) + (fn, title))
    for total, chain, fn, title in sorted(rows, reverse=True):
        flag = ''
        if total > budget:
            flag, over = '  OVER BUDGET', 1
        if '__indirect_call' in ' '.join(c.split()[0] for c in chain) or any(
                t == '__indirect_call' for t in calls.get(title, ())):
            flag += '  (+ the callback)'
        print('%5d  %s%s' % (total, fn, flag))
    deepest = max(rows)
    print('deepest: %d bytes: %s' % (deepest[0], ' > '.join(deepest[1])))
    print('budget %d bytes per public call: %s' % (budget, 'OVER' if over else 'within'))
    return over


if __name__ == '__main__':
    sys.exit(main())
