#!/bin/sh
# tdk beside LIGGGHTS-PUBLIC on the peer bed (examples/dem_peer_bed.toml), timed in turn in one
# invocation, three times each, on 1 thread and 2: both figures and the ratio of the medians.
# Skips (exit 0) when no `liggghts` is installed. Options go to `bench/peer.py speed` (--steps N,
# --repeats N, --threads 1 2, --own, --study FILE); $TDK names the tdk binary (default build/ci).
exec python3 "$(dirname "$0")/peer.py" speed "$@"
