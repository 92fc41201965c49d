#!/bin/sh
# Runs every target in turn, one process at a time (the machine is shared):
#   fuzz/run_all.sh [SECONDS_EACH] [TARGET...]
# The nightly flags cargo-fuzz passes (-Zsanitizer) need RUSTC_BOOTSTRAP=1 on a stable toolchain.
# libFuzzer runs in this process and logs to fuzz/logs/<target>.log (its `#N DONE` line is the
# execution count), so two of these may run at once on different targets. Crashes land in
# fuzz/artifacts/<target>/.
# SANITIZER (default none) is cargo-fuzz's `-s`. The parsers are safe Rust, whose bounds checks
# and (cargo-fuzz's default) debug assertions already panic, and cargo-fuzz does not instrument
# the C libraries (sqlite, zstd, lz4) with ASan anyway; ASan made these targets 2 to 14 times
# slower. thin_graph reaches the thinning's unsafe SIMD kernels: run it with SANITIZER=address.
set -u
cd "$(dirname "$0")"
sanitizer=${SANITIZER:-none}
seconds=${1:-600}
[ $# -gt 0 ] && shift
targets=${*:-"thin_graph map_server_read carmen_parse pgm_read world_parse scenario_parse graph_geojson_read grey_read bag_mcap_read bag_db3_read relations_read settings_parse graph_json_read"}
mkdir -p logs
# The bag and map_server targets write each input to a file: on tmpfs that costs no disk.
[ -d /dev/shm ] && export TMPDIR="${TMPDIR:-/dev/shm}"
for t in $targets; do
    mkdir -p "corpus/$t"
    # A sqlite file is pages of at least 512 bytes: its seed is 14 kB.
    case $t in bag_db3_read) max_len=32768 ;; *) max_len=8192 ;; esac
    RUSTC_BOOTSTRAP=1 cargo fuzz run -s "$sanitizer" "$t" "corpus/$t" "seeds/$t" -- \
        -max_total_time="$seconds" -timeout=1 -max_len="$max_len" \
        -print_final_stats=1 >"logs/$t.log" 2>&1
    status=$?
    echo "$t exit $status $(grep -E '^#[0-9]+[[:space:]]+DONE' "logs/$t.log" | tail -1)"
done
