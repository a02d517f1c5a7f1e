"""``i24sim net build | info | plot``: the I-24 westbound network."""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path
from typing import TYPE_CHECKING

from .args import add_group

if TYPE_CHECKING:
    from i24sim.sumo_net.coordinate import MainlineCoordinate

# The handlers import the network modules (numpy, pandas, sumolib): ``i24sim --help`` stays light.


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``net`` command group."""
    cmds = add_group(
        sub, "net", "build, describe or plot the SUMO network", "net_command", "ACTION"
    )

    build = cmds.add_parser("build", help="regenerate the .net.xml from sumo_net/sources")
    build.add_argument("--facts", type=Path, help="facts table (default: the shipped I-24 one)")
    build.add_argument(
        "--out", type=Path, help="output folder (default: the committed sumo_net/ folder)"
    )
    build.set_defaults(func=_build)

    info = cmds.add_parser("info", help="length, lane sections, interchanges, TSE segments")
    info.add_argument("--net", type=Path, help="network (default: the committed I-24 net)")
    info.add_argument("--json", action="store_true", help="print one JSON object")
    info.set_defaults(func=_info)

    plot = cmds.add_parser("plot", help="PNG of the network in lon/lat, interchanges labelled")
    plot.add_argument("--net", type=Path, help="network (default: the committed I-24 net)")
    plot.add_argument("--out", type=Path, default=Path("i24_westbound.png"), help="PNG path")
    plot.set_defaults(func=_plot)


def _coordinate(net: Path | None) -> MainlineCoordinate:
    from i24sim.sumo_net.coordinate import MainlineCoordinate, default_coordinate

    if net is None:
        return default_coordinate()
    from i24sim.sumo_net.facts import load_facts

    facts = load_facts()
    return MainlineCoordinate.from_net(
        net, scale=facts.scale, s_start=facts.s_start, s_length=facts.length
    )


def _build(args: argparse.Namespace) -> int:
    from i24sim.sumo_net.binaries import version
    from i24sim.sumo_net.builder import build_network
    from i24sim.sumo_net.coordinate import MainlineCoordinate

    result = build_network(args.facts, args.out)
    coord = MainlineCoordinate.from_net(result.net)
    print(f"netconvert {version('netconvert')}: wrote {result.net}")
    print(f"  plain XML: {', '.join(str(p) for p in result.plain.values())}")
    print(f"  segments:  {result.segments}")
    print(f"  mainline:  {coord.length:.1f} m in {len(coord.edges)} edges")
    print(f"  with the downstream bottleneck corridor: {result.bottleneck}")
    return 0


def _info(args: argparse.Namespace) -> int:
    from i24sim.sumo_net.info import summarize

    summary = summarize(_coordinate(args.net))
    if args.json:
        print(
            json.dumps(
                {
                    "net": str(summary.net_path),
                    "length_m": round(summary.length, 2),
                    "location": summary.location,
                    "sections": summary.sections.to_dict(orient="records"),
                    "interchanges": [r.__dict__ for r in summary.ramps],
                    "segments": summary.segments.drop(columns="lanes").to_dict(orient="records"),
                },
                indent=2,
            )
        )
        return 0
    print(f"Network   {summary.net_path}")
    print(f"Mainline  {summary.length:.1f} m ({summary.length / 1609.34:.2f} mi)")
    print(f"Location  {summary.location.get('projParameter', '?')}")
    print("\nLanes per section (x [m] from the upstream end; MM decrease westbound)")
    print(summary.sections.to_string(index=False))
    print("\nInterchanges")
    print(f"{'exit':>4}  {'ramp':<8} {'kind':<4} {'x [m]':>8} {'MM':>6} {'len [m]':>7} road")
    for r in summary.ramps:
        print(f"{r.exit:>4}  {r.id:<8} {r.kind:<4} {r.x:8.1f} {r.mm:6.2f} {r.length:7.0f} {r.road}")
    print("\nTSE segments (0.5 mi)")
    print(summary.segments.drop(columns="lanes").to_string(index=False))
    return 0


def _plot(args: argparse.Namespace) -> int:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from i24sim.sumo_net.info import lonlat_of_x, lonlat_shapes, summarize

    coord = _coordinate(args.net)
    summary = summarize(coord)
    fig, ax = plt.subplots(figsize=(9, 9))
    colours = {"mainline": "0.25", "ramp": "tab:blue", "boundary": "0.6", "downstream": "0.6"}
    shapes = lonlat_shapes(coord.net_path)
    for _lane, role, lonlat in shapes:
        if role in colours:
            ax.plot(lonlat[:, 0], lonlat[:, 1], color=colours[role], lw=0.6)
    gores = {lane.rsplit("_", 1)[0]: lonlat for lane, role, lonlat in shapes if role == "ramp"}
    for ramp in summary.ramps:
        if ramp.x <= coord.length:
            lon, lat = lonlat_of_x(coord, ramp.x)
        else:  # beyond the stretch (the bottleneck net's corridor): the ramp's gore end
            lon, lat = gores[ramp.id][0 if ramp.kind == "off" else -1]
        ax.plot(lon, lat, "o", color="tab:red" if ramp.kind == "off" else "tab:green", ms=5)
        dx = 0.004 if ramp.kind == "off" else -0.004
        ax.annotate(
            f"Exit {ramp.exit} {ramp.kind}\nMM {ramp.mm:.2f}",
            (lon, lat),
            xytext=(lon + dx, lat - 0.002 if ramp.kind == "off" else lat + 0.002),
            fontsize=7,
            ha="left" if dx > 0 else "right",
            arrowprops={"arrowstyle": "-", "color": "0.5", "lw": 0.5},
        )
    for x, label in ((0.0, "x = 0 (upstream end)"), (coord.length, "downstream end")):
        lon, lat = lonlat_of_x(coord, x)
        ax.plot(lon, lat, "k^", ms=7)
        ax.annotate(label, (lon, lat), xytext=(5, 5), textcoords="offset points", fontsize=8)
    ax.set_xlabel("longitude [deg]")
    ax.set_ylabel("latitude [deg]")
    ax.set_aspect(1.0 / math.cos(math.radians(36.02)))  # equal metres in lon and lat
    ax.set_title(
        f"I-24 westbound SUMO network: {coord.length / 1000:.2f} km mainline\n"
        "grey: mainline lanes, blue: ramps, red/green: off/on-ramp gores"
    )
    ax.grid(alpha=0.3)
    fig.tight_layout()
    args.out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.out, dpi=130)
    print(f"wrote {args.out}")
    return 0
