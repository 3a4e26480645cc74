#!/bin/sh
# Fuzz for $1 seconds (default 60) the target $2 (default "deck": parse, validate, build,
# assemble; "run": small decks' analyses with checkpoints, outputs, a restart and plots),
# seeded with the example decks and the bad-deck corpus; new inputs go to
# fuzz/corpus/<target>, crashes to fuzz/artifacts/<target>.
# Needs a nightly toolchain and cargo-fuzz (cargo install cargo-fuzz).
set -eu
cd "$(dirname "$0")/.."
target="${2:-deck}"
mkdir -p "fuzz/corpus/$target"
exec cargo +nightly fuzz run "$target" "fuzz/corpus/$target" examples/decks tests/bad_decks -- \
    -max_total_time="${1:-60}" -max_len=20000 -rss_limit_mb=4096 -print_final_stats=1
