#!/usr/bin/env python3
"""Instructions of a hot loop grouped by how often each ran, per unit of work.

Usage: scripts/ir-by-count.py CALLGRIND_OUT BINARY UNITS [--list]

CALLGRIND_OUT comes from `valgrind --tool=callgrind --dump-instr=yes --toggle-collect=PATTERN
--callgrind-out-file=CALLGRIND_OUT BINARY ARGS`; UNITS is the number of expansions (or settled
cells) the run made. Instructions that ran the same number of times per unit belong to the same
part of the loop (once per expansion, once per move looked at, once per improved successor, …),
so each group's count and size say where the instructions go. `--list` prints the hot
instructions themselves, disassembled by objdump, with their count per unit.
"""

import collections
import re
import subprocess
import sys


def counts(path):
    """Self instruction counts per address (the costs of call lines are inclusive: skipped)."""
    per_address = collections.Counter()
    address, after_call = 0, False
    for line in open(path, encoding="utf-8"):
        line = line.strip()
        if line.startswith("calls="):
            after_call = True
            continue
        if "=" in line.split(" ")[0]:
            continue
        m = re.match(r"^(0x[0-9a-f]+|[+-]\d+|\*)\s+\S+\s+(\d+)", line)
        if not m:
            continue
        step = m.group(1)
        if step.startswith("0x"):
            address = int(step, 16)
        elif step != "*":
            address += int(step)
        if after_call:
            after_call = False
        else:
            per_address[address] += int(m.group(2))
    return per_address


def listing(binary, per_address, units, floor):
    """objdump's lines of the hot ranges, each with its count per unit."""
    hot = sorted(a for a, c in per_address.items() if c >= floor * units)
    ranges = []
    for a in hot:
        if ranges and a - ranges[-1][1] < 400:
            ranges[-1][1] = a
        else:
            ranges.append([a, a])
    for lo, hi in ranges:
        out = subprocess.run(
            ["objdump", "-d", "--no-show-raw-insn", "-C", f"--start-address={lo}",
             f"--stop-address={hi + 16}", binary],
            capture_output=True, text=True, check=True,
        ).stdout
        for line in out.splitlines():
            head = line.split(":", 1)[0].strip()
            if re.fullmatch(r"[0-9a-f]+", head) and per_address.get(int(head, 16)):
                print(f"{per_address[int(head, 16)] / units:8.2f} {line}")
        print("----")


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    path, binary, units = sys.argv[1], sys.argv[2], float(sys.argv[3])
    per_address = counts(path)
    total = sum(per_address.values())
    groups = collections.Counter()
    sizes = collections.Counter()
    for c in per_address.values():
        key = round(c / units, 2)
        groups[key] += c / units
        sizes[key] += 1
    print(f"{total} Ir, {total / units:.1f} per unit")
    print("runs per unit  instructions  Ir per unit")
    for key, ir in sorted(groups.items(), key=lambda kv: -kv[1]):
        if ir >= 0.5:
            print(f"{key:13.2f}  {sizes[key]:12d}  {ir:11.1f}")
    if "--list" in sys.argv[4:]:
        listing(binary, per_address, units, 0.3)


if __name__ == "__main__":
    main()
