"""The performance report's parameters (machine, build, benchmark run) and notes."""
from __future__ import annotations

from performance.kernels import gib


def parameters_and_notes(data, exe, cmd, smoke):
    m, bld = data["machine"], data["build"]
    l0, l1 = data["load_average_start"], data["load_average_end"]
    all_loads = [r["counters"]["load1"] for b in data["benchmarks"] for r in b["repetitions"]
                 if "load1" in r["counters"]]
    params = {
        "CPU": m.get("cpu_model"), "logical CPUs": m.get("logical_cpus"), "physical cores": m.get("physical_cores"),
        "sockets": m.get("sockets"), "memory GiB": round(gib(m.get("memory_bytes", 0)), 1),
        "caches": ", ".join(f"L{c['level']} {c['type'][0]} {c['size_bytes'] // 1024} KiB" for c in m.get("caches", [])),
        "CPU flags": ", ".join(k for k, v in m.get("cpu_flags", {}).items() if v), "OS": m.get("os"),
        "compiler": bld.get("compiler"), "build type": bld.get("build_type"), "LBDE_NATIVE": bld.get("lbde_native"),
        "kernel row loop ISA (collision + streaming stores)": bld.get("kernel_isa"),
        "build's own ISA (KernelIsa::baseline)": bld.get("kernel_isa_baseline"),
        "copy benchmark ISA": bld.get("copy_isa"),
        "automatic streaming above (MiB)": bld.get("streaming_threshold_bytes", 0) / 2**20,
        "benchmark mode": data["mode"], "lbde_bench": str(exe), "command": " ".join(cmd),
        "started": data["started"], "finished": data["finished"],
        "load average at start (1, 5, 15 min)": ", ".join(f"{x:.2f}" for x in l0),
        "load average at end": ", ".join(f"{x:.2f}" for x in l1),
        "1-min load during the measurements": (f"{min(all_loads):.2f} .. {max(all_loads):.2f}" if all_loads else "–"),
    }
    notes = [
        "Timings are measured, never judged: the verdict covers only that the benchmark ran and that "
        "the LB state is bitwise identical with 1 and 2 threads (and with ordinary and streaming "
        "stores). The targets of the performance issue are tabulated as met / not met.",
        f"The machine is shared (1-minute load average {params['1-min load during the measurements']} "
        f"on {m.get('logical_cpus')} logical CPUs during the measurements). Each number is the best "
        "of several repetitions (for the copy, the periodic kernels, the scenes and the DEM pooled "
        "over two passes, one before and one after the size sweep: another tenant sharing the "
        "physical cores slows the cache-resident scenes and the DEM by up to 2x for minutes at a "
        "time while the memory-bound kernels barely move); 'spread' = median / best - 1 and 'CPU share' = process CPU time / "
        "(threads x wall time) of the best repetition say how noisy it was: a CPU share well below 1 "
        "means other processes held the cores.",
        "'CPU-share corrected' divides each rate by the CPU share of its measurement (the rate "
        "the process would have reached holding its cores the whole time, other tenants' memory "
        "traffic still included): an estimate shown beside the wall-clock value, which alone "
        "decides 'met'.",
        "Roofline MLUPS = (measured non-temporal copy bandwidth, same thread count) / 144 B (9 reads "
        "+ 9 writes of 8 B per node). Bytes per update come from the sweep's traffic model "
        "(lb::sweep_traffic): about 144 B in place (AA pattern: every line read once and written back "
        "once, no write-allocate) and with streaming stores (plus the partial head and tail line "
        "of each row), 216 B with ordinary stores between two lattices (write-allocate). 'eff. / NT copy' = MLUPS x bytes "
        "per update / copy bandwidth; above 1 means part of the traffic was served by the caches.",
        "Scene MLUPS count every lattice node (solid ones included). The step split times the parts "
        "of real steps from outside: Coupler::map(); Fluid::step(), the lattice part: the in-place "
        "sweep with the disk links fused into it (each disk's links run as soon as the rows of its "
        "boundary nodes are swept, while they are in cache) and the domain boundaries; inside it, "
        "the disk links (ParticleBoundary::apply_seconds(), with 2 threads the first thread's time) "
        "and the domain boundaries (timed alone on a shadow copy of the populations); collide-stream "
        "= Fluid::step - links - boundaries; a replica of the Coupler's private force hand-over; "
        "Engine::run(). 'lattice part' MLUPS = lattice nodes / Fluid::step time.",
    ]
    if smoke:
        notes.insert(0, "Gate (smoke) mode: small sizes and one repetition; it checks that the benchmark "
                     "runs and writes its JSON. The numbers are not measured under the targets' conditions.")
    return params, notes
