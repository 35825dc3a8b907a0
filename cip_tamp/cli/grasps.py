"""``cip-tamp grasps --domain door --out grasps.png``: perceive a part, find reachable grasps, draw them.

Colours are a skill's learned I(g) with ``--skill``; otherwise P(hold) learned from ``--trials`` hold
trials in PyBullet (arm at the IK solution, Γ closed, a short pull), the tried grasps marked by outcome.
Grey: perceived but unreachable. A legend names every kind of mark.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from cip_tamp.cli.arg_types import domain_arg, non_negative_int
from cip_tamp.cli.outputs import image_output
from cip_tamp.errors import CipTampError


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--domain", type=domain_arg, default="door",
                        help="domain to sample a scene from: a name or a folder you made (default: door)")
    parser.add_argument("--part", help="part to grasp (default: the scene's first part)")
    parser.add_argument("--seed", type=non_negative_int, default=0, help="scene seed (default: 0)")
    parser.add_argument("--out", type=Path, default=Path("grasps.png"),
                        help="PNG to write, or a folder for grasps.png in it (default: grasps.png)")
    parser.add_argument("--skill", type=Path, help="skill folder whose initiation set colours the grasps")
    parser.add_argument("--trials", type=int, default=12, help="hold trials when no --skill is given (default: 12)")


def run(args: argparse.Namespace) -> int:
    args.out = image_output(args.out, "grasps.png")  # the file itself, checked before the simulator starts
    # imported here: the simulator prints its build time when loaded, and `cip-tamp --help` should not
    from cip_tamp.cip import load_skill
    from cip_tamp.cip.grasp_search import find_grasps
    from cip_tamp.cip.grasp_trial import learn_from_trials
    from cip_tamp.cip.grasps import feature_matrix
    from cip_tamp.cip.initiation import GraspInitiationSet
    from cip_tamp.control import ControlLoop
    from cip_tamp.motion import PlanningScene
    from cip_tamp.perception import gripper_model
    from cip_tamp.perception.plot import plot_grasps
    from cip_tamp.robot import RobotModel
    from cip_tamp.world import World

    with World.from_domain(args.domain, seed=args.seed) as world:
        part = args.part or next(iter(world.scene.parts))
        search = find_grasps(world, PlanningScene(RobotModel(world.robot.spec), world.scene), part)
        if not search.reachable:
            raise CipTampError(f"no reachable grasp on {part} (rejected: {search.rejected})")
        grasps = [search.grasps[r.index] for r in search.reachable]
        if args.skill:
            data = load_skill(args.skill).initiation_data
            if data is None:
                raise CipTampError(f"{args.skill}: the skill has no initiation data")
            probabilities = GraspInitiationSet.from_dict(data).probabilities(feature_matrix(grasps))
            label, note, tried = "I(g)", f"I(g) of {args.skill.name}", {}
        else:
            iset, trials = learn_from_trials(ControlLoop(world), part, search, args.trials)
            probabilities = iset.grasp_probabilities()
            held = sum(t.held for t in trials)
            tried = {i: t.held for i, t in enumerate(trials)}  # the first len(trials) reachable grasps
            label, note = "P(hold)", f"P(hold) from {len(trials)} PyBullet hold trials ({held} held)"
            print(f"hold trials: {held}/{len(trials)} held")
        reachable = {r.index for r in search.reachable}
        others = [c.X_WG for i, c in enumerate(search.candidates.candidates) if i not in reachable]
        title = (f"{args.domain} seed {args.seed}, {part}: {len(search.reachable)} reachable of "
                 f"{len(search.grasps)} perceived, {search.sampled} sampled; {note}")
        plot_grasps(args.out, search.cloud, [r.X_WG for r in search.reachable], probabilities,
                    gripper_model(world.robot.spec), title, others, label, tried)
    print(f"{len(search.reachable)} reachable grasps of {search.sampled} sampled "
          f"({search.seconds:.2f} s); rejected {search.rejected}; wrote {args.out}")
    return 0
