"""Writes data/hinf_mplat_<axis>.json, the six per-axis H-infinity designs that MplatController
carries (docs/models.md 4.3), by running `mvms hinf` on each axis's 2DoF equivalent.

Each axis is a VIBISIO and an MPLAT on their isolators, with the inertias of the reference
plant at the top-plate centre (the diagonals of vibisio_mass and mplat_mass in
data/mvms_cb.geometry.json) and the reference model's tuned isolator stiffnesses. Every axis
is scaled to an MPLAT of 67.1 kg (masses and stiffnesses by 67.1 / J), which keeps its
frequencies and mass ratio: the designs are then all forces for a 67.1 kg MPLAT, and the
controller turns each into an acceleration command (docs/models.md 4.3). The rotations could
not be designed in their own units: with inertias of 1.3 kg m^2 the weights' defaults leave
the (A4) check without margin at w = 0.

Run from the repository root after `cargo build --release`: python3 tools/mplat_designs.py"""

import json
import subprocess

AXES = ["x", "y", "z", "rx", "ry", "rz"]
DESIGN_MASS = 67.1
# The reference model's tuned isolators [kx, ky, kz, krx, kry, krz] (N/m, N m/rad).
VIBISIO_ISOLATOR = [6562.09, 6562.09, 2500.0, 1116.9, 1116.9, 316.15]
MPLAT_ISOLATOR = [2031.44, 2031.44, 1499.0, 20.91, 20.91, 158.87]


def main():
    with open("data/mvms_cb.geometry.json") as f:
        geometry = json.load(f)
    for d, axis in enumerate(AXES):
        scale = DESIGN_MASS / geometry["mplat_mass"][d][d]
        args = {
            "--m1": geometry["vibisio_mass"][d][d] * scale,
            "--m2": DESIGN_MASS,
            "--k1": VIBISIO_ISOLATOR[d] * scale,
            "--k2": MPLAT_ISOLATOR[d] * scale,
        }
        command = ["target/release/mvms", "hinf", "--output", f"data/hinf_mplat_{axis}.json"]
        for name, v in args.items():
            command += [name, f"{v:.6g}"]
        print(" ".join(command))
        subprocess.run(command, check=True, stdout=subprocess.DEVNULL)


if __name__ == "__main__":
    main()
