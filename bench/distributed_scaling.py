#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""The distributed histogram and render (docs/DISTRIBUTED.md): what the code counts against
the model, the model past this machine, and the times here.

Usage: bench/distributed_scaling.py VOLSIG_BINARY WORK_DIR [--quick]

1. Traffic: `mpirun -np P volsig hist ... --json` for P = 1, 2, 3, 4, 8 reports the merge
   reduction's rounds and bytes, the all-reduces' bytes and the nodes read (blocks with
   their ghost layers). The model below predicts them; a row whose counts differ from the
   model is marked, and the script exits 1.
   The render's compositing is counted the same way (rounds, bytes between ranks).
2. The model for 64 to 4096 ranks on 2048³ and 8192³ grids (what would limit it).
3. Strong and weak scaling on this machine: 1 and 2 ranks on its 2 cores (4 ranks
   oversubscribed, marked so), best of 3, the whole command and the time inside it,
   against the serial command.
"""
import json
import os
import subprocess
import sys
import time

ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
KEYS = 1 << 16  # the robust rule's sketch: one count per top-16-bit float key
U64 = 8


def factor(k, total):
    """DIY's RegularPartners::factor ("Tom's FactorK"): the group size of each round."""
    kv, rem = [], total
    while rem > 1:
        if rem % k == 0:
            kv.append(k)
            rem //= k
            continue
        for j in range(k - 1, 1, -1):
            if rem % j == 0:
                kv.append(j)
                rem //= j
                break
        else:
            kv.append(rem)
            rem = 1
    return kv


def counts_vector(bins):
    """Elements of the vector each rank sends: the cells, 4 totals, the two edge rows."""
    cells, row = 1, 1
    for i, b in enumerate(bins):
        cells *= b
        if i + 1 < len(bins):
            row *= b
    return cells + 4 + 2 * row


def model(ranks, bins, robust_axes, k=2):
    kv = factor(k, ranks)
    v = counts_vector(bins) * U64
    return {
        "reduction_rounds": len(kv),
        "reduction_bytes": (ranks - 1) * v,  # every rank but 0 sends its counts once
        "root_receives": sum(x - 1 for x in kv) * v,
        "all_reduce_bytes": 2 * len(bins) * 8 + robust_axes * KEYS * U64,
    }


def divisions(blocks):
    """A cube's divisions per axis for `blocks` blocks (DIY's RegularDecomposer: the largest
    prime factors first, each to the axis with the fewest divisions so far)."""
    primes, n, f = [], blocks, 2
    while n > 1:
        while n % f == 0:
            primes.append(f)
            n //= f
        f += 1
    divs = [1, 1, 1]
    for p in sorted(primes, reverse=True):
        divs[divs.index(min(divs))] *= p
    return divs


def render_model(ranks, pixels, k=2):
    """Sort-last compositing of one block per rank (docs/DISTRIBUTED.md "Rendering"): each
    block sends (g − 1)/g of its part per round, the parts shrink by g, the last parts go to
    rank 0 with their pixel ranges; 64 bytes of header per swap message."""
    groups = [g for d in divisions(ranks) for g in factor(k, d)]
    swap = ranks * 16 * pixels * (1 - 1 / ranks) + 64 * ranks * sum(g - 1 for g in groups)
    gather = (ranks - 1) * (16 * pixels / ranks + 16)
    return len(groups), round(swap + gather)


def cubic_ghost_overhead(n, ranks, ghost):
    """Nodes read / nodes for cubic blocks of side n / ranks^(1/3) (interior blocks)."""
    side = n / ranks ** (1 / 3)
    return ((side + 2 * ghost) / side) ** 3


def mpirun(np, args):
    return ["mpirun", "--oversubscribe", "-np", str(np)] + args


def run_json(cmd):
    r = subprocess.run(cmd, env=ENV, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"distributed_scaling: {' '.join(cmd)} failed: {r.stderr.strip()}")
    return json.loads(r.stdout)


def best_of(cmd, n=3):
    best = float("inf")
    for _ in range(n):
        t = time.perf_counter()
        r = subprocess.run(cmd, env=ENV, capture_output=True, text=True)
        best = min(best, time.perf_counter() - t)
        if r.returncode != 0:
            sys.exit(f"distributed_scaling: {' '.join(cmd)} failed: {r.stderr.strip()}")
    return best


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    volsig, work = sys.argv[1], sys.argv[2]
    quick = "--quick" in sys.argv
    os.makedirs(work, exist_ok=True)
    png = os.path.join(work, "h.png")
    ok = True

    print("## Traffic counted by the code against the model (synth:sphere:96, 512x512 bins)\n")
    print("| ranks | request | rounds (model) | reduction bytes (model) | all-reduce bytes (model) | nodes read / nodes |")
    print("|---|---|---|---|---|---|")
    for np in (1, 2, 3, 4, 8):
        for label, extra, robust in (("value x gradmag", [], 1), ("value x d2", ["--y", "d2"], 1)):
            j = run_json(mpirun(np, [volsig, "hist", "synth:sphere:96", "-o", png, "--json", "-q"] + extra))
            d = j["distributed"]
            m = model(np, j["bins"], robust)
            same = all(d[key] == m[key] for key in ("reduction_rounds", "reduction_bytes", "all_reduce_bytes"))
            ok &= same
            print(f"| {np} | {label} | {d['reduction_rounds']} ({m['reduction_rounds']}) | "
                  f"{d['reduction_bytes']} ({m['reduction_bytes']}) | {d['all_reduce_bytes']} ({m['all_reduce_bytes']}) | "
                  f"{d['nodes_read'] / 96 ** 3:.3f} |{'' if same else ' differs from the model'}")

    print("\n## Render compositing counted by the code against the model (synth:sphere:48, 256x192)\n")
    print("| ranks | rounds (model) | bytes between ranks (model) |")
    print("|---|---|---|")
    doc = os.path.join(work, "tf.json")
    sphere = os.path.join(work, "s48.nrrd")
    subprocess.run([volsig, "synth", "sphere", "--grid", "48", "-o", sphere, "-q"], check=True)
    subprocess.run([volsig, "tf", "auto", sphere, "-o", doc, "-q"], check=True)
    for np in (1, 2, 3, 4, 8):
        r = subprocess.run(mpirun(np, [volsig, "render", "synth:sphere:48", "--tf", doc, "--size", "256x192",
                                       "-o", os.path.join(work, "r.png")]), env=ENV, capture_output=True, text=True)
        if r.returncode != 0:
            sys.exit(f"distributed_scaling: render under mpirun failed: {r.stderr.strip()}")
        words = r.stderr.split(", ")
        rounds = int(next(w for w in words if w.endswith("compositing rounds")).split()[0])
        sent = int(next(w for w in words if "bytes between ranks" in w).split()[0])
        m_rounds, m_sent = render_model(np, 256 * 192)
        # Parts are whole pixels: a group that does not divide a part moves a few bytes more or less.
        same = rounds == m_rounds and abs(sent - m_sent) <= 16 * np * max(1, rounds)
        ok &= same
        print(f"| {np} | {rounds} ({m_rounds}) | {sent} ({m_sent}) |{'' if same else ' differs from the model'}")

    print("\n## The model past this machine (k = 2 merge reduction, Prewitt: 1 ghost layer; f'': 2)\n")
    print("| grid | ranks | rounds | sent per rank | received by rank 0: 512² / 512²×128 bins | all-reduce per rank | nodes read / nodes (ghost 1, 2) |")
    print("|---|---|---|---|---|---|---|")
    for n in (2048, 8192):
        for p in (64, 256, 512, 1024, 4096):
            m2 = model(p, [512, 512], 1)
            m3 = model(p, [512, 512, 128], 2)
            print(f"| {n}³ | {p} | {m2['reduction_rounds']} | {counts_vector([512, 512]) * U64 / 2**20:.1f} MiB | "
                  f"{m2['root_receives'] / 2**20:.0f} MiB / {m3['root_receives'] / 2**30:.1f} GiB | "
                  f"{m2['all_reduce_bytes'] / 2**10:.0f} KiB | "
                  f"{cubic_ghost_overhead(n, p, 1):.4f}, {cubic_ghost_overhead(n, p, 2):.4f} |")

    n = 160 if quick else 256
    print(f"\n## Times here ({os.cpu_count()} cores): best of 3\n")
    raw = os.path.join(work, f"sphere{n}.nrrd")
    z = os.path.join(work, "z.nrrd")
    subprocess.run([volsig, "synth", "sphere", "--grid", str(n), "-o", z, "-q"], check=True)
    subprocess.run([volsig, "convert", z, "-o", raw, "--no-compress", "-q"], check=True)
    launch = best_of(mpirun(2, ["/bin/true"]))
    serial = best_of([volsig, "hist", raw, "-o", png, "-q"])
    sj = run_json([volsig, "hist", raw, "-o", png, "--json", "-q"])
    serial_in = sj["timings"]["read"] + sj["timings"]["compute"]
    print(f"Strong scaling, a {n}³ float NRRD read by offset (value × |∇f|, 512² bins). The serial "
          f"`volsig hist`: {serial:.3f} s whole, {serial_in:.3f} s reading and computing (its fused "
          f"one-pass kernel). `mpirun -np 2 /bin/true` alone: {launch:.3f} s.\n")
    print("| ranks | whole command | speed-up | reading and computing (rank 0) | against the serial's |")
    print("|---|---|---|---|---|")
    for np, note in ((1, ""), (2, ""), (4, " (oversubscribed)")):
        t = best_of(mpirun(np, [volsig, "hist", raw, "-o", png, "-q"]))
        inside = min(run_json(mpirun(np, [volsig, "hist", raw, "-o", png, "--json", "-q"]))["distributed"]["seconds"]
                     for _ in range(3))
        print(f"| {np}{note} | {t:.3f} s | {serial / t:.2f}× | {inside:.3f} s | {serial_in / inside:.2f}× |")
    print(f"\nWeak scaling, the sphere made box by box, {n}³ nodes per rank (reading and computing, rank 0)\n")
    print("| ranks | grid | time | efficiency |")
    print("|---|---|---|---|")
    base = None
    for np in (1, 2):
        side = round(n * np ** (1 / 3))
        t = min(run_json(mpirun(np, [volsig, "hist", f"synth:sphere:{side}", "-o", png, "--json", "-q"]))["distributed"]["seconds"]
                for _ in range(3))
        base = base or t
        print(f"| {np} | {side}³ | {t:.3f} s | {base / t:.2f} |")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
