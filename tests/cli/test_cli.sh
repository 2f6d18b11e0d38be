#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# CLI contract of host_sim: exit codes, messages, files, JSON.
# usage: test_cli.sh PATH/TO/host_sim
set -u
HS=$1
PY=/usr/bin/python3
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fails=0
pass=0

# expect RC REGEX -- command...: exit code RC and stderr+stdout matching REGEX
expect() {
    local rc=$1 re=$2
    shift 3
    local out got
    out=$("$@" 2>&1)
    got=$?
    if [ "$got" -ne "$rc" ] || ! grep -Eq -- "$re" <<<"$out"; then
        echo "FAIL: '$*' -> rc $got (want $rc), output:"
        sed 's/^/    /' <<<"$out" | head -5
        fails=$((fails + 1))
    else
        pass=$((pass + 1))
    fi
}

check() { # check DESCRIPTION command...: command must succeed
    local d=$1
    shift
    if "$@"; then pass=$((pass + 1)); else echo "FAIL: $d"; fails=$((fails + 1)); fi
}

expect 0 "usage: host_sim" -- "$HS" --help
expect 0 "--noise-seed" -- "$HS" run --help
expect 2 "usage: host_sim" -- "$HS"
expect 2 "unknown command 'fly'" -- "$HS" fly
expect 2 "unknown option '--bogus'" -- "$HS" run --bogus
expect 2 "--delta must be > 0" -- "$HS" run --delta 0
expect 2 "--delta must be > 0" -- "$HS" run --delta -3
expect 2 "not a finite number" -- "$HS" run --delta nan
expect 2 "not a finite number" -- "$HS" run --delta inf
expect 2 "not a finite number" -- "$HS" run --delta abc
expect 2 "not a finite number" -- "$HS" run --delta 1/0
expect 2 "not a finite number" -- "$HS" run --delta 2x
expect 2 "needs a value" -- "$HS" run --delta
expect 2 "--vary: unknown value .sideways. \(one of: design, payload\)" -- "$HS" run --vary sideways
expect 2 "--controller: unknown value .warp. \(one of: paper, robust, pid\)" -- "$HS" run --controller warp
expect 2 "--trajectory: unknown value .square. \(one of: move, sine, multi\)" -- "$HS" run --trajectory square
expect 2 "noise-counts must be >= 0" -- "$HS" run --noise-counts -1
expect 2 "non-negative integer" -- "$HS" run --noise-seed -4
expect 2 "duration must be" -- "$HS" run --duration 0
expect 2 "counts-per-rev" -- "$HS" run --counts-per-rev 2
expect 1 "cannot write '/nonexistent/x.csv'" -- "$HS" run --csv /nonexistent/x.csv
expect 1 "cannot write" -- "$HS" sweep --unchecked --json /nonexistent/s.json
expect 2 "unknown option" -- "$HS" sweep --delta 2
expect 0 "E% =" -- "$HS" run --delta 1/20

# The drive's combination and move rules apply by default (a one-line
# refusal naming the rule, exit 2, nothing run or written); --unchecked runs
# the set anyway (the paper's experiment).
expect 2 "^host_sim: error: the drive refuses this set: rule hold_hunts .*--unchecked runs it$" \
    -- "$HS" run --param lambda=200
expect 2 "rule vel_loop" -- "$HS" run --delta 20
expect 2 "rule vel_loop" -- "$HS" run --delta 20 --arith fixed
expect 2 "rule hold_loose" -- "$HS" run --param rho=0.9
expect 2 "rule u_limit" -- "$HS" run --param rho=2 --param u_limit=1.9
expect 2 "the drive refuses this move \(1 rad in 1 s" -- "$HS" run --delta 10
expect 2 "refuses this move \(1 rad in 0.05 s" -- "$HS" run --move-time 0.05
expect 2 "refuses segment 1 of the multi move" -- "$HS" run --trajectory multi --delta 10
expect 0 "E% =" -- "$HS" run --param rho=2 --param u_limit=2
expect 0 "E% =" -- "$HS" run --delta 20 --unchecked
expect 0 "E% =" -- "$HS" run --param lambda=200 --unchecked --duration 2
expect 0 "E% =" -- "$HS" run --controller robust --delta 20
expect 2 "^host_sim: error: row delta 10 \(Table 1\): the drive refuses this move" \
    -- "$HS" sweep --json "$T/refused.json"
check "a refused sweep writes nothing" test ! -e "$T/refused.json"
expect 0 "Table 2" -- "$HS" sweep --vary payload

# run --json: one object with the documented fields and sane values
"$HS" run --delta 2 --json >"$T/run.json"
check "run --json fields" $PY - "$T/run.json" <<'PYEOF'
import json, sys
r = json.load(open(sys.argv[1]))
need = ["controller", "arith", "delta", "vary", "trajectory", "max_error_pct",
        "final_error_counts", "stable", "u_max_abs_v", "chatter_rms_v"]
missing = [k for k in need if k not in r]
assert not missing, missing
assert r["controller"] == "paper" and r["vary"] == "design" and r["delta"] == 2
assert r["stable"] is True and 0 < r["max_error_pct"] < 100 and r["u_max_abs_v"] <= 10
PYEOF

# run --csv: header and one row per tick
"$HS" run --duration 2 --csv "$T/run.csv" >/dev/null
check "csv header" grep -qx "t_s,theta_ref_rad,theta_rad,theta_meas_rad,omega_est_rad_s,u_v,s" \
    <(head -1 "$T/run.csv")
check "csv rows" test "$(($(wc -l <"$T/run.csv") - 1))" -eq 2000

# seeded noise replays exactly; another seed differs
a=$("$HS" run --noise-counts 1 --noise-seed 7 --json)
b=$("$HS" run --noise-counts 1 --noise-seed 7 --json)
c=$("$HS" run --noise-counts 1 --noise-seed 8 --json)
check "same seed, same run" test "$a" = "$b"
check "other seed, other run" test "$a" != "$c"

# sweep: 13 rows, both tables, JSON and per-row CSVs
"$HS" sweep --unchecked --json "$T/sweep.json" --csv-dir "$T/csv" >"$T/sweep.txt"
check "sweep prints both tables" grep -q "Table 2" "$T/sweep.txt"
check "sweep json" $PY - "$T/sweep.json" <<'PYEOF'
import json, os, sys
runs = json.load(open(sys.argv[1]))["runs"]
assert len(runs) == 13, len(runs)
assert sorted(r["table"] for r in runs) == [1] * 7 + [2] * 6
assert all(os.path.getsize(r["csv"]) > 0 for r in runs)
assert {round(r["delta"], 6) for r in runs} == {round(d, 6) for d in
        [1, 2, 3, 5, 10, 15, 20, 1/2, 1/3, 1/5, 1/10, 1/15, 1/20]}
PYEOF

# plant: open loop from a voltage profile
printf 't_s,u_v\n0,2\n0.5,-2\n1.0,0\n1.5,0\n' >"$T/in.csv"
expect 0 "" -- "$HS" plant --input "$T/in.csv" --output "$T/out.csv"
check "plant output header" grep -qx "t_s,theta_rad,omega_rad_s" <(head -1 "$T/out.csv")
check "plant output rows" test "$(($(wc -l <"$T/out.csv") - 1))" -eq 4
check "plant moved then stopped" $PY - "$T/out.csv" <<'PYEOF'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert float(rows[0]["theta_rad"]) == 0 and float(rows[1]["theta_rad"]) > 0.1
assert float(rows[3]["omega_rad_s"]) == 0.0  # coasted to a stop, stuck
PYEOF
"$HS" plant --input "$T/in.csv" --output "$T/heavy.csv" --payload-ratio 10
check "heavier payload moves less" $PY - "$T/out.csv" "$T/heavy.csv" <<'PYEOF'
import csv, sys
a, b = (list(csv.DictReader(open(p))) for p in sys.argv[1:3])
assert float(b[1]["theta_rad"]) < float(a[1]["theta_rad"])
PYEOF
expect 2 "cannot read" -- "$HS" plant --input "$T/missing.csv" --output "$T/o.csv"
printf 'time,volts\n0,1\n' >"$T/badhdr.csv"
expect 2 "expected 't_s,u_v'" -- "$HS" plant --input "$T/badhdr.csv" --output "$T/o.csv"
printf 't_s,u_v\n0,1\n0.2,1\n0.1,1\n' >"$T/nonmono.csv"
expect 2 "line 4: time 0.1 does not increase" -- "$HS" plant --input "$T/nonmono.csv" --output "$T/o.csv"
printf 't_s,u_v\n0,x\n' >"$T/nonnum.csv"
expect 2 "finite voltage" -- "$HS" plant --input "$T/nonnum.csv" --output "$T/o.csv"
expect 1 "cannot write" -- "$HS" plant --input "$T/in.csv" --output /nonexistent/o.csv
expect 2 "payload-ratio must be > 0" -- "$HS" plant --input "$T/in.csv" --output "$T/o.csv" --payload-ratio 0
expect 2 "needs --input" -- "$HS" plant --output "$T/o.csv"

echo "$pass passed, $fails failed"
[ "$fails" -eq 0 ]
