#!/usr/bin/python3
"""`roughvib sweep` scaling: the same sweep on 1 and 2 threads and on 2 MPI ranks (mpirun, one
thread each), same run; wall time, ratios against the 1-thread run, and a check that the three
result files hold the same data (everything but /timing and @provenance).

    /usr/bin/python3 bench/sweep_bench.py --exe build/bin/roughvib [--sweep examples/sweeps/sawtooth-load-speed.json]
        [--duration-s 0.1] [--repeat 3]
"""
import argparse
import json
import os
import shutil
import subprocess
import tempfile
import time

import h5py
import numpy as np


def content(path):
    items = {}
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            if name.startswith("timing"):
                return
            for k, v in obj.attrs.items():
                if not (name == "" and k == "provenance"):
                    items[(name, k)] = v
            if isinstance(obj, h5py.Dataset):
                items[(name, "data")] = obj[()]
        visit("", f)
        f.visititems(visit)
    return items


def same(a, b):
    return set(a) == set(b) and all(
        np.array_equal(a[k], b[k], equal_nan=isinstance(a[k], np.ndarray) and a[k].dtype.kind == "f") for k in a)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--exe", default="build/bin/roughvib")
    ap.add_argument("--sweep", default="examples/sweeps/sawtooth-load-speed.json")
    ap.add_argument("--repeat", type=int, default=3, help="best of N per configuration")
    ap.add_argument("--duration-s", type=float, help="override every point's duration_s (heavier sweep)")
    a = ap.parse_args()
    tmp_sweep = None
    if a.duration_s:
        # A copy of the sweep with the duration appended to its fixed overrides.
        j = json.load(open(a.sweep))
        j["scene"] = os.path.abspath(os.path.join(os.path.dirname(a.sweep), j["scene"]))
        j["set"] = j.get("set", []) + [f"duration_s={a.duration_s!r}"]
        fd, tmp_sweep = tempfile.mkstemp(suffix=".json")
        with os.fdopen(fd, "w") as f:
            json.dump(j, f)
        a.sweep = tmp_sweep
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_btl_vader_single_copy_mechanism="none")
    mpirun = shutil.which("mpirun")
    configs = [("threads=1", [], ["--threads", "1"]), ("threads=2", [], ["--threads", "2"])]
    if mpirun:
        configs.append(("mpirun -np 2 x 1 thread",
                        [mpirun, "-np", "2", "--oversubscribe", "--mca", "btl", "self,vader"], ["--threads", "1"]))
    res = {}
    with tempfile.TemporaryDirectory() as wd:
        files = {}
        for name, prefix, extra in configs:
            best = None
            for r in range(a.repeat):
                out = os.path.join(wd, f"{len(files)}-{r}.h5")
                t0 = time.perf_counter()
                subprocess.run(prefix + [a.exe, "sweep", a.sweep, "-o", out] + extra, check=True, env=env,
                               capture_output=True)
                wall = time.perf_counter() - t0
                best = wall if best is None else min(best, wall)
            files[name] = out
            res[name] = {"wall_s": best}
        ref = content(files["threads=1"])
        for name in files:
            res[name]["speedup_vs_1_thread"] = res["threads=1"]["wall_s"] / res[name]["wall_s"]
            res[name]["same_data_as_1_thread"] = same(ref, content(files[name]))
        with h5py.File(files["threads=1"], "r") as f:
            res["points"] = int(f.attrs["points"])
            res["impacts"] = int(f["points/impacts"][:].sum())
            res["point_wall_s_sum_1_thread"] = float(f["timing/wall_s"][:].sum())
    if tmp_sweep:
        os.remove(tmp_sweep)
        res["duration_s"] = a.duration_s
    res["cores"] = os.cpu_count()
    res["load_average"] = os.getloadavg()
    print(json.dumps(res, indent=2))


if __name__ == "__main__":
    main()
