"""Remove the stored widget state from notebooks (``make notebooks`` runs this after executing them).

The live 3D view is an anywidget whose state holds meshcat's viewer bundle (about 0.9 MB), so a
notebook saved with its widget state grows by that much per view. Without it a reader with no
kernel sees each view's one-line note instead. Usage: ``python tools/strip_widget_state.py NB...``
"""

import json
import sys
from pathlib import Path


def strip(path: Path) -> bool:
    """Drop ``metadata.widgets`` from the notebook at ``path``; True if it had any."""
    nb = json.loads(path.read_text(encoding="utf-8"))
    if "widgets" not in nb.get("metadata", {}):
        return False
    del nb["metadata"]["widgets"]
    path.write_text(json.dumps(nb, indent=1, ensure_ascii=False) + "\n", encoding="utf-8")
    return True


if __name__ == "__main__":
    for arg in sys.argv[1:]:
        if strip(Path(arg)):
            print(f"{arg}: widget state removed")
