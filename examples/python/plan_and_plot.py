"""Plans a scene with PickMILP and plots the trajectory seen from above and from the side.

    python examples/python/plan_and_plot.py [SCENE.json] [--out plan.png]

Without a scene file it plans the bundled default (two boxes over a wall). Each gripper's
path is drawn in its own colour, each box's path dashed, the obstacles filled and the targets
dotted; the picks (v) and places (^) are marked and listed.
"""

from __future__ import annotations

import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")  # write a file; no window needed
import matplotlib.pyplot as plt
from matplotlib.patches import Rectangle

import pickmilp


def outline(ax, center, size, axes, **style) -> None:
    """The box's outline on the plane of ``axes`` (0 = x, 1 = y, 2 = z)."""
    a, b = axes
    corner = (center[a] - size[a] / 2, center[b] - size[b] / 2)
    ax.add_patch(Rectangle(corner, size[a], size[b], **style))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scene", nargs="?", type=pathlib.Path, help="a pickmilp-scene/1 file")
    parser.add_argument("--out", type=pathlib.Path, default=pathlib.Path("plan.png"))
    parser.add_argument("--model", default="baseline", choices=pickmilp.MODELS)
    parser.add_argument("--time-limit", type=float, default=60.0)
    args = parser.parse_args()

    scene = pickmilp.validate(args.scene) if args.scene else pickmilp.preset(pickmilp.presets()[0])
    plan = pickmilp.solve(scene, model=args.model, time_limit=args.time_limit)
    if not plan["verified"]:
        raise SystemExit(f"no verified plan: {plan['status']} {plan.get('reasons', '')}")
    print(f"{scene['name']}: {plan['status']}, done after {plan['completion_step'] * plan['dt']:.1f} s")

    fig, (top, side) = plt.subplots(2, 1, figsize=(7, 8), sharex=True)
    lo, hi = scene["workspace"]["min"], scene["workspace"]["max"]
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    # Seen from above (x, y) and from the side (x, z): a path that crosses a wall from above
    # goes over it from the side.
    for ax, (a, b) in ((top, (0, 1)), (side, (0, 2))):
        ax.set_xlim(lo[a], hi[a])
        ax.set_ylim(lo[b], hi[b])
        ax.set_aspect("equal")
        for obstacle in scene["obstacles"]:
            outline(ax, obstacle["center"], obstacle["size"], (a, b), color="0.6")
        for j, box in enumerate(scene["deliveries"]):
            colour = colours[(j + len(scene["end_effectors"])) % len(colours)]
            outline(ax, box["target"], box["size"], (a, b), fill=False, edgecolor=colour,
                    linestyle=":")
            path = [step["deliveries"][j] for step in plan["steps"]]
            ax.plot([p[a] for p in path], [p[b] for p in path], "--", color=colour,
                    label=box["name"])
        for i, gripper in enumerate(scene["end_effectors"]):
            states = [step["end_effectors"][i] for step in plan["steps"]]
            ax.plot([s["position"][a] for s in states], [s["position"][b] for s in states],
                    "-", color=colours[i % len(colours)], label=gripper["name"])
            for s in states:
                if s["action"] in ("pick", "place", "set_down"):
                    marker = "v" if s["action"] == "pick" else "^"
                    ax.plot(s["position"][a], s["position"][b], marker, color="k")
    for i, gripper in enumerate(scene["end_effectors"]):
        for step in plan["steps"]:
            s = step["end_effectors"][i]
            if s["action"] in ("pick", "place", "set_down"):
                seconds = step["t"] * plan["dt"]
                print(f"  t={seconds:.1f} s  {gripper['name']} {s['action']} {s['delivery']}")
    top.set_ylabel("y (m)")
    side.set_ylabel("z (m)")
    side.set_xlabel("x (m)")
    top.set_title(f"{scene['name']} — {plan['model']}, {plan['status']} (above, then side)")
    top.legend(loc="upper right", fontsize="small")
    fig.savefig(args.out, dpi=120, bbox_inches="tight")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
