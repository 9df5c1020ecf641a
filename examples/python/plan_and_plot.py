"""Plans a bundled scene with PickMILP and plots the trajectory seen from above.

    python examples/python/plan_and_plot.py [SCENE.json] [--out plan.png]

Without a scene file it plans the bundled default (two boxes past a wall). Each gripper's path
is drawn in its own colour, each box's path dashed, the obstacles and the targets as outlines;
the picks and places are marked and listed.
"""

from __future__ import annotations

import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")  # write a file; no window needed
import matplotlib.pyplot as plt
from matplotlib.patches import Rectangle

import pickmilp


def footprint(ax, center, size, **style) -> None:
    """The box's outline on the table (x, y)."""
    x, y = center[0] - size[0] / 2, center[1] - size[1] / 2
    ax.add_patch(Rectangle((x, y), size[0], size[1], **style))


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

    fig, ax = plt.subplots(figsize=(7, 5))
    lo, hi = scene["workspace"]["min"], scene["workspace"]["max"]
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_aspect("equal")
    for obstacle in scene["obstacles"]:
        footprint(ax, obstacle["center"], obstacle["size"], color="0.6")
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for j, box in enumerate(scene["deliveries"]):
        colour = colours[(j + len(scene["end_effectors"])) % len(colours)]
        footprint(ax, box["target"], box["size"], fill=False, edgecolor=colour, linestyle=":")
        path = [step["deliveries"][j] for step in plan["steps"]]
        ax.plot([p[0] for p in path], [p[1] for p in path], "--", color=colour, label=box["name"])
    for i, gripper in enumerate(scene["end_effectors"]):
        states = [step["end_effectors"][i] for step in plan["steps"]]
        ax.plot([s["position"][0] for s in states], [s["position"][1] for s in states],
                "-", color=colours[i % len(colours)], label=gripper["name"])
        for step, s in zip(plan["steps"], states):
            if s["action"] in ("pick", "place", "set_down"):
                marker = "v" if s["action"] == "pick" else "^"
                ax.plot(s["position"][0], s["position"][1], marker, color="k")
                seconds = step["t"] * plan["dt"]
                print(f"  t={seconds:.1f} s  {gripper['name']} {s['action']} {s['delivery']}")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(f"{scene['name']} — {plan['model']}, {plan['status']}")
    ax.legend(loc="upper right", fontsize="small")
    fig.savefig(args.out, dpi=120, bbox_inches="tight")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
