#!/usr/bin/env python3
"""The README's agreement table from a `facet check --json REPORT` report (README, Agreement,
measured): one row per model and material.

Usage: scripts/agreement-table.py REPORT.json
"""
import json
import sys


def rel(x):
    return "%.3g" % x


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    with open(sys.argv[1]) as f:
        report = json.load(f)
    print("| model | kind | exp/log/pow | lavapipe vs CPU ulp | CPU vs ref p99 ulp | CPU vs ref rel "
          "| lavapipe vs ref rel | NaN/Inf mismatches | over tolerance "
          "| SPIR-V instructions (spirv-opt) | result |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for m in report["models"]:
        vc, cr, vr = m["vulkan_cpu"], m["cpu_reference"], m["vulkan_reference"]
        pairs = (vc, cr, vr)
        spirv = m["spirv_instructions"]
        print("| `%s` | %s | %s | %d / %d | %d | %s | %s | %d | %d | %d → %d | %s |" % (
            m["name"], m["kind"], "yes" if m["transcendental"] else "no",
            vc["max_ulp"], vc["p99_ulp"], cr["p99_ulp"], rel(cr["max_rel"]), rel(vr["max_rel"]),
            sum(p["nonfinite_mismatch"] for p in pairs), sum(p["over_tolerance"] for p in pairs),
            spirv["unoptimized"], spirv["optimized"], "ok" if m["pass"] else "FAILS"))


if __name__ == "__main__":
    main()
