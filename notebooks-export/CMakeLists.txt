# notebooks-export: library target added with its first sources.
