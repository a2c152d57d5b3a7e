# lib/mtrnn: library target added with its first sources.
