"""examples/notebooks/drop.ipynb runs from top to bottom and draws its plots."""

from __future__ import annotations

import pytest

from conftest import REPO


def test_notebook_runs(tmp_path):
    nbformat = pytest.importorskip("nbformat")
    nbclient = pytest.importorskip("nbclient")
    nb = nbformat.read(REPO / "examples" / "notebooks" / "drop.ipynb", as_version=4)
    nbclient.NotebookClient(nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}).execute()
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs]
    assert not [o for o in outputs if o.output_type == "error"]
    images = [o for o in outputs if o.output_type == "display_data" and "image/png" in o.get("data", {})]
    # the orbit, the full spectrum and the speeds (Result.plot_*), and the Result's own HTML
    assert len(images) == 3
    html = [o for o in outputs if "text/html" in o.get("data", {})]
    assert any("bbsim drop" in o["data"]["text/html"] and "<svg" in o["data"]["text/html"] for o in html)
    # the sweep's table: three runs, all ok
    table = nb.cells[-1].outputs[-1]["data"]["text/plain"]
    assert table.count(" ok ") == 3, table
