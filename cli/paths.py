"""Where the checkout's folders are.  tririse runs from its source checkout (pip install -e .)."""
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]  # cli/ is the package tririse
GENERATED = REPO / "generated"
DEFAULT_PARAMS = REPO / "params" / "paper.toml"
PAPER_SCENARIO = REPO / "scenarios" / "paper.toml"
RESULTS = REPO / "results"
