#!/usr/bin/env python3
"""Interleaved rounds of two criterion bench binaries, side by side on one machine.

Usage: compare_binaries.py BEFORE AFTER FILTER ROUNDS [criterion options]

BEFORE and AFTER are bench executables (e.g. copies of target/release/deps/dynamics-* built
at two commits); FILTER is criterion's benchmark filter (a regex); each round runs both, the
order alternating from round to round. Prints, per benchmark, the minimum and the median over
the rounds of criterion's per-round estimate (ns), and after/before for each. Default options:
--warm-up-time 0.5 --measurement-time 1.
"""
import subprocess, sys, re, statistics, collections
a, b, filt, rounds = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4])
extra = sys.argv[5:] or ['--warm-up-time', '0.5', '--measurement-time', '1']
res = {a: collections.defaultdict(list), b: collections.defaultdict(list)}
for r in range(rounds):
    for exe in ([a, b] if r % 2 == 0 else [b, a]):
        out = subprocess.run([exe, '--bench', '--noplot', '--output-format', 'bencher', *extra, filt], capture_output=True, text=True).stdout
        for line in out.splitlines():
            m = re.match(r'test (\S+) \.\.\. bench:\s+([\d,]+) ns/iter', line)
            if m:
                res[exe][m.group(1)].append(int(m.group(2).replace(',', '')))
print(f"{'benchmark':40s} {'before min':>10s} {'after min':>10s} {'ratio':>7s} {'before med':>10s} {'after med':>10s} {'ratio':>7s}")
for k in res[a]:
    x, y = res[a][k], res[b].get(k, [0])
    print(f"{k:40s} {min(x):10d} {min(y):10d} {min(y)/min(x):7.3f} {statistics.median(x):10.0f} {statistics.median(y):10.0f} {statistics.median(y)/statistics.median(x):7.3f}")
