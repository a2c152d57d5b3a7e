# lib/nn: library target added with its first sources.
