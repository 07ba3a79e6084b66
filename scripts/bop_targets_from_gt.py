#!/usr/bin/env python3
"""Writes a test_targets_bop19.json that makes every annotated object of
every image of a BOP split a target (inst_count: its number of instances),
for posesynth_eval --targets and posesynth_estimate --targets on datasets
that BOP ships no targets for (generated tables, a user's own frames).

    python3 scripts/bop_targets_from_gt.py DATASET_ROOT SPLIT OUT.json
"""
import json
import os
import sys


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    root, split, out = sys.argv[1:]
    split_dir = os.path.join(root, split)
    if not os.path.isdir(split_dir):
        sys.exit(f"{split_dir}: no such split")
    targets = []
    for scene in sorted(os.listdir(split_dir)):
        path = os.path.join(split_dir, scene, "scene_gt.json")
        if not scene.isdigit() or not os.path.isfile(path):
            continue
        with open(path) as f:
            scene_gt = json.load(f)
        for im_id in sorted(scene_gt, key=int):
            counts = {}
            for instance in scene_gt[im_id]:
                counts[instance["obj_id"]] = counts.get(instance["obj_id"], 0) + 1
            for obj_id in sorted(counts):
                targets.append({"im_id": int(im_id), "inst_count": counts[obj_id],
                                "obj_id": obj_id, "scene_id": int(scene)})
    with open(out, "w") as f:
        json.dump(targets, f, indent=1)
    print(f"{out}: {len(targets)} targets")


if __name__ == "__main__":
    main()
