#!/usr/bin/python3
"""Every ctest test carries exactly one tier label (tests/README.md defines the tiers).

    check_test_tiers.py CTEST BUILD_DIR

Lists the tests of BUILD_DIR with `CTEST --show-only=json-v1` (nothing is run) and exits 1 naming each test
that has no tier label or more than one, 0 when every test has exactly one. GoogleTest executables that are
not built yet appear as one `<name>_NOT_BUILT` placeholder (which fails by itself): those are skipped here.
"""
import json
import subprocess
import sys

TIERS = ("unit", "engine", "system", "mpi", "fuzz")


def labels_of(test):
    for prop in test.get("properties", []):
        if prop.get("name") == "LABELS":
            return list(prop.get("value", []))
    return []


def main():
    if len(sys.argv) != 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    ctest, build_dir = sys.argv[1], sys.argv[2]
    listing = subprocess.run([ctest, "--show-only=json-v1"], cwd=build_dir, capture_output=True, text=True,
                             check=True)
    tests = [t for t in json.loads(listing.stdout)["tests"] if not t["name"].endswith("_NOT_BUILT")]
    if not tests:
        print(f"check_test_tiers: FAIL: no tests listed in {build_dir}")
        return 1
    wrong = []
    counts = dict.fromkeys(TIERS, 0)
    for test in tests:
        tiers = [label for label in labels_of(test) if label in TIERS]
        if len(tiers) == 1:
            counts[tiers[0]] += 1
        else:
            wrong.append(f"{test['name']}: tier labels {tiers or 'none'}")
    for line in wrong:
        print(f"check_test_tiers: FAIL: {line} (give it exactly one of {', '.join(TIERS)})")
    print(f"check_test_tiers: {len(tests)} tests: " + ", ".join(f"{t} {counts[t]}" for t in TIERS)
          + f", wrong {len(wrong)}")
    return 1 if wrong else 0


if __name__ == "__main__":
    sys.exit(main())
