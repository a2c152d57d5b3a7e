#!/usr/bin/env python3
"""Reference values from scikit-learn / scipy for tests/analysis_sklearn_test.cpp.

Usage: sklearn_reference.py DIR [SECTION]
(DIR/manifest.json lists the cases; writes DIR/reference.json, or DIR/reference_SECTION.json with
only that section: pca, labels, points, kmeans, ward or spectral)

PCA is computed with svd_solver="full". scikit-learn < 1.5 (Debian 12 ships 1.2) flips signs with
the U-based rule (largest |score| per component positive); the >= 1.5 rule (largest |entry| of each
component positive) is applied here by hand so that both conventions are checked against the
installed version. Purity has no scikit-learn function; it is computed from contingency_matrix.
"""
import json
import os
import sys

import numpy as np
import sklearn
from scipy.cluster.hierarchy import linkage
from sklearn import metrics
from sklearn.cluster import AgglomerativeClustering, KMeans, SpectralClustering
from sklearn.decomposition import PCA
from sklearn.metrics.cluster import contingency_matrix


def legacy_to_component_rule(components, scores):
    """Flip each axis so that its entry of largest magnitude is positive (sklearn >= 1.5)."""
    signs = np.sign(components[np.arange(components.shape[0]), np.argmax(np.abs(components), axis=1)])
    signs[signs == 0] = 1
    return components * signs[:, None], scores * signs[None, :]


def legacy_rule(components, scores):
    """Largest |training score| per component positive (sklearn < 1.5), whatever the version."""
    signs = np.sign(scores[np.argmax(np.abs(scores), axis=0), np.arange(scores.shape[1])])
    signs[signs == 0] = 1
    return components * signs[:, None], scores * signs[None, :]


def main(d, section=None):
    man = json.load(open(os.path.join(d, "manifest.json")))
    if section:
        man = {k: (v if k == section else []) for k, v in man.items()}
    load = lambda name: np.load(os.path.join(d, name))
    out = {"sklearn_version": sklearn.__version__, "pca": [], "labels": [], "points": [], "kmeans": [],
           "ward": [], "spectral": []}
    for c in man["pca"]:
        x, new = load(c["x"]), load(c["new"])
        p = PCA(svd_solver="full").fit(x)
        scores = p.transform(x)
        comp_l, scores_l = legacy_rule(p.components_, scores)  # identity on sklearn < 1.5
        comp_c, scores_c = legacy_to_component_rule(comp_l, scores_l)
        new_c = (new - p.mean_) @ comp_c.T
        w = PCA(svd_solver="full", whiten=True).fit(x)
        wl_comp, wl_scores = legacy_rule(w.components_, w.transform(x))
        out["pca"].append({
            "mean": p.mean_.tolist(), "explained_variance": p.explained_variance_.tolist(),
            "explained_variance_ratio": p.explained_variance_ratio_.tolist(),
            "components_legacy": comp_l.tolist(), "scores_legacy": scores_l.tolist(),
            "components_component": comp_c.tolist(), "scores_component": scores_c.tolist(),
            "new_component": new_c.tolist(), "whitened_legacy": wl_scores.tolist()})
    for c in man["labels"]:
        t, q = load(c["truth"]).astype(int), load(c["pred"]).astype(int)
        h, cm, v = metrics.homogeneity_completeness_v_measure(t, q)
        ct = contingency_matrix(t, q)
        out["labels"].append({
            "ari": metrics.adjusted_rand_score(t, q),
            "nmi": metrics.normalized_mutual_info_score(t, q, average_method="arithmetic"),
            "ami": metrics.adjusted_mutual_info_score(t, q, average_method="arithmetic"),
            "homogeneity": h, "completeness": cm, "v_measure": v,
            "purity": float(ct.max(axis=0).sum() / ct.sum())})
    for c in man["points"]:
        x, y = load(c["x"]), load(c["y"]).astype(int)
        out["points"].append({"silhouette": metrics.silhouette_score(x, y),
                              "davies_bouldin": metrics.davies_bouldin_score(x, y),
                              "calinski_harabasz": metrics.calinski_harabasz_score(x, y)})
    for c in man["kmeans"]:
        x = load(c["x"])
        km = KMeans(n_clusters=c["k"], n_init=c["n_init"], random_state=0, algorithm="lloyd").fit(x)
        out["kmeans"].append({"inertia": float(km.inertia_)})
    for c in man["ward"]:
        x = load(c["x"])
        z = linkage(x, method="ward")
        lab = AgglomerativeClustering(n_clusters=c["k"], linkage="ward").fit(x).labels_
        out["ward"].append({"heights": z[:, 2].tolist(), "sizes": z[:, 3].tolist(), "labels": lab.tolist()})
    for c in man["spectral"]:
        x = load(c["x"])
        sc = SpectralClustering(n_clusters=c["k"], affinity="nearest_neighbors", n_neighbors=c["n_neighbors"],
                                random_state=0).fit(x)
        out["spectral"].append({"labels": sc.labels_.tolist()})
    name = "reference_%s.json" % section if section else "reference.json"
    json.dump(out, open(os.path.join(d, name), "w"))


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2] if len(sys.argv) > 2 else None)
