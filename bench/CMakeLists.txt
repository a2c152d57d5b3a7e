# bench/: benchmark programs; see RESULTS.md.
