#!/bin/sh
# tdk's EEPA beside LIGGGHTS-PUBLIC's `model edinburgh` on the peer bed (examples/dem_peer_bed_eepa.toml;
# the deck is generated from it, bench/liggghts/in.peer_eepa is a copy), timed in turn in one invocation,
# three times each, on one thread / one MPI rank: both figures and the ratio of the medians. Skips (exit
# 0) when no `liggghts` is installed. Options go to `bench/peer.py speed` (--steps N, --repeats N);
# $TDK names the tdk binary (default build/ci).
here=$(dirname "$0")
exec python3 "$here/peer.py" speed --study "$here/../examples/dem_peer_bed_eepa.toml" --threads 1 "$@"
