"""Where the committed network and its derived files live (a leaf module: no package imports)."""

from __future__ import annotations

from pathlib import Path

PACKAGE_DIR = Path(__file__).resolve().parent
NET_NAME = "i24_westbound"
DEFAULT_NET = PACKAGE_DIR / f"{NET_NAME}.net.xml"
#: The same stretch continued by the real downstream bottleneck corridor (``boundary.kind =
#: "bottleneck"``; ``sources/i24_downstream.toml``).
BOTTLENECK_NET = PACKAGE_DIR / f"{NET_NAME}_bottleneck.net.xml"
DEFAULT_PLAIN_DIR = PACKAGE_DIR / "plain"
DEFAULT_SEGMENTS = PACKAGE_DIR / f"{NET_NAME}.segments.csv"
