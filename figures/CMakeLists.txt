# figures: library target added with its first sources.
