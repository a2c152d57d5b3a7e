"""Checks the exports of a run with the peers that define their formats.

  export_check.py notebook  NOTEBOOK CSLENS RUN   nbformat.validate, unique ids, executed headlessly by
                                                  nbclient; PC1's explained variance equals cslens pca --json
  export_check.py projector DIR                   the projector files parse back and agree
  export_check.py html      PAGE POINTS SHOT      headless Chromium: no script error, POINTS plotted
                                                  points, a screenshot that is not blank

Exits non-zero with a message on the first failure; prints what it checked.
"""
import json
import math
import os
import re
import subprocess
import sys
import tempfile


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def check_notebook(path, cslens, run):
    import nbformat
    import nbclient

    nb = nbformat.read(path, as_version=4)
    nbformat.validate(nb)
    if (nb.nbformat, nb.nbformat_minor) != (4, 5):
        fail(f"nbformat {nb.nbformat}.{nb.nbformat_minor}, expected 4.5")
    ids = [c.id for c in nb.cells]
    if len(set(ids)) != len(ids):
        fail(f"cell ids are not unique: {ids}")
    prefilled = sum(1 for c in nb.cells if c.cell_type == "code"
                    for o in c.outputs if "image/png" in o.get("data", {}))
    os.environ["PYDEVD_DISABLE_FILE_VALIDATION"] = "1"
    client = nbclient.NotebookClient(nb, timeout=300, kernel_name="python3",
                                     resources={"metadata": {"path": os.path.dirname(os.path.abspath(path))}})
    client.execute()  # raises CellExecutionError naming the cell on any error
    text = "".join(o.get("text", "") for c in nb.cells if c.cell_type == "code" for o in c.outputs
                   if o.output_type == "stream")
    plots = sum(1 for c in nb.cells if c.cell_type == "code" for o in c.outputs if "image/png" in o.get("data", {}))
    print(f"notebook: valid nbformat 4.5, {len(nb.cells)} cells, {prefilled} pre-filled figures, "
          f"executed with {plots} plots")
    m = re.search(r"PC1 explained_variance_ratio \(all trained Cs\(0\)\): ([0-9.eE+-]+)", text)
    if os.path.exists(os.path.join(run, "model.h5")) and "fig9" in ids:
        if not m:
            fail("the notebook printed no explained variance of PC1")
        out = subprocess.run([cslens, "pca", "--points", os.path.join(run, "model.h5") + ":/cs0", "--json"],
                             capture_output=True, text=True, check=True).stdout
        ref = json.loads(out)["explained_variance_ratio"][0]
        if abs(float(m.group(1)) - ref) > 1e-8:
            fail(f"notebook PC1 ratio {m.group(1)} != cslens pca {ref}")
        print(f"notebook: PC1 explains {float(m.group(1)):.9f} of the variance, as cslens pca --json says ({ref:.9f})")
    if plots < prefilled:
        fail(f"executing gave {plots} plots, fewer than the {prefilled} pre-filled ones")


def read_tsv(path, header):
    with open(path, encoding="utf-8") as f:
        rows = [line.rstrip("\n").split("\t") for line in f]
    return (rows[0], rows[1:]) if header else (None, rows)


def check_projector(d):
    from PIL import Image

    config = open(os.path.join(d, "projector_config.pbtxt")).read()
    blocks = re.findall(r"embeddings \{(.*?)\n\}", config, re.S)
    if len(blocks) != 4:
        fail(f"{len(blocks)} embeddings in projector_config.pbtxt, expected 4")
    for b in blocks:
        files = re.findall(r'(?:tensor_path|metadata_path|image_path): "([^"]+)"', b)
        for f in files:
            if os.path.isabs(f) or not os.path.exists(os.path.join(d, f)):
                fail(f"projector_config.pbtxt names {f}, not a file beside it")
        shape = [int(x) for x in re.findall(r"tensor_shape: (\d+)", b)]
        tensor = re.search(r'tensor_path: "([^"]+)"', b).group(1)
        meta = re.search(r'metadata_path: "([^"]+)"', b).group(1)
        _, rows = read_tsv(os.path.join(d, tensor), header=False)
        head, mrows = read_tsv(os.path.join(d, meta), header=True)
        if len(rows) != len(mrows) or shape != [len(rows), len(rows[0])]:
            fail(f"{tensor}: {len(rows)} rows of {len(rows[0])}, {meta}: {len(mrows)} rows, tensor_shape {shape}")
        if any(len(r) != shape[1] for r in rows) or any(not math.isfinite(float(v)) for r in rows for v in r):
            fail(f"{tensor}: ragged or non-finite rows")
        if any(len(r) != len(head) for r in mrows):
            fail(f"{meta}: rows with another number of columns than the header")
        if "__seq_next__" in head:
            k = head.index("__seq_next__")
            nxt = [r[k] for r in mrows]
            if any(v != "" and not (0 <= int(v) < len(mrows)) for v in nxt):
                fail(f"{meta}: __seq_next__ outside the rows")
            if sum(v == "" for v in nxt) == 0:
                fail(f"{meta}: no sequence ends")
        sprite = re.search(r'image_path: "([^"]+)"', b)
        if sprite:
            dims = [int(x) for x in re.findall(r"single_image_dim: (\d+)", b)]
            img = Image.open(os.path.join(d, sprite.group(1)))
            cols = math.ceil(math.sqrt(len(rows)))
            if img.size != (cols * dims[0], cols * dims[1]) or max(img.size) > 8192:
                fail(f"sprite {img.size}, expected {cols} x {dims}")
            print(f"projector: sprite {img.size[0]} x {img.size[1]} px = {cols} x {dims[0]} px thumbnails")
        print(f"projector: {tensor} {shape[0]} x {shape[1]}, {meta} with columns {', '.join(head)}")


def chromium(*args):
    with tempfile.TemporaryDirectory(prefix="cslens-chromium-") as profile:  # removed afterwards
        flags = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync",
                 "--user-data-dir=" + profile]
        return subprocess.run(["chromium", *flags, *args], capture_output=True, text=True, timeout=120)


def check_html(page, points, shot):
    from PIL import Image

    url = "file://" + os.path.abspath(page)
    dom = chromium("--virtual-time-budget=5000", "--dump-dom", url).stdout
    status = re.search(r'<body[^>]*data-status="(\w+)"', dom)
    if not status or status.group(1) != "ready":
        fail(f"the page's script did not finish: body data-status = {status.group(1) if status else None}")
    errors = re.search(r'<div id="errors">(.*?)</div>', dom, re.S).group(1)
    if errors.strip():
        fail("script errors: " + errors)
    plotted = len(re.findall(r'<path [^>]*class="pt"', dom))
    if plotted != int(points):
        fail(f"{plotted} points plotted, the run has {points}")
    # The view's state from the URL, the selected point's frames, the trajectories, the exports.
    dom = chromium("--virtual-time-budget=5000", "--dump-dom", url + "#sel=experiment/A_X&traj=1&t=50&selftest=1").stdout
    m = re.search(r'<pre id="selftest" hidden="">(.*?)</pre>', dom, re.S)
    if not m:
        fail("the self-test of the page's exports did not run")
    st = json.loads(m.group(1).replace("&amp;", "&"))
    if st["csv_rows"] != int(points) or st["svg_points"] != int(points) or st["trajectories"] != int(points):
        fail(f"exports of the view: {st}, expected {points} rows, points and trajectories")
    if st["png_bytes"] < 1000:
        fail(f"the view's PNG export gave {st['png_bytes']} bytes")
    if (st["selected"] and st["details_images"] < 2) or "t=50" not in st["hash"] or "traj=1" not in st["hash"]:
        fail(f"the URL's state was not applied: {st}")
    print(f"html: from the URL, A_X selected ({st['details_images']} frames shown), trajectories at t = 50; "
          f"CSV {st['csv_rows']} rows, SVG {st['svg_points']} points, PNG {st['png_bytes']} bytes")
    if "http://" in open(page).read().replace("http://www.w3.org/2000/svg", ""):
        fail("the page refers to the network")
    chromium("--window-size=1300,1500", "--virtual-time-budget=5000", "--screenshot=" + shot,
             url + "#sel=" + "experiment/A_X")
    img = Image.open(shot).convert("RGB")
    colours = len(set(img.getdata()))
    if colours < 50:
        fail(f"the screenshot {shot} is nearly blank ({colours} colours)")
    print(f"html: {plotted} points plotted, no script error; screenshot {shot} ({colours} colours)")


if __name__ == "__main__":
    kind = sys.argv[1]
    if kind == "notebook":
        check_notebook(*sys.argv[2:5])
    elif kind == "projector":
        check_projector(sys.argv[2])
    elif kind == "html":
        check_html(*sys.argv[2:5])
    else:
        fail("unknown check " + kind)
    print("ok")
