"""Summarise ``mutmut results --all true``: killed / total, and each function's mutants that
were not killed. ``python tools/mutation_summary.py RESULTS [SECONDS]`` (./dev mutate runs it)."""

import collections
import re
import sys


def main(path, seconds=None):
    statuses = {}
    with open(path) as f:
        for line in f:
            match = re.match(r"\s*(\S+)__mutmut_\d+: (.+)", line)
            if match:
                statuses.setdefault(match.group(2).strip(), []).append(match.group(1))
    total = sum(len(v) for v in statuses.values())
    killed = len(statuses.get("killed", []))
    print(f"mutation score of luts/: {killed} killed / {total} mutants"
          + (f" in {seconds} s" if seconds else ""))
    for status, functions in sorted(statuses.items()):
        if status != "killed":
            counts = collections.Counter(functions)
            print(f"  {status}: " + ", ".join(f"{name} ({n})" for name, n in counts.most_common()))
    print("each mutant: mutmut show NAME, from out/mutate")
    return 0 if total else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], *sys.argv[2:]))
