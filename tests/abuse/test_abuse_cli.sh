#!/bin/bash
# SPDX-License-Identifier: MIT
# CLI extremes of virtual_drive (issue 16.4/16.6): every bad input ends at
# once with exit 2 and one line naming the real limit.
# usage: test_abuse_cli.sh BINDIR WORKDIR
set -u
bin=$1/virtual_drive
work=$2
mkdir -p "$work"
fails=0
expect() { # expect NAME RC PATTERN -- CMD...
    local name=$1 want=$2 pat=$3
    shift 4
    local out rc
    out=$(timeout 20 "$@" 2>&1)
    rc=$?
    if [ "$rc" != "$want" ] || ! grep -q -- "$pat" <<<"$out" || [ "$(wc -l <<<"$out")" -gt 1 ]; then
        echo "FAIL $name: rc $rc (want $want), output: $out"
        fails=$((fails + 1))
    else
        echo "ok   $name: $out"
    fi
}
long=$(printf 'x%.0s' $(seq 1 600))
expect long_store 2 "it must have 1 to 507" -- "$bin" --can udp:47990 --store "$work/$long"
rm -f "$work/fifo"; mkfifo "$work/fifo"
expect fifo_store 2 "is not a regular file (a FIFO)" -- "$bin" --can udp:47990 --store "$work/fifo"
expect dir_store 2 "a directory" -- "$bin" --can udp:47990 --store "$work"
expect dev_store 2 "a device" -- "$bin" --can udp:47990 --store /dev/zero
expect node_range 2 "must be a number in \[1, 15\]" -- "$bin" --can udp:47990 --node 16
expect node_text 2 "not 'abc'" -- "$bin" --can udp:47990 --node abc
expect bad_udp 1 "1024 <= PORT <= 65527" -- "$bin" --can udp:99999
expect usage 2 "--force-overwrite" -- "$bin" --bogus
exit $((fails > 0))
