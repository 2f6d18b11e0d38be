#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""check_param_doc.py MC_PARAM_DOC DOCS_CAN_MD [--write]

The parameter table of docs/can.md (between the markers
<!-- param-table begin --> and <!-- param-table end -->) must be what the
configuration schema prints (mc_param_doc). --write puts it there.
"""
import subprocess
import sys

BEGIN = "<!-- param-table begin (generated from firmware/core/mc_config_schema.h) -->"
END = "<!-- param-table end -->"


def main():
    if len(sys.argv) < 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    table = subprocess.run([sys.argv[1]], check=True, capture_output=True, text=True).stdout
    path = sys.argv[2]
    text = open(path, encoding="utf-8").read()
    if BEGIN not in text or END not in text:
        print(f"{path}: no generated parameter table markers", file=sys.stderr)
        return 1
    head, rest = text.split(BEGIN, 1)
    body, tail = rest.split(END, 1)
    want = "\n" + table
    if "--write" in sys.argv[3:]:
        open(path, "w", encoding="utf-8").write(head + BEGIN + want + END + tail)
        return 0
    if body != want:
        print(f"{path}: the parameter table differs from the schema; run\n"
              f"  {sys.argv[0]} {sys.argv[1]} {path} --write", file=sys.stderr)
        print("schema says:\n" + table, file=sys.stderr)
        return 1
    print("docs/can.md parameter table matches the schema")
    return 0


if __name__ == "__main__":
    sys.exit(main())
