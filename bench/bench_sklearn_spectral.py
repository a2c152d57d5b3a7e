#!/usr/bin/env python3
"""scikit-learn side of bench_analysis: SpectralClustering(affinity='nearest_neighbors') on the
same points. Usage: bench_sklearn_spectral.py points.npy K N_NEIGHBORS labels_out.npy
Prints the fit time in seconds: wall clock, then CPU time of the process (fit only; loading excluded)."""
import sys
import time

import numpy as np
from sklearn.cluster import SpectralClustering

x = np.load(sys.argv[1])
k, nn = int(sys.argv[2]), int(sys.argv[3])
t0, c0 = time.perf_counter(), time.process_time()
labels = SpectralClustering(n_clusters=k, affinity="nearest_neighbors", n_neighbors=nn, random_state=0).fit(x).labels_
t1, c1 = time.perf_counter(), time.process_time()
np.save(sys.argv[4], labels.astype(np.float64))
print("%.3f %.3f" % (t1 - t0, c1 - c0))
