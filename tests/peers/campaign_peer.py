"""The peer half of `cargo bench --bench campaign`: the first cases of campaigns/study.toml
(its baseline and the first scenarios), each one run by itself through libcosim on the same
.ssp, recording what the campaign records. Prints the number of cases and their mean wall time
in seconds, the setting-up of each execution included."""

import pathlib
import sys
import time
import tomllib

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests" / "python" / "support"))
from masters import SystemStructure, run_libcosim  # noqa: E402

count = int(sys.argv[1]) if len(sys.argv) > 1 else 3
study = tomllib.loads((ROOT / "campaigns" / "study.toml").read_text())
(scenario,) = [f for f in study["factor"] if f.get("name") == "scenario"]
baselines = study["baseline"] if isinstance(study["baseline"], list) else [study["baseline"]]
cases = [baselines[0]["set"]] + [dict(zip(scenario["parameters"], row)) for row in scenario["values"]]
record = [tuple(name.split(".")) for name in study["record"] if not name.endswith("saturated")]
structure = SystemStructure(pathlib.Path(study["system"]).stem)
begin = time.perf_counter()
for case in cases[:count]:
    overrides = {}
    for target, value in case.items():
        component, variable = target.split(".")
        overrides.setdefault(component, {})[variable] = value
    run_libcosim(structure, study["step"], study["stop"], record, overrides)
print(count, (time.perf_counter() - begin) / count)
