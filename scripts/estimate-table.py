#!/usr/bin/env python3
"""The table of docs/commands.md "How good the numbers are": the FE's error
estimate against its true error (FE minus shooting) on the shipped scenes,
read from the output baseline (data/baseline/verify-json/, written by
`elastocap verify SCENE --json`; tests/output_baseline.rs keeps it current).

    python3 scripts/estimate-table.py
"""
import json
import math
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SCENES = ["default", "obtuse", "pendent", "zero-gravity", "hard_obtuse-150",
          "hard_pancake", "hard_slack", "hard_tiny", "hard_rigid",
          "hard_neumann-edge-closing"]


def verify_json(scene):
    text = (ROOT / "data/baseline/verify-json" / f"{scene}.txt").read_text()
    return json.loads(text.split("--- stdout\n", 1)[1].split("\n--- ")[0])


def main():
    print("| scene | elements | theta_d estimate [rad] | theta_d error [rad] "
          "| t_wm estimate (rel) | t_wm error (rel) | a estimate (rel) | a error (rel) |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for scene in SCENES:
        v = verify_json(scene)
        fe, sh = v["fe"], v["shooting"]
        if fe["status"] != "converged" or (sh or {}).get("status") != "converged":
            raise SystemExit(f"{scene}: fe {fe['status']}, shooting {(sh or {}).get('status')}")
        e = fe["errors"]

        def rel(q):
            return e[q] / abs(fe[q]), abs(fe[q] - sh[q]) / abs(sh[q])

        td = (math.radians(e["theta_d_deg"]),
              math.radians(abs(fe["theta_d_deg"] - sh["theta_d_deg"])))
        cells = [*td, *rel("t_wm"), *rel("contact_radius")]
        print(f"| {scene.replace('hard_', 'hard/')} | {fe['elements']} | "
              + " | ".join(f"{c:.1e}" for c in cells) + " |")


if __name__ == "__main__":
    main()
