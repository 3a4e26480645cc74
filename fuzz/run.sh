#!/bin/sh
# Fuzz the deck parser for $1 seconds (default 60), seeded with the example decks and
# the bad-deck corpus; new inputs go to fuzz/corpus/deck, crashes to fuzz/artifacts/deck.
# Needs a nightly toolchain and cargo-fuzz (cargo install cargo-fuzz).
set -eu
cd "$(dirname "$0")/.."
mkdir -p fuzz/corpus/deck
exec cargo +nightly fuzz run deck fuzz/corpus/deck examples/decks tests/bad_decks -- \
    -max_total_time="${1:-60}" -max_len=20000 -rss_limit_mb=4096 -print_final_stats=1
