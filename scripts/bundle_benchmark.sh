#!/usr/bin/env bash
# Scores a model bundle on held-out generated tables of its own objects: 40
# paper-like 640x480 tables (one view of each arrangement) (configs/paper.flags: occlusion level 1, the LM-O
# models as clutter) of a seed no bundle stage uses, estimated with
# posesynth_estimate --bundle alone and evaluated by posesynth_eval. Prints
# the bundle's own validation figures beside the held-out ones
# (docs/bundles.md).
#
#   bash scripts/bundle_benchmark.sh BUNDLE [OUT] [TABLES] [SEED] [CLUTTER]
#
# CLUTTER: the BOP roots whose models clutter the tables (data/lmo; for a
# bundle of LM-O objects, data/lm_extra).
set -euo pipefail
cd "$(dirname "$0")/.."
bundle="$1"
out="${2:-${bundle}_benchmark}"
tables="${3:-40}"
seed="${4:-9001}"
clutter="${5:-data/lmo}"
bin="${POSESYNTH_BUILD_DIR:-build}"
export LP_NUM_THREADS=0 OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-passive}"
ids="$(python3 -c "import json,sys; print(','.join(str(o['obj_id']) for o in json.load(open(sys.argv[1]))['objects']))" "${bundle}/bundle.json")"
mkdir -p "${out}"
"${bin}/posesynth_generate" --flagfile=configs/paper.flags --synth_split=test \
  --synth_split_name=heldout --synth_num_scenes="${tables}" \
  --synth_images_per_scene=1 --synth_seed="${seed}" \
  --synth_models_root="${bundle}" --synth_obj_ids="${ids}" \
  --synth_distractor_roots="${clutter}" --synth_output_dir="${out}/data" \
  > "${out}/generate.log" 2>&1
"${bin}/posesynth_estimate" --bundle="${bundle}" --dataset="${out}/data" \
  --split=heldout --threads="$(nproc)" --output="${out}/results.csv" \
  > "${out}/estimate.txt" 2> "${out}/estimate.log"
"${bin}/posesynth_eval" --dataset="${out}/data" --split=heldout \
  --results="${out}/results.csv" --out="${out}/eval" > "${out}/eval.txt" 2>&1
python3 - "${bundle}/bundle.json" "${out}/eval/summary.json" <<'PY'
import json, sys
bundle = json.load(open(sys.argv[1]))
summary = json.load(open(sys.argv[2]))
v = bundle["validation"]
print(f"bundle {sys.argv[1]} (budget {bundle.get('budget') or '-'}), energy of its flagfile")
print(f"  own validation ({v['instances']} instances): " +
      ", ".join(f"{k} {p:.2f}%" for k, p in sorted(v["percent_correct"].items())))
a = summary["all_instances"]
print(f"  held out: {a['num_correct']} of {a['num_instances']} correct, "
      f"{100.0 * a['num_correct'] / max(1, a['num_instances']):.2f}%")
for o in summary["objects"]:
    print(f"    object {o['obj_id']}: {o['num_correct']} of {o['num_instances']}")
wall = sum(s["wall_s"] for s in bundle["stages"])
print(f"  stages: {wall / 60:.1f} min, peak {max(s['peak_rss_mb'] for s in bundle['stages']):.0f} MB")
PY
