#!/usr/bin/python3
"""Each finished run of a sweep folder against the kept run of its name (gallery/paper/kept/).

Prints per run: steps, simulated time, wall time and ms a step, whether the step count, state and
gas hashes and simulated time equal the kept run's ("same"), whether every metrics row equals the
kept row in each column the kept table has but wall_s ("rows same"; t compared to the 9 digits
older tables print; a kept nan, a column a migrated table did not have yet, matches anything),
the state hash, the step's parts (ms a step) and the stop; then the sum of the walls. Exit 1 on
any difference. scripts/keep_runs compares a kept metrics.csv byte for byte, which a table of an
older format (fewer columns, t to 9 digits) never passes; this reads the columns instead.
Standard library only.

Usage: bench/compare_kept.py SWEEP_FOLDER [KEPT_FOLDER]
"""
import csv
import json
import os
import sys


def main():
    new = sys.argv[1]
    kept = sys.argv[2] if len(sys.argv) > 2 else os.path.join(
        os.path.dirname(os.path.abspath(__file__)), '..', 'gallery', 'paper', 'kept')
    total, total_steps, all_same = 0.0, 0, True
    for name in sorted(os.listdir(new)):
        summary = os.path.join(new, name, 'summary.json')
        if not os.path.exists(summary) or not os.path.isdir(os.path.join(kept, name)):
            continue
        a = json.load(open(summary))
        b = json.load(open(os.path.join(kept, name, 'summary.json')))
        same = all(a[k] == b[k] for k in ('steps', 'state_hash', 'gas_hash', 'sim_time_s'))
        ra = list(csv.DictReader(open(os.path.join(new, name, 'metrics.csv'))))
        rb = list(csv.DictReader(open(os.path.join(kept, name, 'metrics.csv'))))
        common = [k for k in rb[0] if k in ra[0] and k not in ('wall_s', 't')]
        def same_row(x, y):
            return (all(x[k] == y[k] or y[k] == 'nan' for k in common) and
                    '%.9g' % float(x['t']) == '%.9g' % float(y['t']))
        rows = len(ra) == len(rb) and all(same_row(x, y) for x, y in zip(ra, rb))
        n = a['steps']
        parts = {k: round(1e3 * v / n, 2) for k, v in a['timers_s'].items()}
        print(name, n, round(a['sim_time_s'] * 1e3, 2), 'ms', round(a['wall_s']), 's',
              round(1e3 * a['wall_s'] / n, 2), 'ms/step', 'same' if same else 'DIFFERENT',
              'rows same' if rows else 'ROWS DIFFER', a['state_hash'], parts, a.get('stop'))
        total += a['wall_s']
        total_steps += n
        all_same = all_same and same and rows
    print('sum of walls', round(total), 's, steps', total_steps)
    return 0 if all_same else 1


if __name__ == '__main__':
    sys.exit(main())
