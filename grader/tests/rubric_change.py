"""The rubric changes an instructor makes mid-term, for the regrade's test (test_regrade.py)
and the bench (bench/grading.py): a copy of the rubrics with them, and a config.json that
grades with that copy (the build's own, each lab's "rubric" naming its copy).

Each lab gets one kind of change, so that the corpus, whose entries grade one or two labs,
sees every kind: a tolerance loosened (01, 05), a test's points moved (02, 06), a hint added or
reworded (03, 06), a test's visibility changed (04), and in lab 01 a new test whose case no
other test has (so its run, and only its, is new).

  config = changed_config(build, tmp)                 # every change above
  config = changed_config(build, tmp, ["tolerance"])  # the tolerances only
"""
import json
import os

KINDS = ("tolerance", "points", "hint", "visibility", "new test")
LABS = {"tolerance": ("01", "05"), "points": ("02", "06"), "hint": ("03", "06"), "visibility": ("04",),
        "new test": ("01",)}
THRESHOLDS = ("angle_deg", "tolerance", "pixel_tolerance", "position_tolerance", "lsb")


def loosen(test):
    """The first threshold of the test's compare, loosened a little, with its note saying so."""
    cmp = test["compare"]
    for key in THRESHOLDS:
        if isinstance(cmp.get(key), (int, float)) and not isinstance(cmp.get(key), bool):
            cmp[key] = cmp[key] * 2 if key != "lsb" and key != "pixel_tolerance" else cmp[key] + 1
            cmp["tolerance_note"] = cmp.get("tolerance_note", "") + " (loosened for a regrade's test)"
            return True
    return False


def change(lab, rubric, kinds):
    tests = rubric["tests"]
    if "tolerance" in kinds and lab in LABS["tolerance"]:
        if not any(loosen(t) for t in tests):
            raise SystemExit(f"rubric_change.py: lab {lab}'s rubric has no threshold to loosen")
    if "points" in kinds and lab in LABS["points"]:
        tests[0]["points"] += 1
    if "hint" in kinds and lab in LABS["hint"]:
        tests[-1]["compare"]["failure_hint"] = "Look again at the handout's figure for this task (a reworded hint)."
    if "visibility" in kinds and lab in LABS["visibility"]:
        tests[0]["visibility"] = "hidden" if tests[0].get("visibility", "visible") == "visible" else "visible"
    if "new test" in kinds and lab in LABS["new test"]:
        base = next(t for t in tests if t["case"]["kind"] == "directions")
        new = json.loads(json.dumps(base))
        new["name"] = "L01.T1 texel directions of 4x4 and 9x9 faces"
        new["case"]["params"] = {"sizes": [4, 9]}
        new["points"] = 1
        tests.insert(tests.index(base) + 1, new)
    return rubric


def changed_config(build, tmp, kinds=KINDS):
    """A config.json in `tmp` that grades with the build's rubrics changed as `kinds` say."""
    with open(os.path.join(build, "grader", "config.json")) as f:
        config = json.load(f)
    rubrics = os.path.join(tmp, "rubrics-changed")
    os.makedirs(rubrics, exist_ok=True)
    for lab in config["labs"]:
        with open(lab["rubric"]) as f:
            rubric = json.load(f)
        lab["rubric"] = os.path.join(rubrics, lab["folder"] + ".json")
        with open(lab["rubric"], "w") as f:
            json.dump(change(lab["id"], rubric, kinds), f, indent=1)
    path = os.path.join(tmp, "config-changed.json")
    with open(path + ".tmp", "w") as f:
        json.dump(config, f, indent=1)
    os.replace(path + ".tmp", path)
    return path
