"""What the e2e cases ask of a run's summary.json: that the formation settled."""
import json
import os


def unsettled(out, band):
    """None if the formation's steady-state error in x and y is within `band`
    [m] in out/summary.json, else what is wrong. Prints the formation block."""
    with open(os.path.join(out, "summary.json")) as f:
        formation = json.load(f)["formation"]
    print("formation:", formation)
    for axis in ("x", "y"):
        steady = formation[axis]["steady_state_error"]
        if steady is None or steady > band:
            return f"formation {axis}: steady-state error {steady} m, above {band} m"
    return None
